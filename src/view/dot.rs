//! Graphviz DOT for a [`ModelGraph`]: world boxes listing their knowledge
//! bases, designated worlds bold, one colour per agent, `dir=both` for
//! equally plausible worlds (the legend of the paper's Figure 1,
//! "Background"). Every user string is escaped for DOT's quoted strings.
//!
//! The picture grows linearly with the model (`docs/formats.md`, "Limits"):
//! a world's box lists at most `MAX_BOX_LINES` (12) constraints, a line or a
//! name is cut at `MAX_LINE_CHARS` (120) characters, and when more than
//! `JUNCTION_ABOVE` (16) arrows would join two rank levels of a class they go
//! through one small dot (every world with a line into the dot finds every
//! world the dot points to strictly more plausible).

use super::model_graph::{EdgeKind, ModelGraph};
use std::collections::HashSet;
use std::fmt::Write;

/// Most constraints listed in one world's box; the rest are counted.
const MAX_BOX_LINES: usize = 12;
/// Longest line (a constraint, a world name, a tooltip entry) in characters; longer ones are cut with `…`.
const MAX_LINE_CHARS: usize = 120;
/// Two adjacent rank levels joined by more arrows than this are joined through a dot.
const JUNCTION_ABOVE: usize = 16;

/// `s` cut to `MAX_LINE_CHARS` (120) characters, with `…`.
fn cut(s: &str) -> String {
    match s.char_indices().nth(MAX_LINE_CHARS) {
        None => s.to_string(),
        Some((i, _)) => format!("{}…", &s[..i]),
    }
}

/// One colour per agent (there are at most [`crate::logic::MAX_AGENTS`] agents).
const AGENT_COLOURS: [&str; 8] =
    ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];

/// The colour of agent `a` in pictures.
pub fn agent_colour(a: usize) -> &'static str {
    AGENT_COLOURS[a % AGENT_COLOURS.len()]
}

/// `s` escaped for the inside of a DOT quoted string: `"` and `\` get a
/// backslash, `&` becomes `&amp;` (Graphviz decodes entities in labels), a
/// newline becomes `\n`, other control characters a space.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '&' => out.push_str("&amp;"),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

impl ModelGraph {
    /// The picture as a Graphviz `digraph` (render with `dot -Tsvg`).
    pub fn to_dot(&self) -> String {
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = self.write_dot(&mut out);
        out
    }

