//! The compact belief description of a case, expanded into the initial
//! global pointed model `(M, w*)` (`docs/algorithm.md`, "Cases"; `domains/README.md`).
//!
//! Each contingent piece of the task is described on its own — a constraint
//! that some agents know and others doubt, or a choice that one agent has
//! settled — as a small local model. The initial model is their product:
//! a world is one world of each local model, its KB the union of theirs; for
//! each agent, two product worlds are in one class iff they are in one class
//! in every component, and ranks add up (independent pieces of belief combine
//! like Spohn's ranking functions). The true world is the tuple of the local
//! true worlds.

use crate::error::{Error, Result};
use crate::logic::{AgentId, ConstraintId};
use crate::model::{Plausibility, MAX_WORLDS};

/// What an agent believes about whether a constraint holds (or which value is chosen).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Opinion {
    /// Believes the constraint is in the KB.
    Present,
    /// Believes it is not.
    Absent,
    /// Finds both equally plausible.
    Unsure,
}

/// One contingent piece of the task.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BeliefPiece {
    /// Common knowledge: the constraint is in every KB (or in none).
    Shared {
        /// The constraint.
        constraint: ConstraintId,
        /// Whether it holds.
        present: bool,
    },
    /// Some agents know whether the constraint holds; the others have an opinion.
    Private {
        /// The constraint.
        constraint: ConstraintId,
        /// Whether it really holds.
        present: bool,
        /// Who knows the truth.
        knowers: Vec<AgentId>,
        /// What the others believe.
        others_believe: Opinion,
        /// What the knowers believe the others believe (default: the truth of it).
        knowers_think_others_believe: Opinion,
        /// Others who would not adopt the knowers' explanation of the truth.
        distrusted_by: Vec<AgentId>,
    },
    /// Some agents have settled the value of a variable; the others have an opinion.
    Choice {
        /// The intent constraint per candidate value (`v = d`), in order.
        candidates: Vec<ConstraintId>,
        /// Index of the settled value in `candidates`.
        chosen: usize,
        /// Who settled it (and knows it).
        choosers: Vec<AgentId>,
        /// Index of the value the others believe was chosen, or `None` if unsure.
        others_believe: Option<usize>,
    },
}

/// A small plausibility model: worlds as constraint sets, order, true world.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalModel {
    /// The constraints of each world.
    pub worlds: Vec<Vec<ConstraintId>>,
    /// Names of the worlds for people.
    pub names: Vec<String>,
    /// `class[a][w]`.
    pub class: Vec<Vec<u32>>,
    /// `rank[a][w]`.
    pub rank: Vec<Vec<u32>>,
    /// The true world.
    pub truth: usize,
}

fn rank_of(opinion: Opinion, present: bool) -> u32 {
    match (opinion, present) {
        (Opinion::Unsure, _) | (Opinion::Present, true) | (Opinion::Absent, false) => 0,
        _ => 1,
    }
}

/// The rank an agent who does not know the constraint gives a world with
/// `status` (`wrong`: a world where the knowers wrongly believe the truth `s`).
/// A distrusting agent that believes `¬s` ranks the wrong-belief world right
/// after its own belief, so an explanation of `s` leaves it believing `¬s`;
/// a trusting one ranks it last.
fn other_rank(opinion: Opinion, s: bool, status: bool, wrong: bool, distrusts: bool) -> u32 {
    let believes_not_s = opinion != Opinion::Unsure && rank_of(opinion, !s) == 0;
    match (wrong, distrusts) {
        (false, true) if believes_not_s && status == s => 2,
        (false, _) => rank_of(opinion, status),
        (true, false) => 3,
        (true, true) if opinion == Opinion::Unsure => 0,
        (true, true) => {
            if believes_not_s {
                1
            } else {
                2
            }
        }
    }
}

