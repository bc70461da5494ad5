//! Plausibility orders written by name, for worlds and for events: per
//! agent, a list of classes, each a list of rank levels (most plausible
//! first), each a list of names (paper, "Background"; `docs/algorithm.md`, "Background —
//! plausibility models").

use super::json::{at_most, listing, Named};
use crate::error::{echo, Error, Result};
use crate::logic::{Language, MAX_AGENTS};
use crate::model::Plausibility;
use std::collections::HashMap;

/// Per agent (by name): classes → rank levels → element names.
pub(crate) type NamedLevels = Named<Vec<Vec<Vec<String>>>>;

/// Index of `name` in `names` (through `index`), or the error for an unknown one at `location`.
fn index_of(index: &HashMap<&str, usize>, names: &[String], name: &str, what: &str, location: &str) -> Result<usize> {
    index.get(name).copied().ok_or_else(|| {
        Error::invalid(location, format!("unknown {what} {:?} ({what}s: {})", echo(name), listing(names, 12)))
    })
}

/// The plausibility order given by `levels` (at JSON path `path`) over the
/// elements `names` (`what` = "world" or "event"); every agent of the
/// language must be given, and every element must be in exactly one class.
pub(crate) fn plausibility(
    levels: &NamedLevels,
    names: &[String],
    language: &Language,
    path: &str,
    what: &str,
) -> Result<Plausibility> {
    at_most(levels.len(), MAX_AGENTS, "agents", path)?;
    if let Some((_, name)) = levels.duplicate() {
        return Err(Error::invalid(format!("{path}.{name}"), format!("agent {name} is given twice")));
    }
    let index: HashMap<&str, usize> = names.iter().enumerate().map(|(i, n)| (n.as_str(), i)).collect();
    for (agent, _) in &levels.0 {
        if language.agent(agent).is_none() {
            return Err(Error::invalid(
                format!("{path}.{agent}"),
                format!("unknown agent {:?} (agents: {})", echo(agent), language.agents().join(", ")),
            ));
        }
    }
    let mut per_agent = Vec::new();
    for agent in language.agents() {
        let Some((_, classes)) = levels.0.iter().find(|(a, _)| a == agent) else {
            return Err(Error::invalid(path, format!("no plausibility order for agent {agent}")));
        };
        let here = format!("{path}.{agent}");
        let mut seen: Vec<Option<String>> = vec![None; names.len()];
        let mut indices = Vec::new();
        for (k, class) in classes.iter().enumerate() {
            if class.is_empty() {
                return Err(Error::invalid(format!("{here}[{k}]"), "a class needs at least one rank level"));
            }
            let mut class_indices = Vec::new();
            for (l, level) in class.iter().enumerate() {
                if level.is_empty() {
                    return Err(Error::invalid(format!("{here}[{k}][{l}]"), "a rank level cannot be empty"));
                }
                let mut level_indices = Vec::new();
                for (m, name) in level.iter().enumerate() {
                    let at = format!("{here}[{k}][{l}][{m}]");
                    let i = index_of(&index, names, name, what, &at)?;
                    if let Some(first) = &seen[i] {
                        return Err(Error::invalid(
                            at,
                            format!(
                                "{what} {} is already at {first}: each {what} is in exactly one class, once",
                                echo(name)
                            ),
                        ));
                    }
                    seen[i] = Some(at);
                    level_indices.push(i);
                }
                class_indices.push(level_indices);
            }
            indices.push(class_indices);
        }
        if let Some(i) = seen.iter().position(Option::is_none) {
            return Err(Error::invalid(here, format!("{what} {} is in no class of {agent}", names[i])));
        }
        per_agent.push(indices);
    }
    Plausibility::from_levels(names.len(), &per_agent).map_err(|e| e.within(path))
}

/// The levels of `order` by name, in the language's agent order (for writing files).
pub(crate) fn named_levels(order: &Plausibility, names: &[String], language: &Language) -> NamedLevels {
    let mut out = Vec::new();
    for (a, agent) in language.agents().iter().enumerate() {
        let mut classes: Vec<Vec<Vec<String>>> = vec![Vec::new(); order.class_count(a)];
        for (k, class) in classes.iter_mut().enumerate() {
            let members: Vec<usize> = (0..order.len()).filter(|&w| order.class(a, w) as usize == k).collect();
            let depth = members.iter().map(|&w| order.rank(a, w) as usize + 1).max().unwrap_or(0);
            *class = (0..depth)
                .map(|r| {
                    members.iter().filter(|&&w| order.rank(a, w) as usize == r).map(|&w| names[w].clone()).collect()
                })
                .collect();
        }
        out.push((agent.clone(), classes));
    }
    Named(out)
}
