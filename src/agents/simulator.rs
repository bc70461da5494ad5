//! The team simulator (paper, "Experiment Results"; `docs/algorithm.md` "The team
//! simulator"): each agent starts from its own state, the ego is asked first
//! after every action, every action is applied to every agent's state and to
//! the truth (an execution some agents do not see with its observers:
//! `docs/algorithm.md`, "Partially observable execution (beyond the paper)"),
//! questions are answered by the asked agent from its own state, and the run
//! ends when nobody acts or at a step cap.

use super::agent::{AgentKind, Decision, TeamAgent};
use super::kept_trees::KeptTrees;
use super::words::{act_sentence, formula_sentence, unseen_sentence};
use crate::cases::{Case, CaseText};
use crate::error::{Error, Result};
use crate::logic::{AgentId, ConstraintKind, Formula};
use crate::search::{Act, RootAction, StateId, StopReason, Tree, Workspace, MAX_ITERATIONS};
use rand::rngs::StdRng;
use rand::SeedableRng;

/// Default step cap of a run.
pub const DEFAULT_MAX_STEPS: u32 = 40;
/// Most steps a run may be given.
pub const MAX_STEPS: u32 = 1000;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// The truth's KB entails `suc`.
    Success,
    /// The truth's KB is inconsistent.
    Failure,
    /// Neither: nobody acts (or the step cap was hit).
    Hang,
}

impl Outcome {
    /// Every outcome, in the order of the enum.
    pub const ALL: [Outcome; 3] = [Outcome::Success, Outcome::Failure, Outcome::Hang];

    /// The outcome's one name on the wire and in run records (`success`, `failure`, `hang`).
    pub fn wire_name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::Failure => "failure",
            Outcome::Hang => "hang",
        }
    }

    /// The outcome for people (`Success`, `Failure`, `Nobody acts: unfinished`).
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Success => "Success",
            Outcome::Failure => "Failure",
            Outcome::Hang => "Nobody acts: unfinished",
        }
    }
}

/// Options of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RunOptions {
    /// MCTS iterations per decision.
    pub iterations: u32,
    /// The seed; same seed, same run.
    pub seed: u64,
    /// Step cap (actions taken, answers included).
    pub max_steps: u32,
    /// The search trees kept: none, one decision's or every one
    /// ([`KeptTrees`]); a record writes it as that decision's index, or
    /// `null` for none and every one, so what is kept never changes a record's bytes.
    pub keep_tree: KeptTrees,
    /// Patience (an extension beyond the paper; `docs/algorithm.md`, "Patience"):
    /// when nobody acts, everyone is asked again instead of ending the run, and
    /// an agent that has waited this many callbacks in a row while nobody acted
    /// takes its best non-wait action. `None` (the default): the paper's agents.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patience: Option<u32>,
}

/// Most patience a run may be given (callbacks waited in a row).
pub const MAX_PATIENCE: u32 = 100;

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            iterations: 1000,
            seed: 0,
            max_steps: DEFAULT_MAX_STEPS,
            keep_tree: KeptTrees::None,
            patience: None,
        }
    }
}

/// What a call to [`Simulation::advance`] did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Advance {
    /// An agent acted (the step is the last one in the record).
    Acted,
    /// No automated agent acts: a person may act now (or wait, which ends the run).
    HumanTurn {
        /// The people in the team.
        agents: Vec<String>,
    },
    /// An agent asked a person a question: answer it with [`Simulation::answer`].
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

/// One agent's decision, as data.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DecisionRecord {
    /// Index of this decision in the run.
    pub index: usize,
    /// The agent.
    pub agent: String,
    /// The subroutine of Algorithm 1 (`None`: nothing to search).
    pub subroutine: Option<String>,
    /// The chosen action (`None`: wait).
    pub action: Option<String>,
    /// The root's actions with scores and visits.
    pub root: Vec<RootAction>,
    /// Iterations run.
    pub iterations: u32,
    /// Why the search stopped.
    pub stop: Option<StopReason>,
    /// The agent had run out of patience and took its best non-wait action
    /// instead of waiting (only with `RunOptions::patience`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub impatient: bool,
}

/// A belief of one agent that changed with a step.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct BeliefChange {
    /// The agent.
    pub agent: String,
    /// What it now believes, in words.
    pub now_believes: String,
    /// Gained (true) or lost (false).
    pub gained: bool,
}