impl BeliefPiece {
    /// The local model of this piece for `agents` agents.
    pub fn local_model(&self, agents: usize) -> Result<LocalModel> {
        match self {
            BeliefPiece::Shared { constraint, present } => Ok(LocalModel {
                worlds: vec![if *present { vec![*constraint] } else { vec![] }],
                names: vec![String::new()],
                class: vec![vec![0]; agents],
                rank: vec![vec![0]; agents],
                truth: 0,
            }),
            BeliefPiece::Private {
                constraint,
                present,
                knowers,
                others_believe,
                knowers_think_others_believe,
                distrusted_by,
            } => {
                if knowers.is_empty() {
                    return Err(Error::invalid(
                        "knowers",
                        "a private constraint needs at least one agent who knows it",
                    ));
                }
                if let Some(d) = distrusted_by.iter().find(|d| knowers.contains(d)) {
                    return Err(Error::invalid("distrusted_by", format!("agent {} knows the constraint", d.index())));
                }
                // Layers of the others' opinion: the actual one, and the one the knowers think (if different).
                let mut layers = vec![*others_believe];
                if knowers_think_others_believe != others_believe {
                    layers.push(*knowers_think_others_believe);
                }
                let distrust = !distrusted_by.is_empty();
                let s = *present;
                let mut m = LocalModel {
                    worlds: vec![],
                    names: vec![],
                    class: vec![vec![]; agents],
                    rank: vec![vec![]; agents],
                    truth: 0,
                };
                let kb = |p: bool| if p { vec![*constraint] } else { vec![] };
                let thought = layers.len() - 1; // the layer the knowers find most plausible
                for (l, &opinion) in layers.iter().enumerate() {
                    // Knowers' preference between layers: the thought layer first.
                    let layer_rank = if l == thought { 0 } else { 1 };
                    let mut kinds = vec![(s, false), (!s, false)];
                    if distrust {
                        kinds.push((!s, true));
                    }
                    for (status, wrong) in kinds {
                        m.worlds.push(kb(status));
                        m.names.push(format!(
                            "{}{}{}",
                            if status { "+" } else { "-" },
                            if wrong { "'" } else { "" },
                            if l > 0 { "~" } else { "" }
                        ));
                        for a in 0..agents {
                            let agent = AgentId::new(a as u8);
                            let (class, rank) = if knowers.contains(&agent) {
                                // Class 0: worlds where the knowers believe the truth s (incl. the
                                // wrong-belief worlds); class 1: the worlds of ¬s.
                                if status == s || wrong {
                                    (0, if wrong { 2 + layer_rank } else { layer_rank })
                                } else {
                                    (1, layer_rank)
                                }
                            } else {
                                (l as u32, other_rank(opinion, s, status, wrong, distrusted_by.contains(&agent)))
                            };
                            m.class[a].push(class);
                            m.rank[a].push(rank);
                        }
                    }
                }
                m.truth = 0;
                Ok(m)
            }
            BeliefPiece::Choice { candidates, chosen, choosers, others_believe } => {
                if candidates.len() < 2 || *chosen >= candidates.len() {
                    return Err(Error::invalid(
                        "candidates",
                        "a choice needs at least two candidates, one of them chosen",
                    ));
                }
                if choosers.is_empty() {
                    return Err(Error::invalid("choosers", "a choice needs an agent who settled it"));
                }
                let n = candidates.len();
                let mut m = LocalModel {
                    worlds: candidates.iter().map(|&c| vec![c]).collect(),
                    names: (0..n).map(|i| format!("#{i}")).collect(),
                    class: vec![],
                    rank: vec![],
                    truth: *chosen,
                };
                for a in 0..agents {
                    if choosers.contains(&AgentId::new(a as u8)) {
                        m.class.push((0..n as u32).collect());
                        m.rank.push(vec![0; n]);
                    } else {
                        m.class.push(vec![0; n]);
                        m.rank.push((0..n).map(|i| others_believe.map_or(0, |b| if b == i { 0 } else { 1 })).collect());
                    }
                }
                Ok(m)
            }
        }
    }
}

/// The product of local models (worlds in lexicographic order of their components).
pub fn product(agents: usize, pieces: &[LocalModel]) -> Result<(LocalModel, Plausibility)> {
    let mut acc = LocalModel {
        worlds: vec![vec![]],
        names: vec![String::new()],
        class: vec![vec![0]; agents],
        rank: vec![vec![0]; agents],
        truth: 0,
    };
    for p in pieces {
        if let [kb] = p.worlds.as_slice() {
            // One world (a shared constraint): extend every world in place, so
            // that many shared constraints cost one pass each, not a copy.
            for (w, name) in acc.worlds.iter_mut().zip(&mut acc.names) {
                w.extend(kb);
                name.push_str(&p.names[0]);
            }
            for a in 0..agents {
                for (class, rank) in acc.class[a].iter_mut().zip(&mut acc.rank[a]) {
                    *rank += p.rank[a][0];
                    *class += p.class[a][0];
                }
            }
            continue;
        }
        let n = acc.worlds.len().saturating_mul(p.worlds.len());
        if n > MAX_WORLDS {
            return Err(Error::limit(
                "beliefs",
                format!("the belief description expands to more than {MAX_WORLDS} worlds"),
            ));
        }
        let mut next = LocalModel {
            worlds: vec![],
            names: vec![],
            class: vec![vec![]; agents],
            rank: vec![vec![]; agents],
            truth: acc.truth * p.worlds.len() + p.truth,
        };
        let width = p.worlds.len() as u32;
        for i in 0..acc.worlds.len() {
            for j in 0..p.worlds.len() {
                let mut kb = acc.worlds[i].clone();
                kb.extend(&p.worlds[j]);
                next.worlds.push(kb);
                next.names.push(format!("{}{}", acc.names[i], p.names[j]));
                for a in 0..agents {
                    next.class[a].push(acc.class[a][i] * width + p.class[a][j]);
                    next.rank[a].push(acc.rank[a][i] + p.rank[a][j]);
                }
            }
        }
        acc = next;
    }
    let order = Plausibility::new(agents, acc.worlds.len(), acc.class.clone(), acc.rank.clone())?;
    Ok((acc, order))
}
