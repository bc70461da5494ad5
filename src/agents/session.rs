//! A run session: a [`Simulation`] that people can step through, play in,
//! replay and rewind (`docs/algorithm.md`, "The run session"). The session keeps
//! what changed the run as [`RunEvent`]s — an automated step, a person's
//! action, a person's answer — so that the same case, options and events
//! give the same run again: replaying them rebuilds it, and going back to an
//! earlier step replays up to it. The page's bindings and the CLI only
//! translate to and from it.

use super::agent::AgentKind;
use super::kept_trees::KeptTrees;
use super::simulator::{Advance, RunOptions, Simulation, MAX_STEPS};
use super::words::act_sentence;
use crate::cases::Case;
use crate::error::{Error, Result};
use crate::logic::AgentId;
use crate::search::{Act, ActKind};
use serde::{Deserialize, Serialize};

/// The most events a session records: every step is at most an advance, an
/// action and an answer, and a run has at most [`MAX_STEPS`] steps.
pub const MAX_RUN_EVENTS: usize = 4 * MAX_STEPS as usize + 16;

/// The most search-tree nodes a session keeps over all its decisions; past
/// it, later decisions keep no tree.
pub const MAX_KEPT_TREE_NODES: usize = 3_000_000;

/// What changed a run, in order: the run is these events replayed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case", deny_unknown_fields)]
pub enum RunEvent {
    /// One [`RunSession::advance`]; `steps`: the run's steps after it.
    Advance {
        /// Steps after the event.
        steps: usize,
    },
    /// A person playing `agent` took `action` (`None`: waited).
    Act {
        /// The person's agent, by its name in formulas.
        agent: String,
        /// The action's machine text, or `None` to wait.
        action: Option<String>,
        /// Steps after the event.
        steps: usize,
    },
    /// A person answered the waiting question (0 yes, 1 no, 2 unsure).
    Answer {
        /// The answer.
        answer: u8,
        /// Steps after the event.
        steps: usize,
    },
}

impl RunEvent {
    /// The run's steps after the event.
    pub fn steps(&self) -> usize {
        match self {
            RunEvent::Advance { steps } | RunEvent::Act { steps, .. } | RunEvent::Answer { steps, .. } => *steps,
        }
    }
}

/// Where a run stands.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Status {
    /// Nothing has been asked yet.
    Ready,
    /// Someone acted (or a person did): ask again.
    Acted,
    /// A person's turn: [`RunSession::people`] says what they may do.
    HumanTurn,
    /// A question waits for a person's answer.
    NeedsAnswer {
        /// Who asks.
        from: String,
        /// Who is asked.
        to: String,
        /// The question, in words.
        question: String,
    },
    /// The run has ended.
    Done,
}

impl Status {
    /// Each status's wire name (`status`) and its label for people.
    pub const LABELS: [(&'static str, &'static str); 5] = [
        ("ready", "Ready"),
        ("acted", "Acted"),
        ("human_turn", "Your turn"),
        ("needs_answer", "A question waits for your answer"),
        ("done", "Done"),
    ];

    /// The status's wire name (`ready`, `acted`, `human_turn`, `needs_answer`, `done`).
    pub fn wire_name(&self) -> &'static str {
        let i = match self {
            Status::Ready => 0,
            Status::Acted => 1,
            Status::HumanTurn => 2,
            Status::NeedsAnswer { .. } => 3,
            Status::Done => 4,
        };
        Status::LABELS[i].0
    }

    /// The status for people.
    pub fn label(&self) -> &'static str {
        Status::LABELS.iter().find(|(w, _)| *w == self.wire_name()).map_or("", |(_, l)| l)
    }
}

impl RunEvent {
    /// The event's wire name (`advance`, `act`, `answer`).
    pub fn wire_name(&self) -> &'static str {
        match self {
            RunEvent::Advance { .. } => "advance",
            RunEvent::Act { .. } => "act",
            RunEvent::Answer { .. } => "answer",
        }
    }
}

/// One action a person may take now.
#[derive(Clone, Debug, Serialize)]
pub struct ActionChoice {
    /// Machine text, e.g. `execute e_mug` (give it to [`RunSession::act`]).
    pub action: String,
    /// The line for people.
    pub words: String,
    /// `execution`, `explanation`, `question` or `intent`.
    pub kind: ActKind,
    #[serde(skip)]
    act: Act,
}

/// A person of the team and what they may do now.
#[derive(Clone, Debug, Serialize)]
pub struct Person {
    /// Name in formulas.
    pub agent: String,
    /// Name for people.
    pub label: String,
    /// The actions open to them.
    pub options: Vec<ActionChoice>,
}

/// Where a search of the session stands, for a progress display and a stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Iterations done in the current search.
    pub done: u32,
    /// Iterations it may run.
    pub total: u32,
    /// The run's steps when the advance began.
    pub steps: usize,
    /// The index of the first decision of that advance.
    pub decision: usize,
}

