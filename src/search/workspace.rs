//! The shared work of a run: the task's language, reasoner and plan library,
//! with interned states, cached transitions, cached truth and cached action
//! models, so that thousands of search nodes share their work (paper,
//! "Performance Optimization"; `docs/algorithm.md`, "Performance Optimization — the workspace").
//!
//! Formulas are interned in the workspace's [`FormulaTable`]: truth is cached
//! per (model, [`FormulaId`]) for every subformula, and actions are interned
//! too, so a cache hit neither clones nor deep-hashes a formula.
//!
//! The operations a search calls come in two forms: the plain one, and one
//! given a `stop` closure that it asks now and then while it works (every
//! few dozen worlds' KB questions, once per contraction round): when `stop`
//! says stop, the operation is abandoned and answers `None`, remembering
//! only what it had finished — no transition, candidate list or partial
//! truth (`docs/algorithm.md`, "Search Tree, Tree Policy, Back Up": Deadline).

use super::act::Act;
#[cfg(doc)]
use super::config::MctsConfig;
use super::config::DEFAULT_MAX_STORED;
use crate::error::Result;
use crate::kb::hash::FastMap;
use crate::kb::{KbId, Query, Reasoner};
use crate::logic::{AgentId, ConstraintId, Formula, FormulaId, FormulaTable, Language, TimePointId};
use crate::model::{
    canonical_hash_of, contract_parts, uncut, Canonical, Eval, ExtensionMemo, Plausibility, PlausibilityModel, Poll,
    State, WorldSet,
};
use crate::plan::PlanLibrary;
use crate::update::{product_world_name, ActionModel, ProductParts};
use std::rc::Rc;

/// The bit of an action's cache key that marks an execution taken as seen
/// by everyone ([`MctsConfig::public_executions`]); the interned index is
/// the rest (far fewer than 2^31 actions are ever interned).
const PUBLIC_ACT: u32 = 1 << 31;

/// Index of an interned state.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct StateId(u32);

impl StateId {
    /// The id of a state from its number.
    pub const fn new(number: u32) -> StateId {
        StateId(number)
    }

    /// Its number, as an index into the tables that hold a state.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for StateId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "s{}", self.0)
    }
}

/// The result of applying an action to an interned state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// The new state.
    pub state: StateId,
    /// Did some agent other than the actor get a most plausible world that
    /// was not most plausible for it before (at a designated world)?
    pub implicit_revision: bool,
}

/// The new ids of the states a [`Workspace::compact`] kept.
#[derive(Clone, Debug)]
pub struct Renumbering {
    from: Vec<StateId>,
    to: Vec<StateId>,
}

impl Renumbering {
    /// The new id of a kept state (`None` if it was not kept).
    pub fn get(&self, old: StateId) -> Option<StateId> {
        self.from.binary_search(&old).ok().map(|i| self.to[i])
    }
}

/// The time points an agent owns that have a constraint `e`, with it, in order.
pub(super) type OwnedPoints = Rc<[(crate::logic::TimePointId, ConstraintId)]>;

/// Counters of the workspace's caches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct WorkspaceStats {
    /// Interned states.
    pub states: usize,
    /// Distinct models among them.
    pub models: usize,
    /// Updates computed.
    pub updates: u64,
    /// Transitions answered from the cache.
    pub transition_hits: u64,
    /// Formula extensions asked for and computed (subformulas computed on
    /// the way are cached but not counted).
    pub extensions: u64,
    /// Formula extensions asked for and answered from the cache.
    pub extension_hits: u64,
}

/// How [`Workspace::executable_among`] decides which time points an agent
/// may execute (`docs/algorithm.md`, "Performance Optimization — the
/// workspace"); both give the same time points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ExecutablePath {
    /// All the time points in one pass over the state: the believer's most
    /// plausible worlds found once, each distinct KB asked directly, cached
    /// answers read first, and a time point dropped at its first "no".
    Batched,
    /// Per time point `e`, the formulas `entailed(e)` and `B_a sat(e)`
    /// evaluated on the state through the truth memo (the first release's path).
    PerTimePoint,
}

/// How the candidates find the intent constraints an agent may announce
/// (`docs/algorithm.md`, "Performance Optimization — the workspace"); both
/// give the same constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IntentPath {
    /// A value is settled only if the KB of one of the agent's most
    /// plausible worlds entails it (one KB question); only then is the
    /// belief `B_a ⋀_j B_j entailed(v = d)` evaluated.
    Probed,
    /// The belief evaluated for every value (the first release's path).
    Evaluated,
}

/// How [`Workspace::apply`] computes an update that is not cached yet
/// (`docs/algorithm.md`, "Performance Optimization — the workspace"); both
/// give the same states, with the same world names, and the same transitions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ApplyPath {
    /// The product and its contraction written into buffers the workspace
    /// keeps, the contracted state looked up by its parts, and a state (and
    /// a model, and world names) built only when it is new.
    #[default]
    InPlace,
    /// The product built as a [`State`], contracted into another, then
    /// interned (the first release's path).
    Built,
}

/// The buffers of [`ApplyPath::InPlace`]: the product, its contraction, a name.
#[derive(Default)]
struct ApplyBuffers {
    product: ProductParts,
    canonical: Canonical,
    /// Where a world's name `w.σ` is written before it is kept.
    name: String,
}

/// An action model with the ids of its events' preconditions.
type InternedActionModel = (Rc<ActionModel>, Rc<[FormulaId]>);

/// The work lists of [`Workspace::executable_found`], kept between calls so
/// that finding a state's executable time points allocates only the list it
/// remembers: the designated worlds' KBs, the believer's most plausible
/// worlds' KBs, the time points found.
#[derive(Default)]
pub(super) struct ExecutableScratch {
    here: Vec<KbId>,
    believed: Vec<KbId>,
    found: Vec<TimePointId>,
}

