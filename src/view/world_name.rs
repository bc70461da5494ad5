//! What a world's name says about the updates that made it
//! (`docs/algorithm.md`, "Partially observable execution (beyond the
//! paper)"): the product update names each new world `<world>.<event>` when
//! its action has more than one event (paper, "Dynamic Model of Evolution"),
//! so `w1.exec.before_e_mug.skip` is the world `w1` after an execution that
//! came before `e_mug`, then after an execution some agent did not see that
//! did not take place there (the `skip` event).
//!
//! The name is the only trace of the events a world came from: models keep
//! no event lineage (contraction keeps one representative's name), so the
//! name is read here, once, for the pictures ([`super::WorldNode`]) and the
//! world labels (`src/agents/words.rs`).

use crate::kb::{KbId, Reasoner};
use crate::logic::{ConstraintKind, Expr, Language, TimePointId};

/// One event of an update, as a world's name records it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NamedEvent<'a> {
    /// An execution; `before`: the time points it came before (an ordering
    /// postcondition's event), empty for a plain execution.
    Execution {
        /// The names of the time points not yet executed at the time.
        before: Vec<&'a str>,
    },
    /// The `skip` event of an execution some agent did not see: here it did not take place.
    Skip,
    /// An answer to a question: `yes`, `no` or `unsure`.
    Answer(&'a str),
    /// An event that tells nothing about the world (an intent, an
    /// explanation, a wait).
    Silent,
    /// A part the core does not build (a model file's own dotted name).
    Other(&'a str),
}

/// A world's name read as its first world and the events after it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorldName<'a> {
    /// The world the updates started from (`w1`).
    pub base: &'a str,
    /// The events, oldest first.
    pub events: Vec<NamedEvent<'a>>,
}

/// The event name of the unobserved execution's "nothing happened" event
/// (`src/update/actions.rs`, `unobserved`).
pub const SKIP_EVENT: &str = "skip";

impl<'a> WorldName<'a> {
    /// Read `name`: parts after the first `.` are events; a `before_<e>`
    /// part belongs to the execution before it.
    pub fn parse(name: &'a str) -> WorldName<'a> {
        let mut parts = name.split('.');
        let base = parts.next().unwrap_or_default();
        let mut events: Vec<NamedEvent<'a>> = Vec::new();
        for p in parts {
            if let Some(tp) = p.strip_prefix("before_") {
                if let Some(NamedEvent::Execution { before }) = events.last_mut() {
                    before.push(tp);
                    continue;
                }
                events.push(NamedEvent::Execution { before: vec![tp] });
                continue;
            }
            events.push(match p {
                "exec" => NamedEvent::Execution { before: vec![] },
                SKIP_EVENT => NamedEvent::Skip,
                "yes" | "no" | "unsure" => NamedEvent::Answer(p),
                "intent" | "explain" | "noop" => NamedEvent::Silent,
                other => NamedEvent::Other(other),
            });
        }
        WorldName { base, events }
    }

    /// Did the world come from a `skip` event: an execution some agent did
    /// not see did not take place in it (the world a non-observer believes)?
    pub fn nothing_happened(&self) -> bool {
        self.events.contains(&NamedEvent::Skip)
    }

    /// Has the name an execution with ordering conditions (`before_…`)? Its
    /// label then names the executed step from the world's records ([`executed_before`]).
    pub fn has_ordered_execution(&self) -> bool {
        self.events.iter().any(|e| matches!(e, NamedEvent::Execution { before } if !before.is_empty()))
    }
}

/// A time point executed in a world, as its execution record says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Executed {
    /// The executed time point.
    pub time_point: TimePointId,
    /// Does its record carry ordering conditions (`¬guard(o)`: it came
    /// before some predecessor, an execution event `exec.before_…`)?
    pub before_some: bool,
}

/// The time points executed in knowledge base `kb`, from its execution records.
pub fn executed_in(language: &Language, reasoner: &Reasoner, kb: KbId) -> Vec<Executed> {
    let mut out = Vec::new();
    for &c in reasoner.constraints(kb) {
        let info = language.constraint(c);
        if info.kind != ConstraintKind::Execution {
            continue;
        }
        let (time, others) = match &info.expr {
            Expr::Time(t) => (Some(*t), 0),
            Expr::And(parts) => (
                parts.iter().find_map(|p| if let Expr::Time(t) = p { Some(*t) } else { None }),
                parts.iter().filter(|p| !matches!(p, Expr::Time(_))).count(),
            ),
            _ => (None, 0),
        };
        if let Some(t) = time {
            out.push(Executed { time_point: t, before_some: others > 0 });
        }
    }
    out
}

/// The time point an execution event `exec.before_<e>…` executed, when the
/// world's records name exactly one: executed with ordering conditions, and
/// not one of the time points it came before. `None` when they do not tell.
pub fn executed_before(language: &Language, before: &[&str], executed: &[Executed]) -> Option<TimePointId> {
    let voc = language.vocabulary();
    let mut found = executed
        .iter()
        .filter(|x| x.before_some && !before.contains(&voc.time_point(x.time_point).name.as_str()))
        .map(|x| x.time_point);
    let first = found.next()?;
    found.all(|t| t == first).then_some(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_reads_as_its_base_and_events() {
        let n = WorldName::parse("w1.exec.exec.before_e_mug.before_e_glass.skip.yes.noop");
        assert_eq!(n.base, "w1");
        assert_eq!(
            n.events,
            [
                NamedEvent::Execution { before: vec![] },
                NamedEvent::Execution { before: vec!["e_mug", "e_glass"] },
                NamedEvent::Skip,
                NamedEvent::Answer("yes"),
                NamedEvent::Silent,
            ]
        );
        assert!(n.nothing_happened());
        assert!(!WorldName::parse("w1.exec").nothing_happened());
        assert_eq!(WorldName::parse("w2").events, []);
        assert_eq!(WorldName::parse("a.b").events, [NamedEvent::Other("b")]);
    }

    #[test]
    fn only_an_execution_with_ordering_conditions_is_ordered() {
        assert!(WorldName::parse("w1.exec.before_e_mug").has_ordered_execution());
        assert!(WorldName::parse("w1.skip.before_e_glass.noop").has_ordered_execution());
        for plain in ["w1", "w1.exec", "w1.exec.skip.yes", "w1.intent.explain"] {
            assert!(!WorldName::parse(plain).has_ordered_execution(), "{plain}");
        }
    }
}
