//! The paper's actions as action models (paper, "Dynamic Model of
//! Evolution"): execution (with the ordering postcondition), intent
//! announcement, explanation, question (three events) and noop; and,
//! beyond the paper, an execution some agents do not see
//! (`docs/algorithm.md`, "Partially observable execution").

use super::action_model::{ActionKind, ActionModel, Event, PostLiteral};
use crate::error::{Error, Result};
use crate::logic::{AgentId, ConstraintId, ConstraintKind, Expr, Formula, Language, TimePointId};
use crate::model::Plausibility;

/// Most predecessors (ordering constraints into one time point) an execution
/// action may have: its action model has one event per subset of them.
pub const MAX_PREDECESSORS: usize = 8;

/// An ordering constraint `o = ⟨e_j, e_i, guard(o)⟩` into the executed time point.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Predecessor {
    /// The time point `e_j` that must come first when the guard holds.
    pub time_point: TimePointId,
    /// `guard(o)`.
    pub guard: Expr,
}

/// Execution of `e` by `agent`, seen by the agents the language gives for
/// `e` ([`Language::observers`]; everyone by default): [`execution_seen_by`].
pub fn execution(
    language: &mut Language,
    agent: AgentId,
    e: TimePointId,
    predecessors: &[Predecessor],
) -> Result<ActionModel> {
    let observers = language.observers(e).map(<[AgentId]>::to_vec);
    execution_seen_by(language, agent, e, predecessors, observers.as_deref())
}

/// Execution of `e` by `agent` seen by `observers` (`None`: everyone, the
/// paper's public execution, [`public_execution`]). When some agent does not
/// observe it, the public events plus `skip` ([`unobserved`]), and the
/// execution records are noted in the language as unobserved
/// ([`Language::note_unobserved_record`]). The actor must observe.
pub fn execution_seen_by(
    language: &mut Language,
    agent: AgentId,
    e: TimePointId,
    predecessors: &[Predecessor],
    observers: Option<&[AgentId]>,
) -> Result<ActionModel> {
    let public = public_execution(language, agent, e, predecessors)?;
    let Some(observers) = observers else { return Ok(public) };
    let Some(observers) = language.observer_set(observers)? else { return Ok(public) };
    if !observers.contains(&agent) {
        return Err(Error::invalid(
            "",
            format!(
                "the observers of {} must include {}, who executes it",
                language.vocabulary().time_point(e).name,
                language.agent_name(agent)
            ),
        ));
    }
    for event in public.events() {
        for lit in &event.postcondition {
            language.note_unobserved_record(lit.constraint, e);
        }
    }
    unobserved(&public, &observers)
}

/// Execution of `e` by `agent` seen by everyone: pre `B_a sat(e)`; post adds `e ∧ ⋀ ¬guard(o)`
/// over the ordering constraints whose predecessor has not been executed.
/// Built as the paper's cross product of equi-plausible events, one per
/// subset of unexecuted predecessors (the preconditions are exclusive).
pub fn public_execution(
    language: &mut Language,
    agent: AgentId,
    e: TimePointId,
    predecessors: &[Predecessor],
) -> Result<ActionModel> {
    if predecessors.len() > MAX_PREDECESSORS {
        return Err(Error::limit(
            "",
            format!(
                "time point {} has {} predecessors (at most {MAX_PREDECESSORS})",
                language.vocabulary().time_point(e).name,
                predecessors.len()
            ),
        ));
    }
    let executed = language.intern(&Expr::Time(e), ConstraintKind::Query)?;
    let can = Formula::Sat(executed).believed_by(agent);
    let mut events = Vec::new();
    for subset in 0u32..(1 << predecessors.len()) {
        let mut pre = vec![can.clone()];
        let mut post = vec![Expr::Time(e)];
        let mut name = String::from("exec");
        for (j, p) in predecessors.iter().enumerate() {
            let done = language.intern(&Expr::Time(p.time_point), ConstraintKind::Query)?;
            if subset >> j & 1 == 1 {
                pre.push(Formula::Entailed(done).not());
                post.push(p.guard.clone().not());
                name.push_str(&format!(".before_{}", language.vocabulary().time_point(p.time_point).name));
            } else {
                pre.push(Formula::Entailed(done));
            }
        }
        let record = language.intern(&Expr::and(post), ConstraintKind::Execution)?;
        events.push(Event {
            name,
            precondition: Formula::all(pre),
            postcondition: vec![PostLiteral { constraint: record, add: true }],
        });
    }
    let n = events.len();
    let agents = language.agents().len();
    ActionModel::new(
        ActionKind::Execution { agent, time_point: e },
        events,
        Plausibility::uniform(agents, n),
        (0..n).collect(),
    )
}

/// The action `public` seen only by `observers` (`docs/algorithm.md`,
/// "Partially observable execution"): its events plus a last event `skip`
/// (pre `⊤`, no post). An observer keeps its classes and ranks of the
/// events and has `skip` in a class of its own; every other agent has all
/// of them in one class, `skip` strictly more plausible than every event
/// (rank 0; an event of rank `r` gets `r + 1`). Designated: `public`'s.
pub fn unobserved(public: &ActionModel, observers: &[AgentId]) -> Result<ActionModel> {
    let n = public.events().len();
    let order = public.order();
    let agents = order.agents();
    if let Some(a) = observers.iter().find(|a| a.index() >= agents) {
        return Err(Error::invalid("observers", format!("no agent {}", a.index())));
    }
    let mut events = public.events().to_vec();
    if events.iter().any(|e| e.name == "skip") {
        return Err(Error::invalid("events", "the action already has an event named skip"));
    }
    events.push(Event { name: "skip".into(), precondition: Formula::True, postcondition: vec![] });
    let mut class = Vec::with_capacity(agents);
    let mut rank = Vec::with_capacity(agents);
    for a in 0..agents {
        let (c, r) = (order.classes_of(a), order.ranks_of(a));
        if observers.iter().any(|o| o.index() == a) {
            let fresh = c.iter().copied().max().unwrap_or(0) + 1;
            class.push(c.iter().copied().chain([fresh]).collect());
            rank.push(r.iter().copied().chain([0]).collect());
        } else {
            class.push(vec![0; n + 1]);
            rank.push(r.iter().map(|&x| x + 1).chain([0]).collect());
        }
    }
    let order = Plausibility::new(agents, n + 1, class, rank)?;
    ActionModel::new(public.kind().clone(), events, order, public.designated().to_vec())
}