/// Language, reasoner, plan library and the caches of one run.
pub struct Workspace {
    /// The task's language.
    pub language: Language,
    /// The task's reasoner.
    pub reasoner: Reasoner,
    /// The plan library.
    pub library: PlanLibrary,
    /// The formulas asked about so far, interned (ids key the truth cache).
    pub formulas: FormulaTable,
    /// Most estimated bytes the run may store ([`Workspace::stored`]): a
    /// search stops, as [`StopReason::StorageLimit`](super::StopReason::StorageLimit),
    /// when the workspace holds this much (default [`DEFAULT_MAX_STORED`]).
    pub max_stored: usize,
    states: Vec<State>,
    /// Per canonical hash, the last state interned with it; the others
    /// with the same hash follow through `state_next`.
    state_index: FastMap<u64, StateId>,
    /// Per state, the state interned before it with the same canonical hash.
    state_next: Vec<Option<StateId>>,
    models: Vec<Rc<PlausibilityModel>>,
    /// Per model hash, the last model interned with it; the others follow
    /// through `model_next`.
    model_index: FastMap<u64, usize>,
    /// Per model, the model interned before it with the same hash.
    model_next: Vec<Option<usize>>,
    model_of: Vec<usize>,
    /// Interned actions: index in `acts` by value.
    act_index: FastMap<Act, u32>,
    acts: Vec<Act>,
    transitions: FastMap<(StateId, AgentId, u32), std::result::Result<Transition, String>>,
    /// `[φ]` per (model index, formula id).
    extensions: ExtensionMemo,
    /// `repoint` answers: (state, designated worlds) → state.
    repoints: FastMap<(StateId, Vec<usize>), StateId>,
    /// `repoint_one` answers: (state, designated world) → state.
    repoints_one: FastMap<(StateId, usize), StateId>,
    /// `subjective` answers: (state, agent) → state.
    subjectives: FastMap<(StateId, AgentId), StateId>,
    /// Action models per (actor, act index), with their preconditions interned.
    action_models: FastMap<(AgentId, u32), InternedActionModel>,
    failure: Formula,
    failure_id: FormulaId,
    /// The query constraint `e` of each time point, once interned (candidates).
    pub(super) time_constraints: Vec<Option<Option<ConstraintId>>>,
    /// Per agent (computed on first use): the time points it owns that have
    /// a constraint `e`, with that constraint, in order — what its
    /// executable time points are chosen among at every state.
    pub(super) owned_points: Vec<Option<OwnedPoints>>,
    /// The intent constraints `v = d` of every variable and value, once interned (candidates).
    pub(super) intent_constraints: Option<Rc<[Vec<Option<ConstraintId>>]>>,
    /// The candidates' formulas about each constraint, once interned.
    pub(super) constraint_formulas: Vec<Option<super::candidates::ConstraintFormulas>>,
    /// `executable` answers per (state, agent).
    pub(super) executable_memo: FastMap<(StateId, AgentId), Rc<[crate::logic::TimePointId]>>,
    /// `candidates` answers per (state, agent, action types, agents asked as a bit set).
    pub(super) candidate_memo: FastMap<(StateId, AgentId, super::ActionTypes, u16), Rc<[Act]>>,
    /// The work lists of [`Workspace::executable_found`].
    pub(super) executable_scratch: ExecutableScratch,
    /// The extensions of an action's preconditions, kept between updates
    /// (`Workspace::compute`) so that an update does not allocate the list.
    pre_sets: Vec<WorldSet>,
    /// Designated worlds being sorted for [`Workspace::repoint`].
    designated_scratch: Vec<usize>,
    /// How updates are computed.
    apply_path: ApplyPath,
    /// The buffers of [`ApplyPath::InPlace`] (taken while an update uses them).
    apply_buffers: Option<Box<ApplyBuffers>>,
    stats: WorkspaceStats,
    /// An estimate of the bytes of the interned states and models and of the
    /// cached transitions, repoints and candidates (see [`Workspace::stored`]).
    pub(super) stored: usize,
}

fn model_hash(m: &PlausibilityModel) -> u64 {
    model_hash_of(m.kbs(), m.order())
}

/// The hash of a model with these KBs and order.
fn model_hash_of(kbs: &[KbId], order: &Plausibility) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = crate::kb::hash::FastHasher::default();
    kbs.hash(&mut h);
    order.hash_into(&mut h);
    h.finish()
}

impl Workspace {
    /// A workspace over a task.
    pub fn new(mut language: Language, reasoner: Reasoner, library: PlanLibrary) -> Result<Self> {
        let failure = PlanLibrary::failure(&mut language)?;
        let mut formulas = FormulaTable::new();
        let failure_id = formulas.intern(&failure);
        Ok(Workspace {
            language,
            reasoner,
            library,
            formulas,
            max_stored: DEFAULT_MAX_STORED,
            states: Vec::new(),
            state_index: FastMap::default(),
            state_next: Vec::new(),
            models: Vec::new(),
            model_index: FastMap::default(),
            model_next: Vec::new(),
            model_of: Vec::new(),
            act_index: FastMap::default(),
            acts: Vec::new(),
            transitions: FastMap::default(),
            extensions: ExtensionMemo::default(),
            repoints: FastMap::default(),
            repoints_one: FastMap::default(),
            subjectives: FastMap::default(),
            action_models: FastMap::default(),
            failure,
            failure_id,
            time_constraints: Vec::new(),
            owned_points: Vec::new(),
            intent_constraints: None,
            constraint_formulas: Vec::new(),
            executable_memo: FastMap::default(),
            candidate_memo: FastMap::default(),
            executable_scratch: ExecutableScratch::default(),
            pre_sets: Vec::new(),
            designated_scratch: Vec::new(),
            apply_path: ApplyPath::default(),
            apply_buffers: None,
            stats: WorkspaceStats::default(),
            stored: 0,
        })
    }

    /// The formula `entailed(false)`.
    pub fn failure(&self) -> &Formula {
        &self.failure
    }

    /// The id of `entailed(false)`.
    pub fn failure_id(&self) -> FormulaId {
        self.failure_id
    }

    /// The id of `f` in the workspace's formula table.
    pub fn intern_formula(&mut self, f: &Formula) -> FormulaId {
        self.formulas.intern(f)
    }