/// One step of a run: who did what.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepRecord {
    /// Step number (1-based).
    pub step: u32,
    /// The actor.
    pub agent: String,
    /// The action (machine text).
    pub action: String,
    /// The line for people.
    pub words: String,
    /// The decisions asked for before this step.
    pub decisions: Vec<usize>,
    /// Beliefs that changed (as seen at the true world).
    pub changes: Vec<BeliefChange>,
    /// Who saw the execution, when not everybody did (`docs/algorithm.md`,
    /// "Partially observable execution (beyond the paper)"); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observed_by: Option<Vec<String>>,
}

/// A whole run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunRecord {
    /// The case id.
    pub case: String,
    /// The team, by agent.
    pub team: Vec<AgentKind>,
    /// The options.
    pub options: RunOptions,
    /// The steps.
    pub steps: Vec<StepRecord>,
    /// Every decision asked for.
    pub decisions: Vec<DecisionRecord>,
    /// How the run ended.
    pub outcome: Outcome,
    /// Did the step cap end the run?
    pub step_cap_hit: bool,
    /// On failure: does every agent believe execution failed?
    pub all_believe_failure: bool,
    /// On success: does every agent believe execution succeeded?
    pub all_believe_success: bool,
    /// The transcript for people, one line per step, with the outcome.
    pub transcript: Vec<String>,
}

/// The states of a run at one moment: the truth and each agent's own.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StepStates {
    /// The truth `(M, {w*})`.
    pub truth: StateId,
    /// Each agent's state, by agent index.
    pub agents: Vec<StateId>,
}

/// A team on a case: the workspace, the agents, the truth.
///
/// Read it through its accessors. `ws`, `agents`, `ego` and `record` are
/// still public only for the benchmark and experiment commands
/// (`src/cli/bench/`, `src/cli/experiment/`) and `tests/kb_engines.rs`, which
/// are to move to [`Simulation::workspace_mut`], [`Simulation::decide_alone`],
/// [`Simulation::ego`] and [`Simulation::record`].
pub struct Simulation {
    /// The shared workspace (read it with [`Simulation::workspace`]).
    ws: Workspace,
    text: CaseText,
    case_id: String,
    /// The ego (read it with [`Simulation::ego`]).
    ego: AgentId,
    /// The agents, by agent index (read them with [`Simulation::agents`]).
    agents: Vec<TeamAgent>,
    truth: StateId,
    /// The record so far (read it with [`Simulation::record`]).
    record: RunRecord,
    trees: Vec<(usize, Tree)>,
    /// Nodes of the kept trees, counted as they are kept.
    kept_nodes: usize,
    /// The truth and every agent's state before the first step and after each.
    history: Vec<StepStates>,
    trees_let_go: bool,
    done: bool,
    pending: Option<(AgentId, Act, Vec<usize>)>,
    /// Per agent: callbacks waited in a row while nobody acted (patience).
    waited: Vec<u32>,
    /// Rounds in which nobody acted since the last action (patience).
    round: u32,
}

impl Simulation {
    /// Set up a team (one kind per agent) on a case.
    pub fn new(case: Case, team: &[AgentKind], options: RunOptions) -> Result<Self> {
        if team.len() != case.language.agents().len() {
            return Err(Error::invalid(
                "team",
                format!("the case has {} agents; the team names {}", case.language.agents().len(), team.len()),
            ));
        }
        if options.iterations == 0 || options.iterations > MAX_ITERATIONS {
            return Err(Error::invalid("iterations", format!("between 1 and {MAX_ITERATIONS}")));
        }
        if options.max_steps == 0 || options.max_steps > MAX_STEPS {
            return Err(Error::invalid("max_steps", format!("between 1 and {MAX_STEPS}")));
        }
        if options.patience.is_some_and(|p| p == 0 || p > MAX_PATIENCE) {
            return Err(Error::invalid("patience", format!("between 1 and {MAX_PATIENCE}")));
        }
        let mut ws = Workspace::new(case.language, case.reasoner, case.library)?;
        let truth = ws.intern(&case.initial);
        let mut agents = Vec::new();
        for (i, &kind) in team.iter().enumerate() {
            agents.push(TeamAgent::new(&mut ws, kind, AgentId::new(i as u8), &case.initial)?);
        }
        let history = vec![StepStates { truth, agents: agents.iter().map(|a| a.state).collect() }];
        let record = RunRecord {
            case: case.id.clone(),
            team: team.to_vec(),
            options,
            steps: vec![],
            decisions: vec![],
            outcome: Outcome::Hang,
            step_cap_hit: false,
            all_believe_failure: false,
            all_believe_success: false,
            transcript: vec![],
        };
        Ok(Simulation {
            ws,
            text: case.text,
            case_id: case.id,
            ego: case.ego,
            agents,
            truth,
            record,
            trees: vec![],
            kept_nodes: 0,
            history,
            trees_let_go: false,
            done: false,
            pending: None,
            waited: vec![0; team.len()],
            round: 0,
        })
    }