/// A run that people step through and play in, with its events.
pub struct RunSession {
    sim: Simulation,
    case_name: String,
    team: Vec<AgentKind>,
    status: Status,
    events: Vec<RunEvent>,
    /// The number of decisions recorded after each step (index: steps).
    decisions_at: Vec<usize>,
    people: Vec<Person>,
}

impl RunSession {
    /// A session of `team` (one kind per agent) on `case`, keeping the search
    /// trees `options.keep_tree` says while they fit in [`MAX_KEPT_TREE_NODES`]
    /// (the page keeps every one, `KeptTrees::All`).
    pub fn new(case: Case, team: &[AgentKind], options: RunOptions) -> Result<Self> {
        let case_name = case.name.clone();
        let sim = Simulation::new(case, team, options)?;
        let mut s = RunSession {
            sim,
            case_name,
            team: team.to_vec(),
            status: Status::Ready,
            events: Vec::new(),
            decisions_at: Vec::new(),
            people: Vec::new(),
        };
        s.sync();
        Ok(s)
    }

    /// The simulation (its record, history, trees and workspace).
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The run's record, the session consumed.
    pub fn into_record(self) -> super::simulator::RunRecord {
        self.sim.into_record()
    }

    /// The simulation, for reading states that need the workspace.
    pub fn sim_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// The case's title for people.
    pub fn case_name(&self) -> &str {
        &self.case_name
    }

    /// The team, by agent.
    pub fn team(&self) -> &[AgentKind] {
        &self.team
    }

    /// Where the run stands.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// The events so far (give them to [`RunSession::replay`] to rebuild the run).
    pub fn events(&self) -> &[RunEvent] {
        &self.events
    }

    /// At a person's turn: what each person may do.
    pub fn people(&self) -> &[Person] {
        &self.people
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.sim.record().steps.len()
    }

    /// The decisions whose search tree is kept.
    pub fn trees(&self) -> Vec<usize> {
        (0..self.sim.record().decisions.len()).filter(|&i| self.sim.tree(i).is_some()).collect()
    }

    /// After every new step, the number of decisions so far; stop keeping
    /// trees past [`MAX_KEPT_TREE_NODES`].
    fn sync(&mut self) {
        while self.decisions_at.len() <= self.steps() {
            self.decisions_at.push(self.sim.record().decisions.len());
        }
        if self.sim.kept_tree_nodes() > MAX_KEPT_TREE_NODES {
            self.sim.keep_trees(KeptTrees::None);
        }
    }

    fn record_event(&mut self, event: RunEvent) -> Result<()> {
        if self.events.len() >= MAX_RUN_EVENTS {
            return Err(Error::limit("events", format!("a run records at most {MAX_RUN_EVENTS} events")));
        }
        self.events.push(event);
        Ok(())
    }

    /// The agent called `name` in formulas.
    pub fn agent(&self, name: &str) -> Result<AgentId> {
        self.sim
            .workspace()
            .language
            .agent(name)
            .ok_or_else(|| Error::invalid("agent", format!("unknown agent {name:?}")))
    }

    /// Ask the team once ([`Simulation::advance`]); `progress` is asked
    /// during the searches and stops them when it says so. Once the run has
    /// ended this records nothing.
    pub fn advance(&mut self, progress: &mut dyn FnMut(Progress) -> bool) -> Result<()> {
        if self.sim.is_done() {
            self.status = Status::Done;
            return Ok(());
        }
        if matches!(self.status, Status::HumanTurn) {
            return Err(Error::invalid("advance", "it is a person's turn: take an action or wait"));
        }
        let total = self.sim.record().options.iterations;
        let (steps, decision) = (self.steps(), self.sim.record().decisions.len());
        let mut stop = |done| progress(Progress { done, total, steps, decision });
        let r = self.sim.advance(&mut stop)?;
        self.people.clear();
        self.status = match r {
            Advance::Acted => Status::Acted,
            Advance::Done => Status::Done,
            Advance::NeedsAnswer { from, to, question } => Status::NeedsAnswer { from, to, question },
            Advance::HumanTurn { .. } => {
                self.people = self.options();
                Status::HumanTurn
            }
        };
        self.record_event(RunEvent::Advance { steps: self.steps() })?;
        self.sync();
        Ok(())
    }

    /// Advance until the run ends or a person must act or answer.
    pub fn advance_to_end(&mut self, progress: &mut dyn FnMut(Progress) -> bool) -> Result<()> {
        loop {
            self.advance(progress)?;
            if !matches!(self.status, Status::Acted) {
                return Ok(());
            }
        }
    }