    /// Intern a state (contracted first); equal states get the same id.
    pub fn intern(&mut self, state: &State) -> StateId {
        self.intern_canonical(state.contracted())
    }

    /// [`Workspace::intern`] asking `poll` during the contraction; `None`
    /// (nothing interned) if it said stop.
    fn intern_within(&mut self, state: &State, poll: &mut Poll<'_>) -> Option<StateId> {
        Some(self.intern_canonical(state.contracted_within(poll)?))
    }

    /// Intern a state that is already contracted (its model is canonical).
    fn intern_canonical(&mut self, state: State) -> StateId {
        let h = state.canonical_hash();
        if let Some(id) = self.find_state(h, state.designated(), state.model().kbs(), state.model().order()) {
            return id;
        }
        // Share the model with an equal one already interned.
        let mh = model_hash(state.model());
        let m = match self.find_model(mh, state.model().kbs(), state.model().order()) {
            Some(m) => m,
            None => self.push_model(mh, state.model_rc().clone()),
        };
        let shared = State::new(self.models[m].clone(), state.designated().to_vec()).unwrap_or(state);
        self.push_state(h, m, shared)
    }

    /// The interned state with canonical hash `h` and this structure, if any.
    fn find_state(&self, h: u64, designated: &[usize], kbs: &[KbId], order: &Plausibility) -> Option<StateId> {
        let mut at = self.state_index.get(&h).copied();
        while let Some(id) = at {
            let s = &self.states[id.index()];
            if s.designated() == designated && s.model().kbs() == kbs && s.model().order() == order {
                return Some(id);
            }
            at = self.state_next[id.index()];
        }
        None
    }

    /// The interned model with hash `mh` and these KBs and order, if any.
    fn find_model(&self, mh: u64, kbs: &[KbId], order: &Plausibility) -> Option<usize> {
        let mut at = self.model_index.get(&mh).copied();
        while let Some(m) = at {
            let known = &self.models[m];
            if known.kbs() == kbs && known.order() == order {
                return Some(m);
            }
            at = self.model_next[m];
        }
        None
    }

    /// Intern a model that is not interned yet (hash `mh`); its index.
    fn push_model(&mut self, mh: u64, model: Rc<PlausibilityModel>) -> usize {
        // A world: its KB and name handles, and a class and a rank per agent.
        let per_world = 24 + 8 * model.agents();
        self.stored += 128 + per_world * model.len();
        let m = self.models.len();
        self.models.push(model);
        self.model_next.push(self.model_index.insert(mh, m));
        m
    }

    /// Intern a state that is not interned yet (canonical hash `h`, on model `m`).
    fn push_state(&mut self, h: u64, m: usize, state: State) -> StateId {
        let id = StateId(self.states.len() as u32);
        self.stored += 64 + 8 * state.designated().len();
        self.states.push(state);
        self.model_of.push(m);
        self.state_next.push(self.state_index.insert(h, id));
        id
    }

    /// An interned state.
    pub fn state(&self, id: StateId) -> &State {
        &self.states[id.0 as usize]
    }

    /// The same model as `id`, pointed at other worlds. Contraction does not
    /// depend on the designated worlds, so the repointed state is canonical
    /// as it is and is interned without contracting again.
    pub fn repoint(&mut self, id: StateId, designated: Vec<usize>) -> StateId {
        let key = (id, designated);
        if let Some(&r) = self.repoints.get(&key) {
            return r;
        }
        let r = self.repoint_new(id, &key.1);
        self.stored += 48 + 8 * key.1.len();
        self.repoints.insert(key, r);
        r
    }

    /// [`Workspace::repoint`] when not remembered: the state with the same
    /// model pointed at `designated` (sorted and deduplicated in a kept
    /// buffer), looked up by its parts, so that nothing is allocated unless
    /// it is new; `id` itself if `designated` is empty or names no world.
    fn repoint_new(&mut self, id: StateId, designated: &[usize]) -> StateId {
        let m = self.model_of[id.0 as usize];
        let mut d = std::mem::take(&mut self.designated_scratch);
        d.clear();
        d.extend_from_slice(designated);
        d.sort_unstable();
        d.dedup();
        let model = &self.models[m];
        let r = if d.is_empty() || d.iter().any(|&w| w >= model.len()) {
            id
        } else {
            let h = canonical_hash_of(&d, model.kbs(), model.order());
            match self.find_state(h, &d, model.kbs(), model.order()) {
                Some(r) => r,
                None => {
                    let state = State::new(model.clone(), d.clone()).expect("designated worlds of the model");
                    self.push_state(h, m, state)
                }
            }
        };
        self.designated_scratch = d;
        r
    }

    /// [`Workspace::repoint`] to the one world `w`, without building a key.
    pub fn repoint_one(&mut self, id: StateId, w: usize) -> StateId {
        if let Some(&r) = self.repoints_one.get(&(id, w)) {
            return r;
        }
        let r = self.repoint(id, vec![w]);
        self.repoints_one.insert((id, w), r);
        r
    }

    /// The state `id` as agent `a` sees it from its first designated world:
    /// the same model pointed at `a`'s most plausible worlds of that world's
    /// class (`min_a(cc_a(w))`; ranks are dense from 0 in every class, so
    /// these are its rank-0 worlds). Remembered per state and agent.
    pub fn subjective(&mut self, id: StateId, a: AgentId) -> StateId {
        if let Some(&r) = self.subjectives.get(&(id, a)) {
            return r;
        }
        let mine: Vec<usize> = {
            let st = self.state(id);
            let order = st.model().order();
            let (class, rank) = (order.classes_of(a.index()), order.ranks_of(a.index()));
            let k = class[st.designated()[0]];
            (0..class.len()).filter(|&v| class[v] == k && rank[v] == 0).collect()
        };
        let r = self.repoint(id, mine);
        self.stored += 24;
        self.subjectives.insert((id, a), r);
        r
    }

    /// `[φ]` on the model of state `id` (cached per model).
    pub fn extension(&mut self, id: StateId, f: &Formula) -> WorldSet {
        let f = self.formulas.intern(f);
        self.extension_id(id, f).clone()
    }