    /// Has the run ended?
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The run's record so far.
    pub fn record(&self) -> &RunRecord {
        &self.record
    }

    /// The run's record, the simulation consumed.
    pub fn into_record(self) -> RunRecord {
        self.record
    }

    /// The shared workspace: language, reasoner, states.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// The shared workspace, e.g. to set the reasoner's clock for a measurement.
    pub fn workspace_mut(&mut self) -> &mut Workspace {
        &mut self.ws
    }

    /// The case's words.
    pub fn text(&self) -> &CaseText {
        &self.text
    }

    /// The case id.
    pub fn case_id(&self) -> &str {
        &self.case_id
    }

    /// The ego (asked first after every action).
    pub fn ego(&self) -> AgentId {
        self.ego
    }

    /// The agents, by agent index.
    pub fn agents(&self) -> &[TeamAgent] {
        &self.agents
    }

    /// The truth `(M, {w*})` now.
    pub fn truth(&self) -> StateId {
        self.truth
    }

    /// Nodes in the kept search trees (a running count, kept as trees are kept and let go).
    pub fn kept_tree_nodes(&self) -> usize {
        self.kept_nodes
    }

    /// Agent `a`'s decision from its state now, its search seeded with
    /// `seed` itself and its tree kept in the result, without recording or
    /// taking a step: the decision `epike bench --only decisions` times.
    pub fn decide_alone(&mut self, a: AgentId, iterations: u32, seed: u64) -> Result<Decision> {
        let Some(agent) = self.agents.get(a.index()) else {
            return Err(Error::invalid("agent", format!("no agent {} in the team", a.index())));
        };
        Ok(agent.decide(&mut self.ws, iterations, StdRng::seed_from_u64(seed), true, &mut |_| false))
    }

    /// Keep these search trees from now on ([`RunOptions::keep_tree`]; the
    /// record's bytes stay the same, [`KeptTrees`]).
    pub fn keep_trees(&mut self, kept: KeptTrees) {
        self.record.options.keep_tree = kept;
    }

    /// The kept search tree of decision `index`, if any.
    pub fn tree(&self, index: usize) -> Option<&Tree> {
        self.trees.iter().find(|(i, _)| *i == index).map(|(_, t)| t)
    }

    /// The states before the first step (index 0) and after each step.
    pub fn history(&self) -> &[StepStates] {
        &self.history
    }

    /// Free the workspace's states that neither a step of [`Simulation::history`],
    /// an agent, nor a kept tree refers to, with every cache
    /// ([`Workspace::compact`]); the states kept get new ids, here and in the
    /// trees. Returns false (nothing changed) while the reasoner keeps a trace.
    pub fn compact(&mut self) -> bool {
        let mut keep: Vec<StateId> = vec![self.truth];
        keep.extend(self.agents.iter().map(|a| a.state));
        for h in &self.history {
            keep.push(h.truth);
            keep.extend(&h.agents);
        }
        for (_, tree) in &self.trees {
            keep.extend(tree.nodes.iter().map(|n| n.state));
        }
        let Some(map) = self.ws.compact(&keep) else { return false };
        let new = |id: StateId| map.get(id).expect("a state the simulation holds was kept");
        self.truth = new(self.truth);
        for a in &mut self.agents {
            a.state = new(a.state);
        }
        for h in &mut self.history {
            h.truth = new(h.truth);
            for s in &mut h.agents {
                *s = new(*s);
            }
        }
        for (_, tree) in &mut self.trees {
            for n in &mut tree.nodes {
                n.state = new(n.state);
            }
        }
        true
    }

