//! The shared work of a run: the task's language, reasoner and plan library,
//! with interned states, cached transitions, cached truth and cached action
//! models, so that thousands of search nodes share their work (paper,
//! "Performance Optimization"; DESIGN.md §2, "canonical hash").

use super::act::Act;
use crate::error::Result;
use crate::kb::hash::FastMap;
use crate::kb::Reasoner;
use crate::logic::{AgentId, Formula, Language};
use crate::model::{PlausibilityModel, State, Truth, WorldSet};
use crate::plan::PlanLibrary;
use crate::update::ActionModel;
use std::rc::Rc;

/// Index of an interned state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct StateId(pub u32);

/// The result of applying an action to an interned state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// The new state.
    pub state: StateId,
    /// Did some agent other than the actor get a most plausible world that
    /// was not most plausible for it before (at a designated world)?
    pub implicit_revision: bool,
}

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
    /// Formula extensions computed.
    pub extensions: u64,
    /// Formula extensions answered from the cache.
    pub extension_hits: u64,
}

/// Language, reasoner, plan library and the caches of one run.
pub struct Workspace {
    /// The task's language.
    pub language: Language,
    /// The task's reasoner.
    pub reasoner: Reasoner,
    /// The plan library.
    pub library: PlanLibrary,
    states: Vec<State>,
    state_index: FastMap<u64, Vec<StateId>>,
    models: Vec<Rc<PlausibilityModel>>,
    model_index: FastMap<u64, Vec<usize>>,
    model_of: Vec<usize>,
    transitions: FastMap<(StateId, AgentId, Act), std::result::Result<Transition, String>>,
    extensions: FastMap<(usize, Formula), WorldSet>,
    action_models: FastMap<(AgentId, Act), Rc<ActionModel>>,
    failure: Formula,
    stats: WorkspaceStats,
}

fn model_hash(m: &PlausibilityModel) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = crate::kb::hash::FastHasher::default();
    m.kbs().hash(&mut h);
    m.order().hash(&mut h);
    h.finish()
}

impl Workspace {
    /// A workspace over a task.
    pub fn new(mut language: Language, reasoner: Reasoner, library: PlanLibrary) -> Result<Self> {
        let failure = PlanLibrary::failure(&mut language)?;
        Ok(Workspace {
            language,
            reasoner,
            library,
            states: Vec::new(),
            state_index: FastMap::default(),
            models: Vec::new(),
            model_index: FastMap::default(),
            model_of: Vec::new(),
            transitions: FastMap::default(),
            extensions: FastMap::default(),
            action_models: FastMap::default(),
            failure,
            stats: WorkspaceStats::default(),
        })
    }

    /// The formula `entailed(false)`.
    pub fn failure(&self) -> &Formula {
        &self.failure
    }

    /// Intern a state (contracted first); equal states get the same id.
    pub fn intern(&mut self, state: &State) -> StateId {
        self.intern_canonical(state.contracted())
    }

    /// Intern a state that is already contracted (its model is canonical).
    fn intern_canonical(&mut self, state: State) -> StateId {
        let h = state.canonical_hash();
        if let Some(ids) = self.state_index.get(&h) {
            for &id in ids {
                if self.states[id.0 as usize].same_as(&state) {
                    return id;
                }
            }
        }
        // Share the model with an equal one already interned.
        let mh = model_hash(state.model());
        let mut model = None;
        if let Some(ms) = self.model_index.get(&mh) {
            for &m in ms {
                let known = &self.models[m];
                if known.kbs() == state.model().kbs() && known.order() == state.model().order() {
                    model = Some(m);
                }
            }
        }
        let m = match model {
            Some(m) => m,
            None => {
                self.models.push(state.model_rc().clone());
                self.model_index.entry(mh).or_default().push(self.models.len() - 1);
                self.models.len() - 1
            }
        };
        let shared = State::new(self.models[m].clone(), state.designated().to_vec()).unwrap_or(state);
        let id = StateId(self.states.len() as u32);
        self.states.push(shared);
        self.model_of.push(m);
        self.state_index.entry(h).or_default().push(id);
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
        match self.states[id.0 as usize].pointed_at(designated) {
            Ok(s) => self.intern_canonical(s),
            Err(_) => id,
        }
    }

    /// `[φ]` on the model of state `id` (cached per model).
    pub fn extension(&mut self, id: StateId, f: &Formula) -> WorldSet {
        let m = self.model_of[id.0 as usize];
        if let Some(s) = self.extensions.get(&(m, f.clone())) {
            self.stats.extension_hits += 1;
            return s.clone();
        }
        self.stats.extensions += 1;
        let model = self.models[m].clone();
        let s = Truth::new(&model).extension(&self.language, &mut self.reasoner, f);
        self.extensions.insert((m, f.clone()), s.clone());
        s
    }

    /// `s ⊨ φ`: true at every designated world.
    pub fn holds(&mut self, id: StateId, f: &Formula) -> bool {
        let ext = self.extension(id, f);
        self.states[id.0 as usize].designated().iter().all(|&w| ext.contains(w))
    }

    /// `(M, w) ⊨ φ`.
    pub fn holds_at(&mut self, id: StateId, f: &Formula, w: usize) -> bool {
        self.extension(id, f).contains(w)
    }

    /// The action model of `actor` taking `act` (cached).
    pub fn action_model(&mut self, actor: AgentId, act: &Act) -> Result<Rc<ActionModel>> {
        if let Some(m) = self.action_models.get(&(actor, act.clone())) {
            return Ok(m.clone());
        }
        let m = Rc::new(act.model(actor, &mut self.language, &self.library)?);
        self.action_models.insert((actor, act.clone()), m.clone());
        Ok(m)
    }

    /// `s ⊗ act` by `actor` (cached), with the implicit-belief-revision test.
    pub fn apply(&mut self, id: StateId, actor: AgentId, act: &Act) -> std::result::Result<Transition, String> {
        let key = (id, actor, act.clone());
        if let Some(t) = self.transitions.get(&key) {
            self.stats.transition_hits += 1;
            return t.clone();
        }
        self.stats.updates += 1;
        let t = self.compute(id, actor, act).map_err(|e| e.to_string());
        self.transitions.insert(key, t.clone());
        t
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

    fn compute(&mut self, id: StateId, actor: AgentId, act: &Act) -> Result<Transition> {
        let model = self.action_model(actor, act)?;
        let before = self.states[id.0 as usize].clone();
        let (product, pairs) = before.product_traced(&self.language, &mut self.reasoner, &model)?;
        let implicit_revision = revises(&before, &product, &pairs, actor);
        let state = self.intern(&product);
        Ok(Transition { state, implicit_revision })
    }

    /// Counters so far.
    pub fn stats(&self) -> WorkspaceStats {
        WorkspaceStats { states: self.states.len(), models: self.models.len(), ..self.stats }
    }
}

/// At a designated world of `before`, does some agent other than `actor`
/// find most plausible, after the update, a world that comes from a world it
/// did not find most plausible before?
fn revises(before: &State, after: &State, pairs: &[(usize, usize)], actor: AgentId) -> bool {
    let (old, new) = (before.model().order(), after.model().order());
    for &p in after.designated() {
        let w = pairs[p].0;
        for a in 0..old.agents() {
            if a == actor.0 as usize {
                continue;
            }
            let was = old.min(a, old.cc(a, w));
            if new.min(a, new.cc(a, p)).iter().any(|&q| !was.contains(&pairs[q].0)) {
                return true;
            }
        }
    }
    false
}