    /// `[φ]` for the interned formula `f` on the model of state `id`, borrowed
    /// from the cache (computed with its subformulas on a miss).
    pub fn extension_id(&mut self, id: StateId, f: FormulaId) -> &WorldSet {
        uncut(self.extension_within(id, f, &mut Poll::never()))
    }

    /// [`Workspace::extension_id`] asking `poll`; `None` if it said stop.
    pub(super) fn extension_within(&mut self, id: StateId, f: FormulaId, poll: &mut Poll<'_>) -> Option<&WorldSet> {
        let m = self.model_of[id.0 as usize];
        let key = (m as u32, f);
        if let Some(k) = self.extensions.complete_position(&key) {
            self.stats.extension_hits += 1;
            return Some(self.extensions.value_at(key.0, k));
        }
        self.stats.extensions += 1;
        let n = self.models[m].len();
        if n <= 64 {
            // One word a set of worlds (`TruthPath::Words`).
            let all = crate::model::full_word(n);
            self.holds_on_word(m, f, all, poll)?;
        } else {
            self.holds_on(m, f, &WorldSet::full(n), poll)?;
        }
        Some(self.extensions.complete(&key).expect("an extension evaluated at every world"))
    }

    /// The worlds of `need` where `f` holds on model `m` (evaluated, and
    /// remembered, where not yet known); `None` if `poll` said stop.
    fn holds_on(&mut self, m: usize, f: FormulaId, need: &WorldSet, poll: &mut Poll<'_>) -> Option<WorldSet> {
        let eval = Eval::new(&self.models[m], m as u32, &self.formulas, &self.language);
        eval.holds_within(&mut self.reasoner, &mut self.extensions, f, need, poll)
    }

    /// [`Workspace::holds_on`] on a model of at most 64 worlds, the worlds
    /// of `need` (and of the answer) as the bits of one word.
    fn holds_on_word(&mut self, m: usize, f: FormulaId, need: u64, poll: &mut Poll<'_>) -> Option<u64> {
        let eval = Eval::new(&self.models[m], m as u32, &self.formulas, &self.language);
        eval.holds_word_within(&mut self.reasoner, &mut self.extensions, f, need, poll)
    }

    /// `s ⊨ φ`: true at every designated world.
    pub fn holds(&mut self, id: StateId, f: &Formula) -> bool {
        let f = self.formulas.intern(f);
        self.holds_id(id, f)
    }

    /// `s ⊨ φ` for the interned formula `f`, evaluated only as far as the
    /// designated worlds need.
    pub fn holds_id(&mut self, id: StateId, f: FormulaId) -> bool {
        uncut(self.holds_within(id, f, &mut Poll::never()))
    }

    /// [`Workspace::holds_id`] asking `poll`; `None` if it said stop.
    pub(super) fn holds_within(&mut self, id: StateId, f: FormulaId, poll: &mut Poll<'_>) -> Option<bool> {
        let m = self.model_of[id.0 as usize];
        let key = (m as u32, f);
        let state = &self.states[id.0 as usize];
        let n = self.models[m].len();
        if n <= 64 {
            // One word a set of worlds (`TruthPath::Words`).
            let need = state.designated().iter().fold(0u64, |s, &w| s | 1 << w);
            if let Some(p) = self.extensions.get(&key) {
                let (known, value) = p.words();
                if need & !known == 0 {
                    self.stats.extension_hits += 1;
                    return Some(need & !value == 0);
                }
            }
            self.stats.extensions += 1;
            let holds = self.holds_on_word(m, f, need, poll)?;
            return Some(holds == need);
        }
        if let Some(p) = self.extensions.get(&key) {
            if state.designated().iter().all(|&w| p.covers_world(w)) {
                self.stats.extension_hits += 1;
                return Some(state.designated().iter().all(|&w| p.value().contains(w)));
            }
        }
        self.stats.extensions += 1;
        let mut need = WorldSet::empty(self.models[m].len());
        for &w in state.designated() {
            need.insert(w);
        }
        let holds = self.holds_on(m, f, &need, poll)?;
        Some(holds == need)
    }

    /// Of the time points `points` (each with its query constraint `e`),
    /// those that `a` may execute at `s`: not executed (`s ⊭ entailed(e)`)
    /// and believed feasible (`s ⊨ B_a sat(e)`), in the order given; `path`
    /// says how they are found (the same time points either way).
    pub fn executable_among(
        &mut self,
        s: StateId,
        a: AgentId,
        points: &[(TimePointId, ConstraintId)],
        path: ExecutablePath,
    ) -> Vec<TimePointId> {
        uncut(self.executable_among_within(s, a, points, path, &mut Poll::never()))
    }

    /// [`Workspace::executable_among`] asking `poll` (one step per KB
    /// question, one per world for the believer's most plausible worlds);
    /// `None` if it said stop.
    pub(crate) fn executable_among_within(
        &mut self,
        s: StateId,
        a: AgentId,
        points: &[(TimePointId, ConstraintId)],
        path: ExecutablePath,
        poll: &mut Poll<'_>,
    ) -> Option<Vec<TimePointId>> {
        match path {
            ExecutablePath::Batched => self.executable_batched(s, a, points, poll),
            ExecutablePath::PerTimePoint => {
                let mut out = Vec::new();
                for &(e, c) in points {
                    let entailed = self.formulas.entailed(c);
                    let sat = self.formulas.sat(c);
                    let believed_sat = self.formulas.believes(a, sat);
                    if !self.holds_within(s, entailed, poll)? && self.holds_within(s, believed_sat, poll)? {
                        out.push(e);
                    }
                }
                Some(out)
            }
        }
    }

