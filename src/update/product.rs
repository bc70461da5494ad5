//! The action-priority update `s ⊗ A` (Baltag & Smets 2008; `docs/algorithm.md`).
//!
//! Worlds are the pairs `(w, σ)` with `(M, w) ⊨ pre(σ)`, each KB changed by
//! `post(σ)`; for agent `a`, `(w,σ) ~_a (w',σ')` iff `w ~_a w'` and
//! `σ ~_a σ'`, and `(w,σ) ≤_a (w',σ')` iff `σ <_a σ'`, or `σ ≃_a σ'` and
//! `w ≤_a w'` — inside a class, the lexicographic order of
//! (event rank, world rank), re-densified. Designated: surviving pairs of
//! designated worlds and designated events. The result is contracted.

use super::action_model::ActionModel;
use crate::error::{Error, ErrorKind, Result};
use crate::kb::{KbId, Reasoner};
use crate::logic::Language;
use crate::model::{uncut, Plausibility, PlausibilityModel, Poll, State, Truth, WorldSet, MAX_WORLDS};
use std::rc::Rc;

/// An update's product with the pair `(w, σ)` each of its worlds comes from.
type Traced = (State, Vec<(usize, usize)>);

impl State {
    /// `s ⊗ A`, contracted. Fails if no designated pair survives (the action
    /// is not applicable) or the product exceeds [`MAX_WORLDS`].
    pub fn update(&self, language: &Language, reasoner: &mut Reasoner, action: &ActionModel) -> Result<State> {
        self.product(language, reasoner, action).map(|s| s.contracted())
    }

    /// `s ⊗ A` without contraction (for tests of the definition).
    pub fn product(&self, language: &Language, reasoner: &mut Reasoner, action: &ActionModel) -> Result<State> {
        self.product_traced(language, reasoner, action).map(|(s, _)| s)
    }

    /// `s ⊗ A` without contraction, with the pair `(w, σ)` each new world comes from.
    pub fn product_traced(
        &self,
        language: &Language,
        reasoner: &mut Reasoner,
        action: &ActionModel,
    ) -> Result<(State, Vec<(usize, usize)>)> {
        if action.order().agents() != self.model().agents() {
            return Err(agents_differ());
        }
        let mut truth = Truth::new(self.model());
        let pres: Vec<_> =
            action.events().iter().map(|e| truth.extension(language, reasoner, &e.precondition)).collect();
        self.product_given(reasoner, action, &pres)
    }

    /// [`Self::product_traced`] with the extensions of the events' preconditions
    /// on this state's model already computed (`pres[σ] = [pre(σ)]`), e.g. from
    /// a cache of truth.
    pub fn product_given(
        &self,
        reasoner: &mut Reasoner,
        action: &ActionModel,
        pres: &[WorldSet],
    ) -> Result<(State, Vec<(usize, usize)>)> {
        self.product_within(reasoner, action, pres, &mut Poll::never()).map(uncut)
    }

    /// [`Self::product_given`], asking `poll` once per world of the product
    /// as its KBs are edited and once per agent as its order is built; `Ok(None)`
    /// if it said stop (the KBs edited so far stay interned in the reasoner).
    pub(crate) fn product_within(
        &self,
        reasoner: &mut Reasoner,
        action: &ActionModel,
        pres: &[WorldSet],
        poll: &mut Poll<'_>,
    ) -> Result<Option<Traced>> {
        let mut parts = ProductParts::default();
        if !self.product_parts(reasoner, action, pres, poll, &mut parts)? {
            return Ok(None);
        }
        let mut scratch = String::new();
        let names = parts.pairs.iter().map(|&p| product_world_name(self.model(), action, p, &mut scratch)).collect();
        let model = PlausibilityModel::with_shared_names(parts.kbs, names, parts.order)?;
        Ok(Some((State::new(Rc::new(model), parts.designated)?, parts.pairs)))
    }