    /// Before a decision: compact when the workspace holds more than half
    /// of what a search may store (`docs/algorithm.md`, "Limits"), so each
    /// decision finds room and the run's peak stays near the bound.
    /// If the kept trees alone hold more than that, they are let go (and no
    /// more are kept): a run's storage stays bounded even on a page that keeps
    /// every tree.
    fn make_room(&mut self) {
        let half = self.ws.max_stored / 2;
        if self.ws.stored() <= half || !self.compact() {
            return;
        }
        let all = self.record.options.keep_tree == KeptTrees::All;
        if self.ws.stored() > half && (!self.trees.is_empty() || all) {
            self.trees.clear();
            self.kept_nodes = 0;
            if all {
                self.record.options.keep_tree = KeptTrees::None;
            }
            self.trees_let_go = true;
            self.compact();
        }
    }

    /// Were the kept trees let go to make room ([`Workspace::max_stored`])?
    pub fn trees_let_go(&self) -> bool {
        self.trees_let_go
    }

    fn rng(&self, agent: AgentId) -> StdRng {
        let step = self.record.steps.len() as u64;
        let mix = self.record.options.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15)
            ^ (step << 8 | agent.index() as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        // A round of asking again (patience) is a new callback: a new search.
        let mix = if self.round == 0 { mix } else { mix ^ u64::from(self.round).wrapping_mul(0x94d0_49bb_1331_11eb) };
        StdRng::seed_from_u64(mix)
    }

    /// Ask agents in turn (ego first); the first that acts gives the step.
    /// `stop` can cut a search short (a deadline or a cancel).
    pub fn decide(&mut self, stop: &mut dyn FnMut(u32) -> bool) -> Option<(AgentId, Act, Vec<usize>)> {
        let n = self.agents.len();
        let order: Vec<AgentId> =
            std::iter::once(self.ego).chain((0..n as u8).map(AgentId::new).filter(|&a| a != self.ego)).collect();
        let mut asked = Vec::new();
        for a in order {
            if self.agents[a.index()].kind == AgentKind::Human {
                continue;
            }
            self.make_room();
            let index = self.record.decisions.len();
            let keep = self.record.options.keep_tree.keeps(index);
            let rng = self.rng(a);
            // Out of patience: search without waiting at the root.
            let out_of_patience = self.record.options.patience.is_some_and(|p| self.waited[a.index()] >= p);
            let iterations = self.record.options.iterations;
            let mut d = self.agents[a.index()].decide_with(&mut self.ws, iterations, rng, keep, !out_of_patience, stop);
            let impatient = out_of_patience && d.act.is_some();
            self.record.decisions.push(DecisionRecord {
                index,
                agent: self.text.agent(a).to_string(),
                subroutine: d.goal.map(|g| g.wire_name().to_string()),
                action: d.act.as_ref().map(|x| x.text(&self.ws.language)),
                root: d.root.clone(),
                iterations: d.iterations,
                stop: d.stop,
                impatient,
            });
            asked.push(index);
            let act = d.act.clone();
            if let Some(t) = d.tree.take() {
                self.kept_nodes += t.nodes.len();
                self.trees.push((index, t));
            }
            if let Some(act) = act {
                return Some((a, act, asked));
            }
        }
        None
    }

    /// Has the task succeeded with every agent believing so, at the true
    /// world now (`suc ∧ B_a suc` for every agent `a`)? Then an EPike agent
    /// waits (Algorithm 1 of the paper), and so may a person's turn.
    pub fn success_known(&mut self) -> bool {
        let truth = self.truth;
        if !self.ws.holds(truth, &Formula::Suc) {
            return false;
        }
        let ids: Vec<AgentId> = self.ws.language.agent_ids().collect();
        ids.into_iter().all(|a| self.ws.holds(truth, &Formula::Suc.believed_by(a)))
    }

    /// The task and intent constraints of the truth's worlds, as `in(c)` topics.
    fn topics(&mut self) -> Vec<Formula> {
        let mut topics: Vec<Formula> = Vec::new();
        let truth = self.ws.state(self.truth).clone();
        for &kb in truth.model().kbs() {
            for &c in self.ws.reasoner.constraints(kb) {
                let k = self.ws.language.constraint(c).kind;
                if matches!(k, ConstraintKind::Task | ConstraintKind::Intent) && !topics.contains(&Formula::In(c)) {
                    topics.push(Formula::In(c));
                }
            }
        }
        topics
    }

