//! A run open on a page: the case's text (to rewind the run), its
//! summary, the [`RunSession`] (keeping every search tree, which the page
//! shows) and how much of the run the page has been sent, with the replies the page receives assembled here
//! (`docs/algorithm.md`, "The run session"). The bindings only keep these
//! by handle and translate.

use super::agent::AgentKind;
use super::kept_trees::KeptTrees;
use super::open_model::{ModelSummary, OpenModel};
use super::request::RunRequest;
use super::run_view::{RunChange, RunCursor, StateSpec, TreeNodeInfo};
use super::session::{Person, Progress, RunEvent, RunSession, Status};
use super::simulator::RunOptions;
use crate::cases::{load_case, CaseSummary};
use crate::error::Result;
use serde::Serialize;

/// A run open on a page.
pub struct OpenRun {
    text: String,
    file: String,
    case: CaseSummary,
    session: RunSession,
    sent: RunCursor,
}

/// A run's data as every reply on a run carries it.
#[derive(Serialize)]
pub struct RunData<'a> {
    /// The case.
    pub case: &'a CaseSummary,
    /// The team, by agent: `epike`, `pike` or `human`.
    pub team: &'a [AgentKind],
    /// The seed as a decimal string (exact beyond 2^53).
    pub seed: String,
    /// MCTS iterations per decision.
    pub iterations: u32,
    /// The step cap.
    pub max_steps: u32,
    /// Patience, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patience: Option<u32>,
    /// Steps taken.
    pub steps: usize,
    /// Has the run ended?
    pub done: bool,
    /// Where the run stands (`status`, and `from`, `to`, `question` for `needs_answer`).
    #[serde(flatten)]
    pub status: &'a Status,
    /// Has the task succeeded with every agent believing so, at the true
    /// world now ([`Simulation::success_known`](super::Simulation::success_known))?
    /// A person's turn then needs no choice: the page waits for them. Given
    /// at a person's turn and at the end of the run, where it is read;
    /// absent at the other statuses.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub success_known: Option<bool>,
    /// What changed since the previous reply.
    pub change: RunChange<'a>,
    /// Per position p (0 = the start, p = after step p): the decisions asked for there.
    pub positions: Vec<Vec<usize>>,
    /// The people of the team and what they may do now.
    pub people: &'a [Person],
    /// The decisions whose search tree is kept.
    pub trees: Vec<usize>,
}

/// A state of a run opened as a model: the model's summary and which state it is.
#[derive(Serialize)]
pub struct RunStateData {
    /// The model as it is first shown.
    #[serde(flatten)]
    pub model: ModelSummary,
    /// `truth`, `agent` or `node`.
    pub of: &'static str,
    /// After this many steps.
    pub step: usize,
    /// Whose belief it is, as a chain of agent names.
    pub chain: Vec<String>,
    /// The chain for people.
    pub chain_labels: Vec<String>,
    /// The perspective to show it from first.
    pub suggested_perspective: Vec<String>,
    /// The tree node, for `node`.
    pub node: Option<TreeNodeInfo>,
}

impl OpenRun {
    /// Set up `request`'s team on the case `text` (the file `file`, the case
    /// `id`) and replay `events`, an earlier run's, with `progress` asked
    /// during the searches.
    pub fn open(
        text: String,
        file: String,
        id: &str,
        request: &RunRequest,
        events: &[RunEvent],
        progress: &mut dyn FnMut(Progress) -> bool,
    ) -> Result<OpenRun> {
        let mut case = load_case(&text, &file, id)?;
        let summary = CaseSummary::of(&mut case);
        let team = request.team_for(case.language.agents())?;
        let options = RunOptions { keep_tree: KeptTrees::All, ..request.options()? };
        let mut session = RunSession::new(case, &team, options)?;
        session.replay(events, None, progress)?;
        Ok(OpenRun { text, file, case: summary, session, sent: RunCursor::default() })
    }

    /// The session.
    pub fn session(&self) -> &RunSession {
        &self.session
    }

    /// The session, to step it, act or answer.
    pub fn session_mut(&mut self) -> &mut RunSession {
        &mut self.session
    }

    /// The run's data; its `change` is what changed since the previous call.
    pub fn data(&mut self) -> RunData<'_> {
        let read = matches!(self.session.status(), Status::HumanTurn | Status::Done);
        let success_known = read.then(|| self.session.sim_mut().success_known());
        let (session, o) = (&self.session, self.session.sim().record().options);
        RunData {
            case: &self.case,
            team: session.team(),
            seed: o.seed.to_string(),
            iterations: o.iterations,
            max_steps: o.max_steps,
            patience: o.patience,
            steps: session.steps(),
            done: session.sim().is_done(),
            status: session.status(),
            success_known,
            change: session.change_since(&mut self.sent),
            positions: session.positions(),
            people: session.people(),
            trees: session.trees(),
        }
    }

    /// One step (`to_end` false), or steps until the run ends or a person must act or answer.
    pub fn advance(&mut self, to_end: bool, progress: &mut dyn FnMut(Progress) -> bool) -> Result<()> {
        if to_end {
            self.session.advance_to_end(progress)
        } else {
            self.session.advance(progress)
        }
    }

    /// Go back to step `steps` for good: the case is loaded again and the run replayed up to it.
    pub fn truncate(&mut self, steps: usize, progress: &mut dyn FnMut(Progress) -> bool) -> Result<()> {
        let team = self.session.team().to_vec();
        let options = RunOptions { keep_tree: KeptTrees::All, ..self.session.sim().record().options };
        let (text, file, id) = (&self.text, &self.file, &self.case.id);
        let fresh = || RunSession::new(load_case(text, file, id)?, &team, options);
        self.session.truncate(steps, fresh, progress)
    }

    /// The run record as JSON text, exactly as `epike run CASE --json` prints it.
    pub fn record_json(&self) -> String {
        serde_json::to_string_pretty(self.session.sim().record()).unwrap_or_default()
    }

    /// A state of the run (`spec`, checked) as a model of its own, and what the page is sent about it.
    pub fn state(&self, spec: &StateSpec) -> Result<(OpenModel, RunStateData)> {
        let request = spec.request()?;
        let view = self.session.state_view(&request)?;
        let model = view.to_model(&self.session);
        let mut open = OpenModel { model, words: Some(view.words), true_world: view.true_world };
        let data = RunStateData {
            model: open.summary()?,
            of: request.wire_name(),
            step: view.step,
            chain: view.chain,
            chain_labels: view.chain_labels,
            suggested_perspective: view.suggested_perspective,
            node: view.node,
        };
        Ok((open, data))
    }
}
