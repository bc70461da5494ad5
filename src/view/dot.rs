//! Graphviz DOT for a [`ModelGraph`]: world boxes listing their knowledge
//! bases, designated worlds bold, one colour per agent, `dir=both` for
//! equally plausible worlds (the legend of the paper's Figure 1,
//! "Background"). Every user string is escaped for DOT's quoted strings.
//! One writer, with [`DotOptions`]: the formulas (`epike show --dot`), or
//! people's words per world with the true world named (the page's pictures
//! of a run's states), with or without the legend.
//!
//! The picture grows linearly with the model (`docs/formats.md`, "Limits"):
//! a world's box lists at most `MAX_BOX_LINES` (12) constraints, a line or a
//! name is cut at `MAX_LINE_CHARS` (120) characters, and when more than
//! [`JUNCTION_ABOVE`] (16) arrows would join two rank levels of a class
//! (a junction of the graph) they go through one small dot (every world with
//! a line into the dot finds every world the dot points to strictly more
//! plausible).

use super::model_graph::{EdgeKind, ModelGraph, JUNCTION_ABOVE};
use std::fmt::Write;

/// The colour of a "nothing happened" world's line (its box is dashed).
const NOTHING_HAPPENED_COLOUR: &str = "#6a4c93";
/// Most constraints listed in one world's box; the rest are counted.
const MAX_BOX_LINES: usize = 12;
/// Longest line (a constraint, a world name, a tooltip entry) in characters; longer ones are cut with `…`.
const MAX_LINE_CHARS: usize = 120;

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

/// Text for a Graphviz HTML-like label: `&<>"'` as entities, control characters as spaces.
pub fn html_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `s` broken into lines of at most about `width` characters, at spaces.
pub fn wrap(s: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in s.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// Background of a constraint that is not in every world's knowledge base (words pictures).
const DIFFERS_BG: &str = "#fff0b3";
/// Width of a constraint's lines in a world's box of a words picture, in characters.
const WORDS_WIDTH: usize = 40;

/// How to draw a [`ModelGraph`] as DOT.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DotOptions<'a> {
    /// People's words of each world's constraints, in the graph's order
    /// ([`crate::agents::world_words`]): each world a table of them, the ones
    /// that differ between worlds marked `*` on a yellow ground. `None`: the
    /// constraints as formulas.
    pub words: Option<&'a [Vec<String>]>,
    /// The true world, named in its box (words pictures only).
    pub true_world: Option<usize>,
    /// Write the legend under the picture (the page draws its own).
    pub legend: bool,
    /// Words pictures: list the constraints every world shares once, in a
    /// box "In every world" (`common`: their words), and in each world's box
    /// only the ones that differ.
    pub common: Option<&'a [String]>,
}

impl Default for DotOptions<'_> {
    fn default() -> Self {
        DotOptions { words: None, true_world: None, legend: true, common: None }
    }
}

impl ModelGraph {
    /// The picture as a Graphviz `digraph` (render with `dot -Tsvg`), with its legend.
    pub fn to_dot(&self) -> String {
        self.to_dot_with(&DotOptions::default())
    }

    /// The picture as a Graphviz `digraph`, drawn as `options` say.
    pub fn to_dot_with(&self, options: &DotOptions<'_>) -> String {
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = self.write_dot(options, &mut out);
        out
    }