    /// The belief facts of every agent at the true world about `topics`, in words.
    fn beliefs(&mut self, topics: &[Formula]) -> Vec<(usize, String)> {
        let mut out = Vec::new();
        let failure = self.ws.failure().clone();
        for a in self.ws.language.agent_ids() {
            for t in topics {
                for phi in [t.clone(), t.clone().not()] {
                    if self.ws.holds(self.truth, &phi.clone().believed_by(a)) {
                        out.push((a.index(), formula_sentence(&self.ws.language, &self.text, &phi)));
                    }
                }
            }
            if self.ws.holds(self.truth, &failure.clone().believed_by(a)) {
                out.push((a.index(), "the task has failed".to_string()));
            }
            if self.ws.holds(self.truth, &Formula::Suc.believed_by(a)) {
                out.push((a.index(), "the task has succeeded".to_string()));
            }
        }
        out
    }

    /// Apply an action by `actor` to every agent and the truth (a question is
    /// answered first by the asked agent; the answer is what everyone observes).
    pub fn apply(&mut self, actor: AgentId, act: Act, decisions: Vec<usize>) -> Result<()> {
        self.apply_answered(actor, act, decisions, None)
    }

    fn apply_answered(&mut self, actor: AgentId, act: Act, decisions: Vec<usize>, given: Option<u8>) -> Result<()> {
        self.waited.iter_mut().for_each(|w| *w = 0);
        self.round = 0;
        let mut topics = self.topics();
        let before = self.beliefs(&topics);
        let mut observed = vec![(actor, act.clone())];
        if let Act::Ask { to, formula } = &act {
            let answer = match given {
                Some(a) => a.min(2),
                None => self.agents[to.index()].answer(&mut self.ws, formula),
            };
            observed = vec![(*to, Act::Answer { formula: formula.clone(), answer })];
        }
        let mut words = vec![act_sentence(&self.ws.language, &self.text, actor, &act)];
        // Who sees an execution (everyone, unless the case says otherwise).
        let observers: Option<Vec<AgentId>> = match &act {
            Act::Execute(e) => self.ws.language.observers(*e).map(<[AgentId]>::to_vec),
            _ => None,
        };
        if let Some(seen) = &observers {
            let unseen: Vec<AgentId> = self.ws.language.agent_ids().filter(|a| !seen.contains(a)).collect();
            words.push(unseen_sentence(&self.text, &unseen));
        }
        for (who, a) in &observed {
            if *a != act {
                words.push(act_sentence(&self.ws.language, &self.text, *who, a));
            }
            let mut surprised = Vec::new();
            for agent in &mut self.agents {
                // Pike assumes every action is public, but an agent who did not
                // see an execution has nothing to apply it to. EPike applies the
                // unobserved execution's action model, which says what it saw.
                if agent.kind == AgentKind::Pike && observers.as_ref().is_some_and(|o| !o.contains(&agent.me)) {
                    continue;
                }
                let name = self.text.agent(agent.me).to_string();
                if agent.observe(&mut self.ws, *who, a).map_err(|e| e.within(&name))? {
                    surprised.push(name);
                }
                if observers.is_some() && agent.kind != AgentKind::Pike {
                    // An agent's own state is every world it finds plausible,
                    // `(M, cc_a(W_d))`: an unobserved execution designates only
                    // its execution events, so a non-observer's state gets back
                    // the "nothing happened" worlds it cannot tell apart.
                    let own = self.ws.state(agent.state).local(agent.me);
                    agent.state = self.ws.intern(&own);
                }
            }
            match self.ws.observe(self.truth, *who, a) {
                Ok((t, unexpected)) => {
                    self.truth = t.state;
                    if unexpected {
                        surprised.push("the true model".to_string());
                    }
                }
                Err(_) if !matches!(a, Act::Execute(_) | Act::Intent(_)) => {
                    surprised.push("the true model".to_string())
                }
                Err(e) => return Err(e.within("truth")),
            }
            if !surprised.is_empty() {
                words.push(format!(
                    "(Unexpected for {}: {} acted against the beliefs it was thought to hold.)",
                    surprised.join(", "),
                    self.text.agent(*who)
                ));
            }
        }
        // Topics of before and after, so a constraint that leaves every world is not news.
        for t in self.topics() {
            if !topics.contains(&t) {
                topics.push(t);
            }
        }
        let after = self.beliefs(&topics);
        let mut changes = Vec::new();
        for (a, b) in &after {
            if !before.contains(&(*a, b.clone())) {
                changes.push(BeliefChange {
                    agent: self.text.agents[*a].clone(),
                    now_believes: b.clone(),
                    gained: true,
                });
            }
        }
        for (a, b) in &before {
            if !after.contains(&(*a, b.clone())) {
                changes.push(BeliefChange {
                    agent: self.text.agents[*a].clone(),
                    now_believes: b.clone(),
                    gained: false,
                });
            }
        }
        let step = self.record.steps.len() as u32 + 1;
        let line = words.join(" ");
        self.record.transcript.push(format!("{step}. {line}"));
        for c in &changes {
            let verb = if c.gained { "now believes" } else { "no longer believes" };
            self.record.transcript.push(format!("   ({} {verb} that {}.)", c.agent, c.now_believes));
        }
        self.record.steps.push(StepRecord {
            step,
            agent: self.text.agent(actor).to_string(),
            action: act.text(&self.ws.language),
            words: line,
            decisions,
            changes,
            observed_by: observers.map(|o| o.iter().map(|&a| self.text.agent(a).to_string()).collect()),
        });
        self.history.push(StepStates { truth: self.truth, agents: self.agents.iter().map(|a| a.state).collect() });
        Ok(())
    }