/// Intent announcement of `c` by `agent`: pre `B_a sat(c)`, post `in(c)`.
pub fn intent(language: &mut Language, agent: AgentId, c: &Expr) -> Result<ActionModel> {
    let id = language.intern(c, ConstraintKind::Intent)?;
    Ok(intent_of(language, agent, id))
}

/// Intent announcement of an interned constraint.
pub fn intent_of(language: &Language, agent: AgentId, c: ConstraintId) -> ActionModel {
    let event = Event {
        name: "intent".into(),
        precondition: Formula::Sat(c).believed_by(agent),
        postcondition: vec![PostLiteral { constraint: c, add: true }],
    };
    ActionModel::public(ActionKind::Intent { agent, constraint: c }, language.agents().len(), event)
}

fn check_explainable(f: &Formula, what: &str) -> Result<()> {
    if f.is_explainable() {
        Ok(())
    } else {
        Err(Error::invalid("formula", format!("{what} must be of the form !φ, B[a] φ or in(c)")))
    }
}

/// Explanation of `φ` by `agent` (`φ ::= ¬φ | B_b φ | in(c)`): pre `B_a φ`, no post.
pub fn explanation(language: &Language, agent: AgentId, formula: Formula) -> Result<ActionModel> {
    check_explainable(&formula, "an explained formula")?;
    let event =
        Event { name: "explain".into(), precondition: formula.clone().believed_by(agent), postcondition: vec![] };
    Ok(ActionModel::public(ActionKind::Explanation { agent, formula }, language.agents().len(), event))
}

/// Question from `from` to `to` about `φ`: three events told apart by
/// everyone, pre `B_b φ`, `B_b ¬φ`, `¬B_b φ ∧ ¬B_b ¬φ`; all designated.
pub fn question(language: &Language, from: AgentId, to: AgentId, formula: Formula) -> Result<ActionModel> {
    check_explainable(&formula, "a question's formula")?;
    if from == to {
        return Err(Error::invalid("to", "an agent cannot ask itself"));
    }
    let yes = formula.clone().believed_by(to);
    let no = formula.clone().not().believed_by(to);
    let events = vec![
        Event { name: "yes".into(), precondition: yes.clone(), postcondition: vec![] },
        Event { name: "no".into(), precondition: no.clone(), postcondition: vec![] },
        Event { name: "unsure".into(), precondition: yes.not().and(no.not()), postcondition: vec![] },
    ];
    let agents = language.agents().len();
    ActionModel::new(
        ActionKind::Question { from, to, formula },
        events,
        Plausibility::discrete(agents, 3),
        vec![0, 1, 2],
    )
}

/// The answer to a question, announced by the asked agent: the matching
/// precondition as a public event (0 = yes, 1 = no, 2 = unsure).
pub fn answer(language: &Language, to: AgentId, formula: &Formula, answer: usize) -> Result<ActionModel> {
    check_explainable(formula, "a question's formula")?;
    let yes = formula.clone().believed_by(to);
    let no = formula.clone().not().believed_by(to);
    let (name, pre) = match answer {
        0 => ("yes", yes),
        1 => ("no", no),
        2 => ("unsure", yes.not().and(no.not())),
        _ => return Err(Error::invalid("answer", "an answer is 0 (yes), 1 (no) or 2 (unsure)")),
    };
    let event = Event { name: name.into(), precondition: pre, postcondition: vec![] };
    Ok(ActionModel::public(ActionKind::Custom, language.agents().len(), event))
}

/// Noop: `agent` waits; nothing changes.
pub fn noop(language: &Language, agent: AgentId) -> ActionModel {
    let event = Event { name: "noop".into(), precondition: Formula::True, postcondition: vec![] };
    ActionModel::public(ActionKind::Noop { agent }, language.agents().len(), event)
}

/// The same action without the actor's epistemic precondition: every
/// conjunct `B_actor …` of an event's precondition is dropped. This is what
/// an observer applies when an action happened that its model said the actor
/// would not take (e.g. a Pike teammate acting on beliefs an explanation
/// should have changed): the physical effect is certain, the inference about
/// the actor's beliefs is not.
pub fn without_actor_beliefs(model: &ActionModel, actor: AgentId) -> Result<ActionModel> {
    fn strip(f: &Formula, actor: AgentId) -> Formula {
        match f {
            Formula::Believes { agent, .. } if *agent == actor => Formula::True,
            Formula::And(parts) => Formula::all(
                parts
                    .iter()
                    .filter(|p| !matches!(p, Formula::Believes { agent, .. } if *agent == actor))
                    .cloned()
                    .collect(),
            ),
            other => other.clone(),
        }
    }
    let events =
        model.events().iter().map(|e| Event { precondition: strip(&e.precondition, actor), ..e.clone() }).collect();
    ActionModel::new(model.kind().clone(), events, model.order().clone(), model.designated().to_vec())
}