    /// One world's box in a words picture: an HTML-like table.
    fn write_words_world(
        &self,
        w: &super::model_graph::WorldNode,
        words: &[Vec<String>],
        true_world: Option<usize>,
        fold: bool,
        out: &mut String,
    ) -> std::fmt::Result {
        let mut rows = String::new();
        let mut head = format!("<B>{}</B>", html_text(&cut(&w.label)));
        if Some(w.index) == true_world {
            head.push_str("<BR/><FONT POINT-SIZE=\"10\" COLOR=\"#1e7b34\">the true world</FONT>");
        }
        if let Some(line) = &w.nothing_happened {
            write!(
                head,
                "<BR/><FONT POINT-SIZE=\"10\" COLOR=\"{NOTHING_HAPPENED_COLOUR}\"><I>{}</I></FONT>",
                wrap(&cut(line), WORDS_WIDTH).iter().map(|l| html_text(l)).collect::<Vec<_>>().join("<BR/>")
            )?;
        }
        write!(rows, "<TR><TD ALIGN=\"LEFT\" BALIGN=\"LEFT\">{head}</TD></TR>")?;
        let (mut hidden, mut shown, mut shared) = (0, 0, 0);
        for (i, c) in w.constraints.iter().enumerate() {
            if c.kind == "encoding" && !c.differs {
                hidden += 1;
                continue;
            }
            if fold && !c.differs {
                shared += 1;
                continue;
            }
            shown += 1;
            let said = words.get(w.index).and_then(|ws| ws.get(i)).cloned().unwrap_or_else(|| c.text.clone());
            let text = match &c.name {
                Some(n) => format!("{n}: {said}"),
                None => said,
            };
            let text = if c.differs { format!("* {text}") } else { text };
            let lines: Vec<String> = wrap(&text, WORDS_WIDTH).iter().map(|l| html_text(l)).collect();
            let bg = if c.differs { format!(" BGCOLOR=\"{DIFFERS_BG}\"") } else { String::new() };
            write!(rows, "<TR><TD ALIGN=\"LEFT\" BALIGN=\"LEFT\"{bg}>{}</TD></TR>", lines.join("<BR/>"))?;
        }
        if shown == 0 && shared == 0 {
            rows.push_str("<TR><TD ALIGN=\"LEFT\"><I>no constraints</I></TD></TR>");
        }
        if shared > 0 {
            let s = if shared == 1 { "" } else { "s" };
            write!(
                rows,
                "<TR><TD ALIGN=\"LEFT\"><FONT COLOR=\"#666666\" POINT-SIZE=\"10\">+ {shared} constraint{s} of every world</FONT></TD></TR>"
            )?;
        }
        if hidden > 0 {
            let s = if hidden == 1 { "" } else { "s" };
            write!(
                rows,
                "<TR><TD ALIGN=\"LEFT\"><FONT COLOR=\"#666666\" POINT-SIZE=\"10\">+ {hidden} plan constraint{s}</FONT></TD></TR>"
            )?;
        }
        if !w.consistent {
            rows.push_str("<TR><TD ALIGN=\"LEFT\"><FONT COLOR=\"#a12a2a\">inconsistent: the plan has failed here</FONT></TD></TR>");
        }
        let border = if w.designated { 3 } else { 1 };
        let style = if w.nothing_happened.is_some() { " STYLE=\"dashed\"" } else { "" };
        writeln!(
            out,
            "  w{} [tooltip=\"{}\", label=<<TABLE BORDER=\"{border}\"{style} CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"4\" BGCOLOR=\"white\">{rows}</TABLE>>];",
            w.index,
            escape(&cut(&w.name))
        )
    }

    fn write_dot(&self, options: &DotOptions<'_>, out: &mut String) -> std::fmt::Result {
        writeln!(out, "digraph model {{")?;
        writeln!(out, "  rankdir=LR;")?;
        if let Some(words) = options.words {
            writeln!(out, "  node [shape=plain, fontname=\"Helvetica\", fontsize=12];")?;
            writeln!(out, "  edge [fontname=\"Helvetica\", fontsize=11];")?;
            let fold = options.common.is_some_and(|c| !c.is_empty());
            for w in &self.worlds {
                self.write_words_world(w, words, options.true_world, fold, out)?;
            }
            if let Some(common) = options.common.filter(|c| !c.is_empty()) {
                let mut rows = String::from("<TR><TD ALIGN=\"LEFT\"><B>In every world</B></TD></TR>");
                for said in common.iter().take(MAX_BOX_LINES) {
                    let lines: Vec<String> = wrap(&cut(said), WORDS_WIDTH).iter().map(|l| html_text(l)).collect();
                    write!(rows, "<TR><TD ALIGN=\"LEFT\" BALIGN=\"LEFT\">{}</TD></TR>", lines.join("<BR/>"))?;
                }
                if common.len() > MAX_BOX_LINES {
                    write!(rows, "<TR><TD ALIGN=\"LEFT\">+ {} more</TD></TR>", common.len() - MAX_BOX_LINES)?;
                }
                writeln!(
                    out,
                    "  common [label=<<TABLE BORDER=\"1\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"4\" BGCOLOR=\"#f6f6f6\">{rows}</TABLE>>];"
                )?;
            }
        } else {
            writeln!(out, "  node [shape=box, fontname=\"Helvetica\"];")?;
            writeln!(out, "  edge [fontname=\"Helvetica\"];")?;
            let fold = options.common.is_some_and(|c| !c.is_empty());
            self.write_formula_worlds(fold, out)?;
            if fold {
                self.write_formula_common(out)?;
            }
        }
        self.write_arrows(options, out)
    }

