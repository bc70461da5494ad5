//! `epike tree CASE --step K`: run a team on a case until decision K (as
//! numbered in the run record) is made, and export that decision's search
//! tree as text, JSON or DOT, limited in nodes and pruned by visits.

use super::args::Args;
use super::run::{deadline, parse_team, run_options, stop_words};
use super::source::{index_path, load_case_arg};
use super::{usage, Env, Failure, Format, Outcome};
use epike::agents::{KeptTrees, Simulation};
use epike::search::{tree_dot, NodeKind, NodeView, View};
use serde_json::json;
use std::collections::HashMap;
use std::fmt::Write;

const HELP: &str = "\
epike tree — the search tree of one decision of a run

Usage: epike tree CASE --step K [--team KINDS] [--seed S] [--iterations N]
                  [--max-steps K] [--max-nodes N] [--min-visits V]
                  [--timeout-ms T] [--patience N] [--json | --dot] [--index PATH]

Runs the team on the case as `epike run` does (same options, same seed, same
run) until decision K is made — K counts every decision asked for in the
run, from 0, as in the \"decisions\" of `epike run --json` — and prints that
decision's search tree: the root decision (the deciding agent), split nodes
(an action's outcome), predict nodes (a global state) and decision nodes
(another agent's choice), each with its score, visits, whose perspective
(the chain of perspective shifts from the root: R, then H, ...) and whether
its edge is subjective, objective, or both (when the acting agent's view
is the parent's state, one split node serves as both).

  --step K         the decision, from 0 (required)
  --max-nodes N    show at most N nodes, breadth first, most visited
                   children first (default 200, at most 100000)
  --min-visits V   leave out nodes with fewer visits (default 1)
  --json           the decision (with the root's actions, scores and visits)
                   and the nodes as JSON
  --dot            Graphviz DOT: root bold circle, split diamond, predict
                   square, decision circle; subjective edges thick,
                   edges that are both thick and doubled

Examples:
  epike tree breakfast/case1 --step 0 --seed 1 --dot | dot -Tsvg > tree.svg
  epike tree breakfast/case3 --step 2 --team pike,pike --json

Exit codes: 0 ok; 2 bad input (including a step the run does not reach, or a
decision that needed no search).
";

/// Default limit on the nodes shown.
const DEFAULT_MAX_NODES: u64 = 200;

fn kind_name(k: NodeKind) -> &'static str {
    k.label()
}

/// The shown nodes as an indented outline, depth first.
fn outline(nodes: &[NodeView]) -> String {
    let by_id: HashMap<usize, &NodeView> = nodes.iter().map(|n| (n.id, n)).collect();
    let mut out = String::new();
    let mut stack: Vec<(usize, usize)> = nodes.first().map(|n| vec![(n.id, 0)]).unwrap_or_default();
    while let Some((id, depth)) = stack.pop() {
        let Some(n) = by_id.get(&id) else { continue };
        let mut line = format!("{}#{} {}", "  ".repeat(depth), n.id, kind_name(n.kind));
        match (&n.action, &n.agent) {
            (Some(act), Some(agent)) => line.push_str(&format!(" {agent}: {act}")),
            (None, Some(agent)) => line.push_str(&format!(" {agent}")),
            _ => {}
        }
        if let Some(View::Subjective) = n.view {
            line.push_str(" (subjective)");
        } else if let Some(View::Objective) = n.view {
            line.push_str(" (objective)");
        } else if let Some(View::Both) = n.view {
            line.push_str(" (subjective = objective)");
        }
        line.push_str(&format!("  score {:.3} visits {}", n.score, n.visits));
        if n.terminal {
            line.push_str(" terminal");
        }
        if n.revision {
            line.push_str(" implicit-revision");
        }
        line.push_str(&format!("  [{}]", n.perspective.join(" thinks ")));
        let _ = writeln!(out, "{line}");
        for &c in n.children.iter().rev() {
            stack.push((c, depth + 1));
        }
    }
    out
}

/// Run `epike tree` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(
        Args::parse(
            args,
            &["--json", "--dot"],
            &[
                "--step",
                "--team",
                "--iterations",
                "--seed",
                "--max-steps",
                "--max-nodes",
                "--min-visits",
                "--timeout-ms",
                "--patience",
                "--index",
            ],
        ),
        "tree",
    )?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let format = Format::from_args(&a, "tree")?;
    let [path] = a.positional.as_slice() else {
        return Err(Failure::Usage("tree needs exactly one case".into(), "tree"));
    };
    let u = |m: String| Failure::Usage(m, "tree");
    if a.value("--step").is_none() {
        return Err(u("tree needs --step K: the index of the decision (0 is the first)".into()));
    }
    let step = a.number("--step", 0, 0, 1_000_000).map_err(u)? as usize;
    let max_nodes = a.number("--max-nodes", DEFAULT_MAX_NODES, 1, 100_000).map_err(u)? as usize;
    let min_visits = a.number("--min-visits", 1, 0, u32::MAX as u64).map_err(u)? as u32;
    let mut options = run_options(&a, "tree")?;
    options.keep_tree = KeptTrees::Decision(step);
    let mut stop = deadline(&a, env, "tree")?;
    let (case, _) = load_case_arg(path, env, &index_path(&a))?;
    let team = parse_team(a.value("--team"), &case, "tree")?;
    let mut sim = Simulation::new(case, &team, options)?;
    while sim.record().decisions.len() <= step && sim.step(&mut *stop)? {}
    let made = sim.record().decisions.len();
    if made <= step {
        return Err(Failure::Usage(
            format!(
                "--step {step} is out of range: this run made {made} decision{} (0 to {}), then ended in {}",
                if made == 1 { "" } else { "s" },
                made.saturating_sub(1),
                sim.record().outcome.wire_name()
            ),
            "tree",
        ));
    }
    let decision = sim.record().decisions[step].clone();
    let Some(tree) = sim.tree(step) else {
        return Err(Failure::Usage(
            format!(
                "decision {step} ({}) ran no search: {}",
                decision.agent,
                if decision.subroutine.is_some() {
                    "a Pike agent never explains or asks"
                } else {
                    "the agent had nothing to decide (everyone already believes the task has ended)"
                }
            ),
            "tree",
        ));
    };
    let total = tree.nodes.len();
    let nodes = tree.view(&sim.workspace().language, max_nodes, min_visits);
    let out = match format {
        Format::Dot => tree_dot(&nodes),
        Format::Json => {
            let doc = json!({
                "case": sim.record().case,
                "team": sim.record().team,
                "options": sim.record().options,
                "decision": decision,
                "tree_nodes": total,
                "shown_nodes": nodes.len(),
                "max_nodes": max_nodes,
                "min_visits": min_visits,
                "nodes": nodes,
            });
            let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
            s.push('\n');
            s
        }
        Format::Text => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "Decision {step} of a run of {} (seed {}, {} iterations per decision): {} by {} → {} \
                 ({} iterations run, stopped by {})",
                sim.record().case,
                sim.record().options.seed,
                sim.record().options.iterations,
                decision.subroutine.as_deref().unwrap_or("-"),
                decision.agent,
                decision.action.as_deref().unwrap_or("wait"),
                decision.iterations,
                decision.stop.map_or("-", stop_words),
            );
            let root: Vec<String> =
                decision.root.iter().map(|r| format!("{} {:.3}/{}", r.action, r.score, r.visits)).collect();
            let _ = writeln!(out, "root actions (score/visits): {}", root.join(", "));
            let _ = writeln!(
                out,
                "tree: {total} nodes; showing {} (--max-nodes {max_nodes}, --min-visits {min_visits})\n",
                nodes.len()
            );
            out.push_str(&outline(&nodes));
            out
        }
    };
    Ok(Outcome::ok(out))
}