    /// [`ExecutablePath::Batched`]. `s ⊨ B_a sat(e)` holds iff `sat(e)` holds
    /// at every most plausible world of `a` in the classes of `a` that meet
    /// the designated worlds — ranks being dense from 0 in every class,
    /// their rank-0 worlds — so those worlds are found once for all time
    /// points and their KBs (without repeats) asked directly; `s ⊨
    /// entailed(e)` likewise on the designated worlds' KBs. A time point is
    /// dropped at its first KB that says no, and the KBs whose answer is
    /// already cached are read first, so that a known "no" spares the
    /// others' computations.
    fn executable_batched(
        &mut self,
        s: StateId,
        a: AgentId,
        points: &[(TimePointId, ConstraintId)],
        poll: &mut Poll<'_>,
    ) -> Option<Vec<TimePointId>> {
        self.executable_found(s, a, points, poll, <[TimePointId]>::to_vec)
    }

    /// [`Workspace::executable_batched`] in the workspace's work buffers
    /// ([`ExecutableScratch`]), the time points found handed to `take`;
    /// `None` if `poll` said stop.
    pub(super) fn executable_found<T>(
        &mut self,
        s: StateId,
        a: AgentId,
        points: &[(TimePointId, ConstraintId)],
        poll: &mut Poll<'_>,
        take: impl FnOnce(&[TimePointId]) -> T,
    ) -> Option<T> {
        let mut scratch = std::mem::take(&mut self.executable_scratch);
        let out = self.executable_batched_in(s, a, points, poll, &mut scratch).map(|()| take(&scratch.found));
        self.executable_scratch = scratch;
        out
    }