    /// One step: decide and apply. Returns false when the run has ended.
    pub fn step(&mut self, stop: &mut dyn FnMut(u32) -> bool) -> Result<bool> {
        if self.done {
            return Ok(false);
        }
        if self.record.steps.len() as u32 >= self.record.options.max_steps {
            self.record.step_cap_hit = true;
            self.finish();
            return Ok(false);
        }
        match self.decide(stop) {
            Some((a, act, asked)) => {
                self.apply(a, act, asked)?;
                Ok(true)
            }
            None if self.ask_again() => Ok(true),
            None => {
                self.record.transcript.push("(Nobody acts.)".to_string());
                self.finish();
                Ok(false)
            }
        }
    }

    /// Nobody acted: with patience, count a wait for every automated agent
    /// and ask everyone again (true), unless nobody searched in this round or
    /// every one of them had already run out of patience and still found
    /// nothing to do.
    fn ask_again(&mut self) -> bool {
        let Some(patience) = self.record.options.patience else { return false };
        let automated: Vec<usize> =
            self.agents.iter().enumerate().filter(|(_, x)| x.kind != AgentKind::Human).map(|(i, _)| i).collect();
        // A round in which nobody searched (nothing to decide, e.g. after success) ends the run.
        let searched = self.record.decisions.iter().rev().take(automated.len()).any(|d| d.iterations > 0);
        if !searched || automated.iter().all(|&i| self.waited[i] >= patience) {
            return false;
        }
        for &i in &automated {
            self.waited[i] += 1;
        }
        self.round += 1;
        self.record.transcript.push(format!("(Nobody acts; everyone is asked again, {} of {}.)", self.round, patience));
        true
    }

    /// One step for a page where people may play: automated agents decide
    /// (ego first); a question to a person waits for [`Simulation::answer`];
    /// when nobody automated acts and the team has people, it is their turn.
    pub fn advance(&mut self, stop: &mut dyn FnMut(u32) -> bool) -> Result<Advance> {
        if self.done {
            return Ok(Advance::Done);
        }
        if let Some((from, Act::Ask { to, formula }, _)) = &self.pending {
            return Ok(Advance::NeedsAnswer {
                from: self.text.agent(*from).to_string(),
                to: self.text.agent(*to).to_string(),
                question: act_sentence(
                    &self.ws.language,
                    &self.text,
                    *from,
                    &Act::Ask { to: *to, formula: formula.clone() },
                ),
            });
        }
        if self.record.steps.len() as u32 >= self.record.options.max_steps {
            self.record.step_cap_hit = true;
            self.finish();
            return Ok(Advance::Done);
        }
        match self.decide(stop) {
            Some((a, act, asked)) => {
                if let Act::Ask { to, .. } = &act {
                    if self.agents[to.index()].kind == AgentKind::Human {
                        self.pending = Some((a, act, asked));
                        return self.advance(stop);
                    }
                }
                self.apply(a, act, asked)?;
                Ok(Advance::Acted)
            }
            None => {
                let people: Vec<String> = self
                    .agents
                    .iter()
                    .filter(|x| x.kind == AgentKind::Human)
                    .map(|x| self.text.agent(x.me).to_string())
                    .collect();
                if people.is_empty() && self.ask_again() {
                    self.advance(stop)
                } else if people.is_empty() {
                    self.record.transcript.push("(Nobody acts.)".to_string());
                    self.finish();
                    Ok(Advance::Done)
                } else {
                    Ok(Advance::HumanTurn { agents: people })
                }
            }
        }
    }