    /// The actions of every person in the team, now.
    fn options(&mut self) -> Vec<Person> {
        let mut out = Vec::new();
        for (i, &k) in self.team.iter().enumerate() {
            if k != AgentKind::Human {
                continue;
            }
            let a = AgentId::new(i as u8);
            let acts = self.sim.human_options(a);
            let language = &self.sim.workspace().language;
            let options = acts
                .into_iter()
                .map(|act| ActionChoice {
                    action: act.text(language),
                    words: act_sentence(language, self.sim.text(), a, &act),
                    kind: act.kind(),
                    act,
                })
                .collect();
            out.push(Person {
                agent: language.agent_name(a).to_string(),
                label: self.sim.text().agent(a).to_string(),
                options,
            });
        }
        out
    }

    /// A person's action (one of [`RunSession::people`]'s options, by its
    /// machine text), or `None` to wait.
    pub fn act(&mut self, agent: &str, action: Option<String>) -> Result<()> {
        if !matches!(self.status, Status::HumanTurn) {
            return Err(Error::invalid("action", "it is not a person's turn now"));
        }
        let a = self.agent(agent)?;
        let act = match &action {
            None => None,
            Some(text) => {
                let person = self.people.iter().find(|p| p.agent == agent);
                let choice = person.and_then(|p| p.options.iter().find(|o| &o.action == text));
                match choice {
                    Some(c) => Some(c.act.clone()),
                    None => {
                        return Err(Error::invalid("action", format!("{text:?} is not among {agent}'s actions now")))
                    }
                }
            }
        };
        self.sim.human_act(a, act)?;
        self.people.clear();
        self.status = if self.sim.is_done() { Status::Done } else { Status::Acted };
        self.record_event(RunEvent::Act { agent: agent.to_string(), action, steps: self.steps() })?;
        self.sync();
        Ok(())
    }

    /// A person's answer to the waiting question: 0 yes, 1 no, 2 I don't know.
    pub fn answer(&mut self, answer: u8) -> Result<()> {
        if !matches!(self.status, Status::NeedsAnswer { .. }) {
            return Err(Error::invalid("answer", "no question is waiting for an answer"));
        }
        if answer > 2 {
            return Err(Error::invalid("answer", "0 (yes), 1 (no) or 2 (I don't know)"));
        }
        self.sim.answer(answer)?;
        self.status = if self.sim.is_done() { Status::Done } else { Status::Acted };
        self.record_event(RunEvent::Answer { answer, steps: self.steps() })?;
        self.sync();
        Ok(())
    }

    /// Replay recorded events (the same case, options and events give the
    /// same run); with `until`, stop right after the event that took the run
    /// to `until` steps. An event whose replay ends at another step count is
    /// an error naming it (a time limit makes runs unrepeatable).
    pub fn replay(
        &mut self,
        events: &[RunEvent],
        until: Option<usize>,
        progress: &mut dyn FnMut(Progress) -> bool,
    ) -> Result<()> {
        if events.len() > MAX_RUN_EVENTS {
            return Err(Error::limit("events", format!("at most {MAX_RUN_EVENTS} events")));
        }
        if until == Some(0) {
            return Ok(());
        }
        for (i, e) in events.iter().enumerate() {
            match e {
                RunEvent::Advance { .. } => self.advance(progress)?,
                RunEvent::Act { agent, action, .. } => self.act(agent, action.clone())?,
                RunEvent::Answer { answer, .. } => self.answer(*answer)?,
            }
            if self.steps() != e.steps() {
                return Err(Error::invalid(
                    format!("events[{i}]"),
                    format!(
                        "the replay differs from the record: {} steps instead of {} (a time limit makes runs unrepeatable)",
                        self.steps(),
                        e.steps()
                    ),
                ));
            }
            if until == Some(self.steps()) {
                break;
            }
        }
        Ok(())
    }

    /// Go back to step `steps` for good: `fresh` (a new session on the same
    /// case, team and options) replays this session's events up to it and
    /// takes its place; the later steps are dropped. Nothing changes if the
    /// run has not gone past `steps`.
    pub fn truncate(
        &mut self,
        steps: usize,
        fresh: impl FnOnce() -> Result<RunSession>,
        progress: &mut dyn FnMut(Progress) -> bool,
    ) -> Result<()> {
        if steps >= self.steps() {
            return Ok(());
        }
        let mut fresh = fresh()?;
        fresh.replay(&self.events, Some(steps), progress)?;
        *self = fresh;
        Ok(())
    }

    /// The decisions asked for at each position p (0: the start; p: after
    /// step p), i.e. before step p + 1 or, at the end, after the last step.
    pub fn positions(&self) -> Vec<Vec<usize>> {
        let n = self.decisions_at.len();
        (0..n)
            .map(|p| {
                let from = self.decisions_at[p];
                let to = self.decisions_at.get(p + 1).copied().unwrap_or(self.sim.record().decisions.len());
                (from..to).collect()
            })
            .collect()
    }
}