    /// [`Workspace::executable_batched`] with its lists in `scratch` (cleared
    /// first), the time points in `scratch.found`.
    fn executable_batched_in(
        &mut self,
        s: StateId,
        a: AgentId,
        points: &[(TimePointId, ConstraintId)],
        poll: &mut Poll<'_>,
        scratch: &mut ExecutableScratch,
    ) -> Option<()> {
        let ExecutableScratch { here, believed, found: out } = scratch;
        here.clear();
        believed.clear();
        out.clear();
        if points.is_empty() {
            return Some(());
        }
        let model = &self.models[self.model_of[s.0 as usize]];
        let designated = self.states[s.0 as usize].designated();
        let n = model.len();
        if poll.spend(n) {
            return None;
        }
        let (language, reasoner) = (&self.language, &mut self.reasoner);
        let push_new = |kbs: &mut Vec<KbId>, kb: KbId| {
            if !kbs.contains(&kb) {
                kbs.push(kb);
            }
        };
        for &w in designated {
            push_new(here, model.kb(w));
        }
        let order = model.order();
        let (class, rank) = (order.classes_of(a.index()), order.ranks_of(a.index()));
        // Classes are numbered densely from 0, so there are at most `n`.
        let mut asked = WorldSet::empty(n);
        for &w in designated {
            asked.insert(class[w] as usize);
        }
        for w in 0..n {
            if rank[w] == 0 && asked.contains(class[w] as usize) {
                push_new(believed, model.kb(w));
            }
        }
        'points: for &(e, c) in points {
            let mut executed = true;
            for &kb in here.iter() {
                if poll.spend(1) {
                    return None;
                }
                if !reasoner.ask(language, kb, Query::Entails(c)) {
                    executed = false;
                    break;
                }
            }
            if executed {
                continue;
            }
            if believed.iter().any(|&kb| reasoner.known(kb, Query::Satisfiable(c)) == Some(false)) {
                continue;
            }
            for &kb in believed.iter() {
                if poll.spend(1) {
                    return None;
                }
                if !reasoner.ask(language, kb, Query::Satisfiable(c)) {
                    continue 'points;
                }
            }
            out.push(e);
        }
        Some(())
    }

    /// `(M, w) ⊨ φ`.
    pub fn holds_at(&mut self, id: StateId, f: &Formula, w: usize) -> bool {
        let f = self.formulas.intern(f);
        self.holds_at_id(id, f, w)
    }

    /// `(M, w) ⊨ φ` for the interned formula `f`.
    pub fn holds_at_id(&mut self, id: StateId, f: FormulaId, w: usize) -> bool {
        self.extension_id(id, f).contains(w)
    }

    /// The index of `act` among the workspace's interned actions.
    fn act_id(&mut self, act: &Act) -> u32 {
        if let Some(&i) = self.act_index.get(act) {
            return i;
        }
        let i = self.acts.len() as u32;
        self.acts.push(act.clone());
        self.act_index.insert(act.clone(), i);
        i
    }

    /// The interned action's key for the caches of action models and
    /// transitions: its index, with [`PUBLIC_ACT`] set when `public` asks
    /// for an execution seen by everyone that not everyone observes (for
    /// every other action the two models are the same, so the key is too).
    fn act_key(&mut self, act: &Act, public: bool) -> u32 {
        let a = self.act_id(act);
        match act {
            Act::Execute(e) if public && self.language.observers(*e).is_some() => a | PUBLIC_ACT,
            _ => a,
        }
    }

    /// The action model of `actor` taking `act` (cached).
    pub fn action_model(&mut self, actor: AgentId, act: &Act) -> Result<Rc<ActionModel>> {
        let a = self.act_id(act);
        Ok(self.action_model_by_index(actor, a)?.0)
    }

    /// The action model of `actor` taking the interned action `a`, with the
    /// ids of its events' preconditions (cached).
    fn action_model_by_index(&mut self, actor: AgentId, a: u32) -> Result<InternedActionModel> {
        if let Some((m, pres)) = self.action_models.get(&(actor, a)) {
            return Ok((m.clone(), pres.clone()));
        }
        let act = &self.acts[(a & !PUBLIC_ACT) as usize];
        let m = Rc::new(act.model_seen(actor, &mut self.language, &self.library, a & PUBLIC_ACT != 0)?);
        let pres: Rc<[FormulaId]> = m.events().iter().map(|e| self.formulas.intern(&e.precondition)).collect();
        self.action_models.insert((actor, a), (m.clone(), pres.clone()));
        Ok((m, pres))
    }

    /// Compute the updates not cached yet on `path` from now on (both paths
    /// give the same states and transitions; the default is [`ApplyPath::InPlace`]).
    pub fn set_apply_path(&mut self, path: ApplyPath) {
        self.apply_path = path;
    }

    /// `s ⊗ act` by `actor` (cached), with the implicit-belief-revision test.
    pub fn apply(&mut self, id: StateId, actor: AgentId, act: &Act) -> std::result::Result<Transition, String> {
        uncut(self.apply_polled(id, actor, act, false, &mut Poll::never()))
    }

    /// [`Workspace::apply`] asking `stop` now and then while it works (at most
    /// once every few dozen worlds' KB questions, once per contraction
    /// round): `None` if it said stop, with nothing cached.
    pub fn apply_within(
        &mut self,
        id: StateId,
        actor: AgentId,
        act: &Act,
        stop: &mut dyn FnMut() -> bool,
    ) -> Option<std::result::Result<Transition, String>> {
        self.apply_polled(id, actor, act, false, &mut Poll::new(stop))
    }

    /// [`Workspace::apply`] asking `poll`; with `public`, an execution as if
    /// everyone saw it (Pike's search, [`MctsConfig::public_executions`]).
    pub(super) fn apply_polled(
        &mut self,
        id: StateId,
        actor: AgentId,
        act: &Act,
        public: bool,
        poll: &mut Poll<'_>,
    ) -> Option<std::result::Result<Transition, String>> {
        let a = self.act_key(act, public);
        let key = (id, actor, a);
        if let Some(t) = self.transitions.get(&key) {
            self.stats.transition_hits += 1;
            return Some(t.clone());
        }
        let t = match self.compute(id, actor, a, poll) {
            Ok(None) => return None,
            Ok(Some(t)) => Ok(t),
            Err(e) => Err(error_text(e)),
        };
        self.stats.updates += 1;
        self.stored += 48;
        self.transitions.insert(key, t.clone());
        Some(t)
    }

    /// `s ⊗ act` for an action that was really taken: when the model says the
    /// actor would not have taken it (no designated event applies), the
    /// physical effect is applied without the actor's epistemic precondition
    /// (`actions::without_actor_beliefs`); the flag says so. Not cached.
    pub fn observe(&mut self, id: StateId, actor: AgentId, act: &Act) -> Result<(Transition, bool)> {
        match self.apply(id, actor, act) {
            Ok(t) => Ok((t, false)),
            Err(first) => {
                let model = self.action_model(actor, act)?;
                let bare = crate::update::actions::without_actor_beliefs(&model, actor)?;
                let before = self.states[id.0 as usize].clone();
                match before.product_traced(&self.language, &mut self.reasoner, &bare) {
                    Ok((product, _)) => {
                        Ok((Transition { state: self.intern(&product), implicit_revision: true }, true))
                    }
                    Err(_) => Err(crate::error::Error::invalid("", first)),
                }
            }
        }
    }

    /// The update of state `id` by `actor`'s interned action `a`; `Ok(None)`
    /// if `poll` said stop.
    fn compute(&mut self, id: StateId, actor: AgentId, a: u32, poll: &mut Poll<'_>) -> Result<Option<Transition>> {
        let (model, pres) = self.action_model_by_index(actor, a)?;
        if model.order().agents() != self.states[id.0 as usize].model().agents() {
            self.agents_differ(id, &model)?;
        }
        let mut sets = std::mem::take(&mut self.pre_sets);
        sets.clear();
        for &p in pres.iter() {
            let Some(set) = self.extension_within(id, p, poll) else {
                self.pre_sets = sets;
                return Ok(None);
            };
            sets.push(set.clone());
        }
        let out = match self.apply_path {
            ApplyPath::InPlace => {
                // Boxed, so that taking the buffers out moves one pointer.
                let mut buffers = self.apply_buffers.take().unwrap_or_default();
                let out = self.compute_in_place(id, actor, &model, &sets, &mut buffers, poll);
                self.apply_buffers = Some(buffers);
                out
            }
            ApplyPath::Built => self.compute_built(id, actor, &model, &sets, poll),
        };
        self.pre_sets = sets;
        out
    }

    /// The product's report that the action and the state's model have
    /// different numbers of agents (out of line: it never happens in a search).
    #[cold]
    #[inline(never)]
    fn agents_differ(&mut self, id: StateId, model: &ActionModel) -> Result<()> {
        let before = &self.states[id.0 as usize];
        before.product_traced(&self.language, &mut self.reasoner, model).map(|_| ())
    }

    /// [`Workspace::compute`] on [`ApplyPath::Built`], the preconditions'
    /// extensions being `sets` (out of line, so that the default path's code
    /// stays together).
    #[inline(never)]
    fn compute_built(
        &mut self,
        id: StateId,
        actor: AgentId,
        model: &ActionModel,
        sets: &[WorldSet],
        poll: &mut Poll<'_>,
    ) -> Result<Option<Transition>> {
        let before = &self.states[id.0 as usize];
        let Some((product, pairs)) = before.product_within(&mut self.reasoner, model, sets, poll)? else {
            return Ok(None);
        };
        let (old, new) = (before.model().order(), product.model().order());
        let Some(implicit_revision) = revises(old, new, product.designated(), &pairs, actor, poll) else {
            return Ok(None);
        };
        let Some(state) = self.intern_within(&product, poll) else { return Ok(None) };
        Ok(Some(Transition { state, implicit_revision }))
    }

    /// [`Workspace::compute`] on [`ApplyPath::InPlace`], the preconditions'
    /// extensions being `sets`: the same work in the same order, asking
    /// `poll` at the same points, but into `buffers`, so that an update
    /// whose contracted state is interned already allocates nothing.
    fn compute_in_place(
        &mut self,
        id: StateId,
        actor: AgentId,
        model: &ActionModel,
        sets: &[WorldSet],
        buffers: &mut ApplyBuffers,
        poll: &mut Poll<'_>,
    ) -> Result<Option<Transition>> {
        let ApplyBuffers { product, canonical, name } = buffers;
        let before = &self.states[id.0 as usize];
        if !before.product_parts(&mut self.reasoner, model, sets, poll, product)? {
            return Ok(None);
        }
        let old = before.model().order();
        let Some(implicit_revision) = revises(old, &product.order, &product.designated, &product.pairs, actor, poll)
        else {
            return Ok(None);
        };
        if !contract_parts(&product.kbs, &product.order, &product.designated, canonical, poll) {
            return Ok(None);
        }
        let Canonical { kbs, order, designated, .. } = &*canonical;
        let h = canonical_hash_of(designated, kbs, order);
        if let Some(state) = self.find_state(h, designated, kbs, order) {
            return Ok(Some(Transition { state, implicit_revision }));
        }
        let mh = model_hash_of(kbs, order);
        let m = match self.find_model(mh, kbs, order) {
            Some(m) => m,
            None => self.push_new_model(id, model, mh, product, canonical, name),
        };
        let state =
            State::new(self.models[m].clone(), designated.clone()).expect("contraction keeps designated worlds");
        Ok(Some(Transition { state: self.push_state(h, m, state), implicit_revision }))
    }

    /// Intern the model of a new contracted update of state `id` by
    /// `model` (hash `mh`): only now are its worlds' names made, each from
    /// the product world it takes its name from (in `name` first).
    #[inline(never)]
    fn push_new_model(
        &mut self,
        id: StateId,
        model: &ActionModel,
        mh: u64,
        product: &ProductParts,
        canonical: &Canonical,
        name: &mut String,
    ) -> usize {
        let before = self.states[id.0 as usize].model();
        let names =
            canonical.first.iter().map(|&p| product_world_name(before, model, product.pairs[p], name)).collect();
        let built = PlausibilityModel::with_shared_names(canonical.kbs.clone(), names, canonical.order.clone())
            .expect("contraction keeps a valid model");
        self.push_model(mh, Rc::new(built))
    }

    /// An estimate of the bytes the run keeps: the interned states and their
    /// distinct models (per world a KB and a name handle, and a class and a
    /// rank per agent), the remembered truth (two bits a world per model and
    /// formula), the reasoner's KBs and answers, and the cached transitions,
    /// repoints and candidates. It only grows; a search stops when it reaches
    /// [`Workspace::max_stored`].
    pub fn stored(&self) -> usize {
        self.stored + self.extensions.stored() + self.reasoner.stored()
    }

    /// Free everything but the states of `keep`: the other interned states,
    /// the models only they used, every cached answer, and the reasoner's
    /// KBs but those of the kept models ([`Reasoner::compact`];
    /// `docs/algorithm.md`, "Limits"). The kept states get new ids, returned
    /// as a [`Renumbering`]; every other id is void. Their KBs keep their
    /// order, so contracted models stay contracted and nothing is contracted
    /// again. `None`, and nothing changed, while the reasoner keeps a trace.
    pub fn compact(&mut self, keep: &[StateId]) -> Option<Renumbering> {
        let mut ids = keep.to_vec();
        ids.sort_unstable();
        ids.dedup();
        let mut kbs: Vec<KbId> = ids.iter().flat_map(|&id| self.state(id).model().kbs().iter().copied()).collect();
        kbs.sort_unstable();
        kbs.dedup();
        let renamed = self.reasoner.compact(&self.language, &kbs)?;
        let kept: Vec<State> = ids.iter().map(|&id| self.state(id).clone()).collect();
        self.states.clear();
        self.state_index.clear();
        self.state_next.clear();
        self.models.clear();
        self.model_index.clear();
        self.model_next.clear();
        self.model_of.clear();
        self.transitions.clear();
        self.extensions = ExtensionMemo::default();
        self.repoints.clear();
        self.repoints_one.clear();
        self.subjectives.clear();
        self.executable_memo.clear();
        self.candidate_memo.clear();
        self.stored = 0;
        // One renamed model per distinct kept model.
        let mut models: FastMap<*const PlausibilityModel, Rc<PlausibilityModel>> = FastMap::default();
        let mut to = Vec::with_capacity(ids.len());
        for s in &kept {
            let m = s.model();
            let model = models.entry(Rc::as_ptr(s.model_rc())).or_insert_with(|| {
                let kbs_now = m.kbs().iter().map(|kb| renamed[kbs.binary_search(kb).expect("a kept KB")]).collect();
                let model = PlausibilityModel::with_shared_names(kbs_now, m.names().to_vec(), m.order().clone())
                    .expect("renaming KBs keeps the shape of a valid model");
                Rc::new(model)
            });
            let state = State::new(model.clone(), s.designated().to_vec()).expect("the same designated worlds");
            to.push(self.intern_canonical(state));
        }
        Some(Renumbering { from: ids, to })
    }

    /// Counters so far.
    pub fn stats(&self) -> WorkspaceStats {
        WorkspaceStats { states: self.states.len(), models: self.models.len(), ..self.stats }
    }
}

