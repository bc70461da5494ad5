//! The KB query trace of `epike bench --trace FILE`: every query a reasoner
//! answered itself (its cache misses), with the knowledge base's constraints,
//! the query and the answer, in a line-based text format meant for replaying
//! the workload on other solvers (`docs/cli.md`, "The KB query trace").
//!
//! ```text
//! # epike KB query trace, format 1
//! section 1 decision breakfast/case1 iterations=500 seed=0
//! var container mug glass
//! time e_mug container=mug
//! constraint c0 task C1 container=mug & drink=coffee | container=glass & drink=juice
//! constraint c1 encoding - e_mug -> container=mug
//! query kb=c0,c1 consistent answer=true
//! query kb=c0,c1 entails c5 answer=false
//! query kb=c1 sat_with container=mug,drink=juice answer=true
//! end 3 queries
//! ```

use epike::kb::{Query, Reasoner, TraceEntry, TracedQuery};
use epike::logic::{ConstraintId, Language, VarId};
use epike::view::kind_name;
use std::fmt::Write as _;
use std::io::Write;

/// A trace being written.
pub struct Trace {
    sink: Box<dyn Write>,
    sections: usize,
    queries: u64,
    error: Option<std::io::Error>,
}

fn ids(cs: &[ConstraintId]) -> String {
    if cs.is_empty() {
        return "-".to_string();
    }
    cs.iter().map(|c| format!("c{}", c.index())).collect::<Vec<_>>().join(",")
}

fn assignments(language: &Language, a: &[(VarId, u32)]) -> String {
    if a.is_empty() {
        return "-".to_string();
    }
    let voc = language.vocabulary();
    a.iter()
        .map(|&(v, d)| format!("{}={}", voc.variable(v).name, voc.variable(v).values[d as usize]))
        .collect::<Vec<_>>()
        .join(",")
}

/// One query as its line.
pub fn query_line(language: &Language, reasoner: &Reasoner, e: &TraceEntry) -> String {
    let query = match &e.query {
        TracedQuery::Query(Query::Consistent) => "consistent".to_string(),
        TracedQuery::Query(Query::Entails(c)) => format!("entails c{}", c.index()),
        TracedQuery::Query(Query::Satisfiable(c)) => format!("sat c{}", c.index()),
        TracedQuery::Query(Query::Executed(t)) => {
            format!("executed {}", language.vocabulary().time_point(*t).name)
        }
        TracedQuery::Query(Query::Success) => "success".to_string(),
        TracedQuery::SatisfiableWith(a) => format!("sat_with {}", assignments(language, a)),
    };
    format!("query kb={} {query} answer={}", ids(reasoner.constraints(e.kb)), e.answer)
}

impl Trace {
    /// A trace written to `sink`, starting with the format line.
    pub fn new(sink: Box<dyn Write>) -> Trace {
        let mut t = Trace { sink, sections: 0, queries: 0, error: None };
        t.write("# epike KB query trace, format 1 (docs/cli.md)\n");
        t
    }

    fn write(&mut self, s: &str) {
        if self.error.is_none() {
            if let Err(e) = self.sink.write_all(s.as_bytes()) {
                self.error = Some(e);
            }
        }
    }

    /// Queries written so far.
    pub fn queries(&self) -> u64 {
        self.queries
    }

    /// Write one section: the vocabulary and constraint table of `language`, then the queries.
    pub fn section(&mut self, title: &str, language: &Language, reasoner: &Reasoner, entries: &[TraceEntry]) {
        self.sections += 1;
        let voc = language.vocabulary();
        let mut head = String::new();
        let _ = writeln!(head, "section {} {}", self.sections, title.replace('\n', " "));
        for v in voc.variables() {
            let _ = writeln!(head, "var {} {}", v.name, v.values.join(" "));
        }
        for e in voc.time_points() {
            let guard = epike::logic::Expr::guard(&e.guard);
            let _ = writeln!(head, "time {} {}", e.name, guard.display(voc));
        }
        for i in 0..language.constraint_count() {
            let c = ConstraintId::new(i as u32);
            let info = language.constraint(c);
            let _ = writeln!(
                head,
                "constraint c{i} {} {} {}",
                kind_name(info.kind),
                info.name.as_deref().unwrap_or("-"),
                info.expr.display(voc)
            );
        }
        self.write(&head);
        let mut chunk = String::new();
        for e in entries {
            chunk.push_str(&query_line(language, reasoner, e));
            chunk.push('\n');
            if chunk.len() > 1 << 16 {
                self.write(&chunk);
                chunk.clear();
            }
        }
        let _ = writeln!(chunk, "end {} queries", entries.len());
        self.write(&chunk);
        self.queries += entries.len() as u64;
    }

    /// Flush; the first write error, if any.
    pub fn finish(mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.sink.flush()
    }
}