    /// A person's answer (0 yes, 1 no, 2 unsure) to the pending question.
    pub fn answer(&mut self, answer: u8) -> Result<()> {
        let Some((from, act, asked)) = self.pending.take() else {
            return Err(Error::invalid("answer", "no question is waiting for an answer"));
        };
        self.apply_answered(from, act, asked, Some(answer))
    }

    /// The actions a person playing agent `a` may take now: everything EPike
    /// would consider from `a`'s own state (executions it believes feasible,
    /// intents, explanations, questions), noop excluded.
    pub fn human_options(&mut self, a: AgentId) -> Vec<Act> {
        let Some(agent) = self.agents.get(a.index()) else { return vec![] };
        let own = agent.state;
        let believed = {
            let s = self.ws.state(own).believed_by(a);
            self.ws.intern(&s)
        };
        let others: Vec<AgentId> = self.ws.language.agent_ids().filter(|&b| b != a).collect();
        let mut types = crate::search::ActionTypes::ALL;
        types.noop = false;
        self.ws.candidates(believed, a, types, &others).to_vec()
    }

    /// A person playing agent `a` takes `act` (one of [`Simulation::human_options`]);
    /// `None` waits: if every automated agent waits too, the run ends.
    pub fn human_act(&mut self, a: AgentId, act: Option<Act>) -> Result<()> {
        if self.done {
            return Err(Error::invalid("action", "the run has ended"));
        }
        if self.agents.get(a.index()).map(|x| x.kind) != Some(AgentKind::Human) {
            return Err(Error::invalid("agent", "this agent is not played by a person"));
        }
        match act {
            None => {
                self.record.transcript.push(format!("({} waits too; nobody acts.)", self.text.agent(a)));
                self.finish();
                Ok(())
            }
            Some(act) => {
                if !self.human_options(a).contains(&act) {
                    return Err(Error::invalid("action", "this action is not possible for the agent now"));
                }
                if let Act::Ask { to, .. } = &act {
                    if self.agents[to.index()].kind == AgentKind::Human {
                        self.pending = Some((a, act, vec![]));
                        return Ok(());
                    }
                }
                self.apply(a, act, vec![])
            }
        }
    }

    /// The state of agent `a` (its own beliefs).
    pub fn agent_state(&self, a: AgentId) -> Option<StateId> {
        self.agents.get(a.index()).map(|x| x.state)
    }

    /// Run to the end.
    pub fn run(&mut self, stop: &mut dyn FnMut(u32) -> bool) -> Result<()> {
        while self.step(stop)? {}
        Ok(())
    }

    fn finish(&mut self) {
        self.done = true;
        let failure = self.ws.failure().clone();
        let truth = self.truth;
        let outcome = if self.ws.holds(truth, &failure) {
            Outcome::Failure
        } else if self.ws.holds(truth, &Formula::Suc) {
            Outcome::Success
        } else {
            Outcome::Hang
        };
        let ids: Vec<AgentId> = self.ws.language.agent_ids().collect();
        let mut all_fail = true;
        let mut all_suc = true;
        for (i, &a) in ids.iter().enumerate() {
            let s = self.agents[i].state;
            all_fail &= self.ws.holds(s, &failure.clone().believed_by(a));
            all_suc &= self.ws.holds(s, &Formula::Suc.believed_by(a));
        }
        self.record.outcome = outcome;
        self.record.all_believe_failure = outcome == Outcome::Failure && all_fail;
        self.record.all_believe_success = outcome == Outcome::Success && all_suc;
        let cap = if self.record.step_cap_hit { " (step cap reached)" } else { "" };
        self.record.transcript.push(format!("Outcome: {}{cap}.", outcome.label()));
    }
}

/// Run a team on a case to the end.
pub fn run_team(case: Case, team: &[AgentKind], options: RunOptions) -> Result<RunRecord> {
    let mut sim = Simulation::new(case, team, options)?;
    sim.run(&mut |_| false)?;
    Ok(sim.record)
}