/// An update's error as the transition cache keeps it (out of line).
#[cold]
#[inline(never)]
fn error_text(e: crate::error::Error) -> String {
    e.to_string()
}

/// At a designated world (`designated`) of an update whose order is `new`,
/// its worlds coming from the worlds `pairs` of a model whose order is
/// `old`, does some agent other than `actor` find most plausible, after the
/// update, a world that comes from a world it did not find most plausible
/// before? Ranks are dense from 0 in every class,
/// so the most plausible worlds of a class are those of rank 0. `None` if
/// `poll` (asked once per designated world and agent) said stop.
fn revises(
    old: &Plausibility,
    new: &Plausibility,
    designated: &[usize],
    pairs: &[(usize, usize)],
    actor: AgentId,
    poll: &mut Poll<'_>,
) -> Option<bool> {
    for &p in designated {
        let w = pairs[p].0;
        for a in 0..old.agents() {
            if a == actor.index() {
                continue;
            }
            if poll.spend(pairs.len()) {
                return None;
            }
            let (old_class, old_rank) = (old.classes_of(a), old.ranks_of(a));
            let (new_class, new_rank) = (new.classes_of(a), new.ranks_of(a));
            let (k, was_k) = (new_class[p], old_class[w]);
            let newly_best = (0..new_class.len()).any(|q| {
                let from = pairs[q].0;
                new_class[q] == k && new_rank[q] == 0 && !(old_class[from] == was_k && old_rank[from] == 0)
            });
            if newly_best {
                return Some(true);
            }
        }
    }
    Some(false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::{load_case_file, Case, CaseIndex, RandomTask};
    use crate::search::ActionTypes;
    use std::path::Path;

    fn registered(id: &str) -> Case {
        let index_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/index.json");
        let index = CaseIndex::read(&index_path).unwrap();
        let entry = index.find(id).unwrap_or_else(|| panic!("{id} is not registered"));
        load_case_file(&CaseIndex::path_of(&index_path, entry)).unwrap_or_else(|e| panic!("{id}: {}", e.report()))
    }

    fn random(id: &str) -> Case {
        RandomTask::from_id(id).and_then(|t| t.load()).unwrap_or_else(|e| panic!("{id}: {}", e.report()))
    }

    /// The case's workspace on `path` and its search root.
    fn root(case: Case, path: ApplyPath) -> (Workspace, StateId) {
        let (ego, initial) = (case.ego, case.initial.clone());
        let mut ws = Workspace::new(case.language, case.reasoner, case.library).unwrap();
        ws.set_apply_path(path);
        let own = ws.intern(&initial.local(ego));
        let believed = ws.state(own).believed_by(ego);
        let root = ws.intern(&believed);
        (ws, root)
    }

    fn assert_same_state(what: &str, a: &State, b: &State) {
        assert!(a.same_as(b), "{what}: the paths built different states");
        assert_eq!(a.model().names(), b.model().names(), "{what}: the paths named the worlds differently");
    }

    /// Walks up to `limit` states breadth-first from the case's search root
    /// with every candidate of every agent (executions also seen by all) on
    /// both paths, side by side, and compares every transition, state and
    /// world name, and the counters; every `stop_every`-th update is first
    /// tried with a stop after a few polls, which both paths must obey alike.
    /// Returns the updates computed and the worlds named `w.σ` seen.
    fn paths_agree(what: &str, load: impl Fn() -> Case, limit: usize) -> (u64, usize) {
        let (mut new, root_new) = root(load(), ApplyPath::InPlace);
        let (mut old, root_old) = root(load(), ApplyPath::Built);
        assert_eq!(root_new, root_old);
        let agents: Vec<AgentId> = new.language.agent_ids().collect();
        let mut queue = vec![root_new];
        let mut seen = std::collections::HashSet::from([root_new]);
        let (mut k, mut tries, mut dotted) = (0, 0usize, 0);
        while k < queue.len() && k < limit {
            let s = queue[k];
            k += 1;
            for &a in &agents {
                let others: Vec<AgentId> = agents.iter().copied().filter(|&b| b != a).collect();
                let acts = new.candidates(s, a, ActionTypes::ALL, &others);
                assert_eq!(acts, old.candidates(s, a, ActionTypes::ALL, &others), "{what}: candidates differ");
                for act in acts.iter() {
                    for public in [false, true] {
                        tries += 1;
                        if tries % 7 == 0 {
                            // A stop after a few polls: both stop, or both finish alike.
                            let fire = tries % 5;
                            let stopped = |ws: &mut Workspace| {
                                let mut polls = 0;
                                let mut stop = || {
                                    polls += 1;
                                    polls > fire
                                };
                                let t = ws.apply_polled(s, a, act, public, &mut Poll::new(&mut stop));
                                (t, polls)
                            };
                            let ((x, m), (y, n)) = (stopped(&mut new), stopped(&mut old));
                            assert_eq!(x, y, "{what}: a stopped update differs");
                            assert_eq!(m, n, "{what}: the paths polled differently");
                        }
                        let x = new.apply_polled(s, a, act, public, &mut Poll::never()).unwrap();
                        let y = old.apply_polled(s, a, act, public, &mut Poll::never()).unwrap();
                        assert_eq!(x, y, "{what}: state {s:?}, agent {a:?}, {act:?}: the transitions differ");
                        if let Ok(t) = x {
                            assert_same_state(what, new.state(t.state), old.state(t.state));
                            if seen.insert(t.state) {
                                queue.push(t.state);
                                dotted += new.state(t.state).model().names().iter().filter(|n| n.contains('.')).count();
                            }
                        }
                    }
                }
            }
        }
        // Repointing, looked up by parts, finds what interning the repointed state finds.
        for &s in queue.iter().take(limit) {
            let n = new.state(s).model().len();
            for pick in 0..(1usize << n.min(4)) {
                let d: Vec<usize> = (0..n.min(4)).filter(|&w| pick >> w & 1 == 1).rev().chain([pick % 7]).collect();
                let r = new.repoint(s, d.clone());
                let reference = match new.state(s).pointed_at(d.clone()) {
                    Ok(p) => new.intern(&p),
                    Err(_) => s,
                };
                assert_eq!(r, reference, "{what}: repointing {s:?} at {d:?}");
                assert_eq!(old.repoint(s, d.clone()), r, "{what}: repointing {s:?} at {d:?} on the other path");
            }
        }
        assert_eq!(new.stats(), old.stats(), "{what}: the counters differ");
        assert_eq!(new.stored(), old.stored(), "{what}: the stored estimates differ");
        for i in 0..new.states.len() {
            assert_same_state(what, &new.states[i], &old.states[i]);
            assert_eq!(new.model_of[i], old.model_of[i]);
        }
        (new.stats().updates, dotted)
    }

    #[test]
    fn both_apply_paths_build_the_same_states_and_names() {
        let mut dotted = 0;
        for id in ["breakfast/case1", "breakfast/unseen_mug", "sar/three_rooms", "word_puzzle/hat_or_cap"] {
            let (updates, d) = paths_agree(id, || registered(id), 40);
            assert!(updates > 20, "{id}: only {updates} updates");
            dotted += d;
        }
        for id in ["random/v8-d3-o14-c8-diff1-s1", "random/v8-d2-o14-c8-diff2-s0"] {
            let (updates, d) = paths_agree(id, || random(id), 60);
            assert!(updates > 20, "{id}: only {updates} updates");
            dotted += d;
        }
        // Some updates must have had several events, so names were built from pairs.
        assert!(dotted > 0, "no world was named after a product pair");
    }
}