    /// A constraint as a line of a formula picture: `* C1 = p=yes`.
    fn formula_line(c: &super::model_graph::KbConstraint) -> String {
        let mark = if c.differs { "* " } else { "" };
        match &c.name {
            Some(n) => format!("{mark}{n} = {}", c.text),
            None => format!("{mark}{}", c.text),
        }
    }

    /// The box "In every world" of a formula picture: the constraints every
    /// world shares (plan-library ones aside, as in the boxes), as formulas.
    fn write_formula_common(&self, out: &mut String) -> std::fmt::Result {
        let Some(first) = self.worlds.first() else { return Ok(()) };
        let shared: Vec<String> =
            first.constraints.iter().filter(|c| !c.differs && c.kind != "encoding").map(Self::formula_line).collect();
        let mut label = String::from("In every world\\n");
        for line in shared.iter().take(MAX_BOX_LINES) {
            label.push_str(&escape(&cut(line)));
            label.push_str("\\l");
        }
        if shared.len() > MAX_BOX_LINES {
            label.push_str(&format!("+ {} more\\l", shared.len() - MAX_BOX_LINES));
        }
        writeln!(out, "  common [label=\"{label}\", style=filled, fillcolor=\"#f6f6f6\"];")
    }

    /// Every world's box listing its constraints as formulas; `fold`: the
    /// ones every world shares are counted, not listed (they are in "In every world").
    fn write_formula_worlds(&self, fold: bool, out: &mut String) -> std::fmt::Result {
        for w in &self.worlds {
            let mut label = escape(&cut(&w.name));
            label.push_str("\\n");
            if let Some(line) = &w.nothing_happened {
                label.push_str(&escape(&cut(&format!("({line})"))));
                label.push_str("\\l");
            }
            let mut tooltip = Vec::new();
            let (mut hidden, mut listed, mut unlisted, mut shared) = (0, 0, 0, 0);
            if w.constraints.is_empty() {
                label.push_str("{}\\l");
            }
            for c in &w.constraints {
                if c.kind == "encoding" && !c.differs {
                    hidden += 1;
                    continue;
                }
                if fold && !c.differs {
                    shared += 1;
                    continue;
                }
                if listed == MAX_BOX_LINES {
                    unlisted += 1;
                    continue;
                }
                listed += 1;
                label.push_str(&escape(&cut(&Self::formula_line(c))));
                label.push_str("\\l");
                if let (Some(n), Some(l)) = (&c.name, &c.label) {
                    tooltip.push(cut(&format!("{n}: {l}")));
                }
            }
            if unlisted > 0 {
                label.push_str(&format!("+ {unlisted} more constraint{}\\l", if unlisted == 1 { "" } else { "s" }));
            }
            if shared > 0 {
                label.push_str(&format!(
                    "+ {shared} constraint{} of every world\\l",
                    if shared == 1 { "" } else { "s" }
                ));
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
            match (w.designated, w.nothing_happened.is_some()) {
                (true, true) => attrs.push_str(", style=\"bold,dashed\", penwidth=2"),
                (true, false) => attrs.push_str(", style=bold, penwidth=2"),
                (false, true) => attrs.push_str(", style=dashed"),
                (false, false) => {}
            }
            writeln!(out, "  w{} [{attrs}];", w.index)?;
        }
        Ok(())
    }

    /// The arrows (through junction dots where many join two rank levels) and the legend.
    fn write_arrows(&self, options: &DotOptions<'_>, out: &mut String) -> std::fmt::Result {
        let agent_name = |a: usize| escape(&cut(self.agents.get(a).map_or("?", String::as_str)));
        for e in &self.edges {
            let colour = agent_colour(e.agent);
            let dir = if e.kind == EdgeKind::EquallyPlausible { ", dir=both" } else { "" };
            let pen = if options.words.is_some() { ", penwidth=1.5" } else { "" };
            writeln!(
                out,
                "  w{} -> w{} [label=\"{}\", color=\"{colour}\", fontcolor=\"{colour}\"{pen}{dir}];",
                e.from,
                e.to,
                agent_name(e.agent)
            )?;
        }
        for j in &self.junctions {
            let (a, k, r) = (j.agent, j.class, j.rank);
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
        let lines: &[String] = if options.legend { &self.legend } else { &[] };
        let mut legend: String = lines.iter().map(|l| format!("{}\\l", escape(l))).collect();
        // A picture drawn without its legend (the page draws its own) gets no line about dots either.
        if !self.junctions.is_empty() && !lines.is_empty() {
            legend.push_str(&format!(
                "Arrows through a dot (more than {JUNCTION_ABOVE} between two rank levels): every world with a line into the dot finds every world the dot points to strictly more plausible.\\l"
            ));
        }
        if options.words.is_some() && !options.legend {
            return writeln!(out, "}}");
        }
        writeln!(out, "  labelloc=b;")?;
        writeln!(out, "  labeljust=l;")?;
        writeln!(out, "  fontsize=10;")?;
        if options.words.is_some() {
            writeln!(out, "  fontname=\"Helvetica\";")?;
        }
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
    fn dot_with_words_names_the_true_world_and_marks_differing_constraints() {
        let mut m = load_model(FIGURE1, "figure1.json").unwrap();
        let graph = ModelGraph::new(&m.language, &mut m.reasoner, &m.state);
        let words: Vec<Vec<String>> =
            graph.worlds.iter().map(|w| w.constraints.iter().map(|_| "p & q <b>".to_string()).collect()).collect();
        let with =
            graph.to_dot_with(&DotOptions { words: Some(&words), true_world: Some(0), legend: true, common: None });
        assert!(with.contains("shape=plain"), "{with}");
        assert!(with.contains("the true world"), "{with}");
        assert!(with.contains(&format!("BGCOLOR=\"{DIFFERS_BG}\">* P: p &amp; q &lt;b&gt;</TD>")), "{with}");
        assert!(with.contains("<I>no constraints</I>"), "{with}");
        assert!(with.contains("penwidth=1.5"), "{with}");
        assert!(with.contains("label=\"") && with.contains("labelloc=b"), "the legend is written");
        let without =
            graph.to_dot_with(&DotOptions { words: Some(&words), true_world: None, legend: false, common: None });
        assert!(!without.contains("the true world") && !without.contains("labelloc"), "{without}");
        // The formula picture without its legend keeps an empty label.
        let bare = graph.to_dot_with(&DotOptions { legend: false, ..DotOptions::default() });
        assert!(bare.contains("  label=\"\";"), "{bare}");
        assert_eq!(graph.to_dot(), graph.to_dot_with(&DotOptions::default()));
    }

    #[test]
    fn wrap_breaks_at_spaces_and_html_text_escapes() {
        assert_eq!(wrap("a bb ccc dddd", 6), ["a bb", "ccc", "dddd"]);
        assert_eq!(wrap("", 6), [""]);
        assert_eq!(html_text("<a&'\"\n>"), "&lt;a&amp;&#39;&quot; &gt;");
    }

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