    fn write_dot(&self, out: &mut String) -> std::fmt::Result {
        writeln!(out, "digraph model {{")?;
        writeln!(out, "  rankdir=LR;")?;
        writeln!(out, "  node [shape=box, fontname=\"Helvetica\"];")?;
        writeln!(out, "  edge [fontname=\"Helvetica\"];")?;
        for w in &self.worlds {
            let mut label = escape(&cut(&w.name));
            label.push_str("\\n");
            let mut tooltip = Vec::new();
            let (mut hidden, mut listed, mut unlisted) = (0, 0, 0);
            if w.constraints.is_empty() {
                label.push_str("{}\\l");
            }
            for c in &w.constraints {
                if c.kind == "encoding" && !c.differs {
                    hidden += 1;
                    continue;
                }
                if listed == MAX_BOX_LINES {
                    unlisted += 1;
                    continue;
                }
                listed += 1;
                let mark = if c.differs { "* " } else { "" };
                let line = match &c.name {
                    Some(n) => format!("{mark}{n} = {}", c.text),
                    None => format!("{mark}{}", c.text),
                };
                label.push_str(&escape(&cut(&line)));
                label.push_str("\\l");
                if let (Some(n), Some(l)) = (&c.name, &c.label) {
                    tooltip.push(cut(&format!("{n}: {l}")));
                }
            }
            if unlisted > 0 {
                label.push_str(&format!("+ {unlisted} more constraint{}\\l", if unlisted == 1 { "" } else { "s" }));
            }
            if hidden > 0 {
                label.push_str(&format!("+ {hidden} encoding constraint{}\\l", if hidden == 1 { "" } else { "s" }));
            }
            if !w.consistent {
                label.push_str("(inconsistent)\\l");
            }
            let mut attrs = format!("label=\"{label}\"");
            if !tooltip.is_empty() {
                attrs.push_str(&format!(", tooltip=\"{}\"", escape(&tooltip.join("\n"))));
            }
            if w.designated {
                attrs.push_str(", style=bold, penwidth=2");
            }
            writeln!(out, "  w{} [{attrs}];", w.index)?;
        }
        // Adjacent rank levels joined by many arrows: (agent, class, rank of the less plausible level).
        let mut place = vec![Vec::new(); self.orders.len()];
        let mut junctions = Vec::new();
        for (a, classes) in self.orders.iter().enumerate() {
            place[a] = vec![(0, 0); self.worlds.len()];
            for (k, levels) in classes.iter().enumerate() {
                for (r, level) in levels.iter().enumerate() {
                    for &w in level {
                        if let Some(p) = place[a].get_mut(w) {
                            *p = (k, r);
                        }
                    }
                    if r > 0 && level.len().saturating_mul(levels[r - 1].len()) > JUNCTION_ABOVE {
                        junctions.push((a, k, r));
                    }
                }
            }
        }
        let joined: HashSet<(usize, usize, usize)> = junctions.iter().copied().collect();
        let agent_name = |a: usize| escape(&cut(self.agents.get(a).map_or("?", String::as_str)));
        for e in &self.edges {
            if e.kind == EdgeKind::MorePlausible {
                let (k, r) = place.get(e.agent).and_then(|p| p.get(e.from)).copied().unwrap_or_default();
                if joined.contains(&(e.agent, k, r)) {
                    continue;
                }
            }
            let colour = agent_colour(e.agent);
            let dir = if e.kind == EdgeKind::EquallyPlausible { ", dir=both" } else { "" };
            writeln!(
                out,
                "  w{} -> w{} [label=\"{}\", color=\"{colour}\", fontcolor=\"{colour}\"{dir}];",
                e.from,
                e.to,
                agent_name(e.agent)
            )?;
        }
        for &(a, k, r) in &junctions {
            let colour = agent_colour(a);
            let levels = &self.orders[a][k];
            writeln!(out, "  j{a}_{k}_{r} [shape=point, width=0.08, color=\"{colour}\"];")?;
            for &from in &levels[r] {
                writeln!(out, "  w{from} -> j{a}_{k}_{r} [color=\"{colour}\", dir=none];")?;
            }
            for &to in &levels[r - 1] {
                writeln!(
                    out,
                    "  j{a}_{k}_{r} -> w{to} [label=\"{}\", color=\"{colour}\", fontcolor=\"{colour}\"];",
                    agent_name(a)
                )?;
            }
        }
        let mut legend: String = self.legend.iter().map(|l| format!("{}\\l", escape(l))).collect();
        // A picture drawn without its legend (the page draws its own) gets no line about dots either.
        if !junctions.is_empty() && !self.legend.is_empty() {
            legend.push_str(&format!(
                "Arrows through a dot (more than {JUNCTION_ABOVE} between two rank levels): every world with a line into the dot finds every world the dot points to strictly more plausible.\\l"
            ));
        }
        writeln!(out, "  labelloc=b;")?;
        writeln!(out, "  labeljust=l;")?;
        writeln!(out, "  fontsize=10;")?;
        writeln!(out, "  label=\"{legend}\";")?;
        writeln!(out, "}}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::load_model;

    const FIGURE1: &str = include_str!("../../domains/models/figure1.json");

    #[test]
    fn dot_escape_quotes_backslashes_and_newlines() {
        assert_eq!(escape(r#"a "b" \c"#), r#"a \"b\" \\c"#);
        assert_eq!(escape("x\ny\r\tz"), "x\\ny z");
        assert_eq!(escape("<b>{|}</b>"), "<b>{|}</b>");
    }

    #[test]
    fn dot_figure1_has_bold_designated_world_and_coloured_arrow() {
        let mut m = load_model(FIGURE1, "figure1.json").unwrap();
        let dot = ModelGraph::new(&m.language, &mut m.reasoner, &m.state).to_dot();
        assert!(dot.starts_with("digraph model {\n"));
        assert!(dot.trim_end().ends_with('}'));
        assert!(
            dot.contains(r#"w0 [label="w1\n* P = p=yes\l", tooltip="P: p holds.", style=bold, penwidth=2];"#),
            "{dot}"
        );
        assert!(dot.contains(r#"w1 [label="w2\n{}\l"];"#), "{dot}");
        assert!(
            dot.contains(&format!(r#"w0 -> w1 [label="b", color="{0}", fontcolor="{0}"];"#, agent_colour(1))),
            "{dot}"
        );
        assert!(!dot.contains("dir=both"));
    }

    #[test]
    fn dot_escapes_hostile_world_names() {
        let text = FIGURE1.replace(r#""w2""#, r#""w\"2\\\n""#);
        let mut m = load_model(&text, "hostile.json").unwrap();
        let dot = ModelGraph::new(&m.language, &mut m.reasoner, &m.state).to_dot();
        assert!(dot.contains(r#"w1 [label="w\"2\\\n\n{}\l"];"#), "{dot}");
        // Every quote inside a label is escaped: unescaped quotes pair up on each line.
        for line in dot.lines() {
            let mut quotes = 0;
            let mut chars = line.chars();
            while let Some(c) = chars.next() {
                match c {
                    '\\' => {
                        chars.next();
                    }
                    '"' => quotes += 1,
                    _ => {}
                }
            }
            assert_eq!(quotes % 2, 0, "{line}");
        }
    }
}
