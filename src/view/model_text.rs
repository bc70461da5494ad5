//! A state as text for terminals (`epike show`): the vocabulary, the named
//! constraints, the worlds with their knowledge bases, and each agent's
//! plausibility order as classes of rank levels (paper, "Background").

use super::model_graph::{KbConstraint, ModelGraph};
use crate::logic::{ConstraintId, Expr, Language};
use std::fmt::Write;

/// The text picture of `graph` (a state over `language`).
pub fn model_text(language: &Language, graph: &ModelGraph) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_text(language, graph, &mut out);
    out
}

fn write_text(language: &Language, graph: &ModelGraph, out: &mut String) -> std::fmt::Result {
    let voc = language.vocabulary();
    writeln!(out, "agents: {}", language.agents().join(", "))?;
    if !voc.variables().is_empty() {
        let vars: Vec<String> =
            voc.variables().iter().map(|v| format!("{} ∈ {{{}}}", v.name, v.values.join(", "))).collect();
        writeln!(out, "variables: {}", vars.join("; "))?;
    }
    if !voc.time_points().is_empty() {
        let tps: Vec<String> =
            voc.time_points().iter().map(|e| format!("{} [{}]", e.name, Expr::guard(&e.guard).display(voc))).collect();
        writeln!(out, "time points: {}", tps.join(", "))?;
    }
    let named: Vec<ConstraintId> = (0..language.constraint_count() as u32)
        .map(ConstraintId::new)
        .filter(|&c| language.constraint(c).name.is_some())
        .collect();
    if !named.is_empty() {
        writeln!(out, "constraints:")?;
        for c in named {
            let info = language.constraint(c);
            let name = info.name.as_deref().unwrap_or_default();
            write!(out, "  {name} = {}", info.expr.display(voc))?;
            match &info.label {
                Some(l) => writeln!(out, "  — {l}")?,
                None => writeln!(out)?,
            }
        }
    }
    write_worlds(graph, out)
}

/// The worlds and plausibility orders of `graph` as text (the second half of [`model_text`]).
pub fn worlds_text(graph: &ModelGraph) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_worlds(graph, &mut out);
    out
}

fn write_worlds(graph: &ModelGraph, out: &mut String) -> std::fmt::Result {
    writeln!(out, "worlds (* designated):")?;
    let width = graph.worlds.iter().map(|w| w.name.chars().count()).max().unwrap_or(0);
    for w in &graph.worlds {
        // Encoding constraints in every world are counted, not listed (as in the DOT picture).
        let shown = |c: &&KbConstraint| c.kind != "encoding" || c.differs;
        let kb: Vec<&str> = w.constraints.iter().filter(shown).map(|c| c.name.as_deref().unwrap_or(&c.text)).collect();
        let hidden = w.constraints.len() - kb.len();
        let more = match hidden {
            0 => String::new(),
            1 => " + 1 encoding constraint".to_string(),
            n => format!(" + {n} encoding constraints"),
        };
        let mark = if w.designated { "*" } else { " " };
        let bad = if w.consistent { "" } else { "  (inconsistent)" };
        writeln!(out, "  {mark} {:width$}  {{{}}}{more}{bad}", w.name, kb.join(", "))?;
    }
    writeln!(out, "plausibility (classes in braces, most plausible first; '<' strictly more plausible, '=' equally):")?;
    for (a, classes) in graph.orders.iter().enumerate() {
        let classes: Vec<String> = classes
            .iter()
            .map(|levels| {
                let levels: Vec<String> = levels
                    .iter()
                    .map(|level| level.iter().map(|&w| graph.worlds[w].name.as_str()).collect::<Vec<_>>().join(" = "))
                    .collect();
                format!("{{{}}}", levels.join(" < "))
            })
            .collect();
        writeln!(out, "  {}: {}", graph.agents.get(a).map_or("?", String::as_str), classes.join(" "))?;
    }
    Ok(())
}
