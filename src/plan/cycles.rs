//! Elementary cycles of the ordering constraints, for the nogoods of the
//! plan-library encoding (paper, "Encoding in Knowledge Base": "negation of
//! nogoods that represent any combination of choices of V that would result
//! in an inconsistent ordering of time points").
//!
//! The orderings form a directed multigraph on time points (two orderings
//! between the same time points with different guards are different edges).
//! A cycle is a sequence of edges; each elementary cycle (no repeated time
//! point) is reported once, starting from its least time point.

use crate::error::{Error, Result};

/// Most elementary cycles a plan library may have.
pub const MAX_CYCLES: usize = 10_000;
/// Most search steps spent looking for cycles (bounds hostile inputs).
pub const MAX_CYCLE_SEARCH_STEPS: usize = 2_000_000;

/// Every elementary cycle of the multigraph with `nodes` nodes and `edges`
/// (from, to), as lists of edge indices. Fails past [`MAX_CYCLES`].
pub fn elementary_cycles(nodes: usize, edges: &[(usize, usize)]) -> Result<Vec<Vec<usize>>> {
    let mut out = Vec::new();
    let mut out_edges: Vec<Vec<usize>> = vec![Vec::new(); nodes];
    for (i, &(a, _)) in edges.iter().enumerate() {
        out_edges[a].push(i);
    }
    // For each start s, search paths s -> … -> s through nodes > s only,
    // so every cycle is found once, from its least node.
    let mut on_path = vec![false; nodes];
    let mut in_edges: Vec<Vec<usize>> = vec![Vec::new(); nodes];
    for (i, &(_, b)) in edges.iter().enumerate() {
        in_edges[b].push(i);
    }
    let mut path = Vec::new();
    let mut steps = 0;
    for s in 0..nodes {
        // Only nodes above s that can reach s back lie on a cycle through s:
        // the search never walks into a dead end (acyclic parts cost nothing).
        let mut back = vec![false; nodes];
        let mut stack = vec![s];
        while let Some(v) = stack.pop() {
            for &i in &in_edges[v] {
                let u = edges[i].0;
                if u > s && !back[u] {
                    back[u] = true;
                    stack.push(u);
                }
            }
        }
        search(s, s, edges, &out_edges, &back, &mut on_path, &mut path, &mut out, &mut steps)?;
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn search(
    start: usize,
    at: usize,
    edges: &[(usize, usize)],
    out_edges: &[Vec<usize>],
    back: &[bool],
    on_path: &mut [bool],
    path: &mut Vec<usize>,
    out: &mut Vec<Vec<usize>>,
    steps: &mut usize,
) -> Result<()> {
    *steps += 1;
    if *steps > MAX_CYCLE_SEARCH_STEPS {
        return Err(Error::limit("orderings", "the ordering constraints are too tangled to enumerate their cycles"));
    }
    on_path[at] = true;
    for &i in &out_edges[at] {
        let next = edges[i].1;
        if next == start {
            path.push(i);
            out.push(path.clone());
            path.pop();
            if out.len() > MAX_CYCLES {
                return Err(Error::limit(
                    "orderings",
                    format!("the ordering constraints have more than {MAX_CYCLES} elementary cycles"),
                ));
            }
        } else if next > start && back[next] && !on_path[next] {
            path.push(i);
            search(start, next, edges, out_edges, back, on_path, path, out, steps)?;
            path.pop();
        }
    }
    on_path[at] = false;
    Ok(())
}