    /// The work of [`Self::product_within`] but the world names, written into
    /// `out` (its buffers reused); `Ok(false)` if `poll` said stop.
    pub(crate) fn product_parts(
        &self,
        reasoner: &mut Reasoner,
        action: &ActionModel,
        pres: &[WorldSet],
        poll: &mut Poll<'_>,
        out: &mut ProductParts,
    ) -> Result<bool> {
        let model = self.model();
        if action.order().agents() != model.agents() {
            return Err(agents_differ());
        }
        if pres.len() != action.events().len() {
            return Err(one_extension_per_event());
        }
        let ProductParts { pairs, designated, kbs, order } = out;
        pairs.clear();
        pairs.reserve(model.len());
        for w in 0..model.len() {
            for (s, pre) in pres.iter().enumerate() {
                if pre.contains(w) {
                    pairs.push((w, s));
                }
            }
            if pairs.len() > MAX_WORLDS {
                return Err(too_many_worlds());
            }
        }
        designated.clear();
        designated.extend(
            pairs
                .iter()
                .enumerate()
                .filter(|(_, (w, s))| self.designated().binary_search(w).is_ok() && action.designated().contains(s))
                .map(|(i, _)| i),
        );
        if designated.is_empty() {
            return Err(not_applicable());
        }
        kbs.clear();
        kbs.reserve(pairs.len());
        for &(w, s) in pairs.iter() {
            let post = &action.events()[s].postcondition;
            if poll.spend(1 + post.len()) {
                return Ok(false);
            }
            let mut kb = model.kb(w);
            for lit in post {
                kb = reasoner.edit(kb, lit.constraint, lit.add);
            }
            kbs.push(kb);
        }
        let (wo, eo) = (model.order(), action.order());
        let agents = model.agents();
        let width = eo.len() as u32;
        // The poll is asked once per agent, as the first release did while
        // building each agent's order (nothing between asks another poll).
        for _ in 0..agents {
            if poll.spend(pairs.len()) {
                return Ok(false);
            }
        }
        let n = pairs.len();
        order.refill_flat(agents, n, |class, rank| {
            for a in 0..agents {
                // Class labels and lexicographic ranks, agent after agent;
                // refill_flat renumbers and densifies.
                let (wc, ec, wr, er) = (wo.classes_of(a), eo.classes_of(a), wo.ranks_of(a), eo.ranks_of(a));
                let (class, rank) = (&mut class[a * n..(a + 1) * n], &mut rank[a * n..(a + 1) * n]);
                for ((c, r), &(w, s)) in class.iter_mut().zip(rank.iter_mut()).zip(pairs.iter()) {
                    *c = wc[w] * width + ec[s];
                    *r = er[s] * MAX_WORLDS as u32 + wr[w];
                }
            }
        });
        Ok(true)
    }
}

/// An update's product `s ⊗ A` without its world names, in buffers kept for
/// reuse (`Workspace`'s updates; `docs/algorithm.md`, "Performance
/// Optimization — the workspace"): the pair `(w, σ)` each world comes from,
/// the designated worlds, the worlds' KBs and the normalised order.
pub(crate) struct ProductParts {
    /// The pair `(w, σ)` of each world of the product.
    pub(crate) pairs: Vec<(usize, usize)>,
    /// The designated worlds, increasing.
    pub(crate) designated: Vec<usize>,
    /// The KB of each world.
    pub(crate) kbs: Vec<KbId>,
    /// The plausibility order, normalised.
    pub(crate) order: Plausibility,
}

impl Default for ProductParts {
    fn default() -> Self {
        ProductParts { pairs: Vec::new(), designated: Vec::new(), kbs: Vec::new(), order: Plausibility::empty() }
    }
}

/// The name of the product world `(w, σ)` of `s ⊗ A` for people: `w`'s own
/// name when the action has one event, `"w.σ"` otherwise (written in
/// `scratch` first, so that the name is the one allocation).
pub(crate) fn product_world_name(
    model: &PlausibilityModel,
    action: &ActionModel,
    (w, s): (usize, usize),
    scratch: &mut String,
) -> Rc<str> {
    if action.events().len() == 1 {
        model.names()[w].clone()
    } else {
        // `format!("{w}.{σ}")` without the formatting machinery.
        scratch.clear();
        scratch.push_str(model.name(w));
        scratch.push('.');
        scratch.push_str(&action.events()[s].name);
        Rc::from(scratch.as_str())
    }
}

#[cold]
#[inline(never)]
fn agents_differ() -> Error {
    Error::invalid("", "the action and the model have different numbers of agents")
}

#[cold]
#[inline(never)]
fn one_extension_per_event() -> Error {
    Error::invalid("", "one precondition extension is needed per event")
}

#[cold]
#[inline(never)]
fn too_many_worlds() -> Error {
    Error::limit("", format!("the update would have more than {MAX_WORLDS} worlds"))
}

#[cold]
#[inline(never)]
fn not_applicable() -> Error {
    Error {
        location: String::new(),
        kind: ErrorKind::NotApplicable("no designated event's precondition holds at a designated world".to_string()),
    }
}
