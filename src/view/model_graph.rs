//! The picture of a state `(M, W_d)` as plain data, following the legend of
//! the paper's Figure 1 ("Background"): worlds are boxes listing their
//! knowledge bases, designated worlds are bold; for agent `a`, a single
//! arrow from `w` to `v` means `v <_a w` (v strictly more plausible), a
//! double-headed arrow means `w ≃_a v`, and no arrow means the worlds are in
//! different classes of `a`.
//!
//! To keep the picture readable, implied arrows are left out: self loops
//! (plausibility is reflexive), strict arrows except between adjacent rank
//! levels of a class (transitivity), and equi-plausibility arrows except
//! between consecutive worlds of a level. [`ModelGraph::legend`] says so.

use super::world_name::{executed_in, Executed, WorldName};
use crate::kb::Reasoner;
use crate::logic::{ConstraintId, ConstraintKind, Language, TimePointId};
use crate::model::State;
use serde::Serialize;

/// The picture of a state: worlds, per-agent orders and arrows, legend.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ModelGraph {
    /// Agent names; edges refer to agents by index into this list.
    pub agents: Vec<String>,
    /// The worlds, in the model's order.
    pub worlds: Vec<WorldNode>,
    /// Per agent: classes → rank levels (most plausible first) → world indices.
    pub orders: Vec<Vec<Vec<Vec<usize>>>>,
    /// The arrows to draw, but for the pairs of rank levels in `junctions`.
    pub edges: Vec<PlausibilityEdge>,
    /// The pairs of adjacent rank levels joined by more than
    /// [`JUNCTION_ABOVE`] strict arrows, given once each instead of arrow by
    /// arrow (pictures draw them through a dot), so that the graph grows
    /// linearly with the model.
    pub junctions: Vec<Junction>,
    /// How to read the picture, one sentence per line.
    pub legend: Vec<String>,
}

/// One world: a box listing its knowledge base.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct WorldNode {
    /// Index of the world in the model.
    pub index: usize,
    /// The world's name (as updates build it: `w1.exec.before_e_mug`).
    pub name: String,
    /// The world's name for people ("w1, if nothing happened"); the name itself unless a view sets it.
    pub label: String,
    /// Is it designated (drawn bold)?
    pub designated: bool,
    /// Is its knowledge base consistent (`¬entailed(false)`)?
    pub consistent: bool,
    /// The constraints of its knowledge base, in constraint-table order.
    pub constraints: Vec<KbConstraint>,
    /// For a world from the `skip` event of an execution some agent did not
    /// see (the world a non-observer believes, where it did not take place,
    /// [`WorldName::nothing_happened`]): what that means, for people ("as if
    /// ‘pick up the glass’ had not happened"); `None` for every other world.
    pub nothing_happened: Option<String>,
    /// For such a world: the time points (names in formulas) whose unseen
    /// execution did not take place here, as far as the model tells (an
    /// unseen execution's record is in another world and not in this one).
    pub not_happened: Vec<String>,
    /// The time points executed here, from its execution records, for its
    /// label: read only when its name has an execution with ordering
    /// conditions ([`WorldName::has_ordered_execution`]), empty otherwise.
    #[serde(skip)]
    pub executed: Vec<Executed>,
}

/// The legend's line for dashed boxes (only when such a world is drawn).
pub const NOTHING_HAPPENED_LEGEND: &str =
    "A dashed box is a world where a step some agent did not see did not happen: what that agent believes.";

/// The line for a world where unseen executions did not take place, given
/// the time points' phrases (`[]`: the model does not tell which).
pub fn nothing_happened_line(phrases: &[String]) -> String {
    match phrases {
        [] => "as if nothing had happened, for those who did not see it".to_string(),
        _ => {
            let quoted: Vec<String> = phrases.iter().map(|p| format!("‘{p}’")).collect();
            let joined = match quoted.split_last() {
                Some((last, init)) if !init.is_empty() => format!("{} and {last}", init.join(", ")),
                _ => quoted.join(""),
            };
            format!("as if {joined} had not happened")
        }
    }
}

/// A constraint in a world's knowledge base.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct KbConstraint {
    /// Its name, e.g. `C1`, if it has one.
    pub name: Option<String>,
    /// Its sentence for people, if it has one.
    pub label: Option<String>,
    /// The constraint as written in formulas (`var=value` atoms).
    pub text: String,
    /// Where it comes from: `task`, `intent`, `encoding`, `execution` or `query`.
    pub kind: &'static str,
    /// True when some world's knowledge base does not contain it.
    pub differs: bool,
}

/// What an arrow between two worlds says for one agent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeKind {
    /// Single arrow `from → to`: `to` is strictly more plausible than `from`.
    MorePlausible,
    /// Double-headed arrow: `from` and `to` are equally plausible.
    EquallyPlausible,
}

/// Two adjacent rank levels of a class joined by more strict arrows than
/// this are a [`Junction`] of the graph, not that many edges.
pub const JUNCTION_ABOVE: usize = 16;

/// Two adjacent rank levels of one class of an agent, joined by more than
/// [`JUNCTION_ABOVE`] strict arrows: every world of level `rank` finds every
/// world of level `rank - 1` strictly more plausible.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Junction {
    /// Index of the agent in [`ModelGraph::agents`].
    pub agent: usize,
    /// Index of the class in the agent's [`ModelGraph::orders`].
    pub class: usize,
    /// The less plausible level's rank (at least 1).
    pub rank: usize,
}

/// One arrow for one agent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct PlausibilityEdge {
    /// Index of the agent in [`ModelGraph::agents`].
    pub agent: usize,
    /// The world the arrow starts at.
    pub from: usize,
    /// The world the arrow points to.
    pub to: usize,
    /// What it says.
    pub kind: EdgeKind,
}

/// The name of a constraint kind in pictures and files.
pub fn kind_name(kind: ConstraintKind) -> &'static str {
    kind.wire_name()
}

impl ModelGraph {
    /// Should pictures fold the constraints every world shares into one list
    /// ("In every world: …")? When there are several worlds and some shared
    /// constraint is not a plan-library one (those are only counted anyway).
    pub fn folds_common(&self) -> bool {
        self.worlds.len() > 1 && self.worlds[0].constraints.iter().any(|c| !c.differs && c.kind != "encoding")
    }

    /// The legend's line about dashed boxes, when some world is a "nothing happened" one.
    fn with_nothing_happened_legend(mut self) -> ModelGraph {
        if self.worlds.iter().any(|w| w.nothing_happened.is_some()) {
            self.legend.push(NOTHING_HAPPENED_LEGEND.to_string());
        }
        self
    }

    /// The picture of `state` (asks the reasoner whether each world is consistent).
    pub fn new(language: &Language, reasoner: &mut Reasoner, state: &State) -> ModelGraph {
        let model = state.model();
        let n = model.len();
        let common: Vec<ConstraintId> = reasoner
            .constraints(model.kb(0))
            .iter()
            .copied()
            .filter(|&c| (1..n).all(|w| reasoner.contains(model.kb(w), c)))
            .collect();
        // The time points of unseen executions recorded in some world: a
        // `skip` world without one's record is one where it did not happen.
        // One flag per time point and world, and their union.
        let points = language.vocabulary().time_points().len();
        let mut unseen_in = vec![vec![false; points]; n];
        let mut unseen_anywhere = vec![false; points];
        for (w, flags) in unseen_in.iter_mut().enumerate() {
            for t in reasoner.constraints(model.kb(w)).iter().filter_map(|&c| language.unobserved_record(c)) {
                flags[t.index()] = true;
                unseen_anywhere[t.index()] = true;
            }
        }
        let worlds = (0..n)
            .map(|w| {
                let kb = model.kb(w);
                let constraints = reasoner
                    .constraints(kb)
                    .iter()
                    .map(|&c| {
                        let info = language.constraint(c);
                        KbConstraint {
                            name: info.name.clone(),
                            label: info.label.clone(),
                            text: info.expr.display(language.vocabulary()).to_string(),
                            kind: kind_name(info.kind),
                            differs: !common.contains(&c),
                        }
                    })
                    .collect();
                let parsed = WorldName::parse(model.name(w));
                let skipped = parsed.nothing_happened();
                let not_happened: Vec<String> = if skipped {
                    let voc = language.vocabulary();
                    (0..points)
                        .filter(|&t| unseen_anywhere[t] && !unseen_in[w][t])
                        .map(|t| voc.time_point(TimePointId::new(t as u32)).name.clone())
                        .collect()
                } else {
                    vec![]
                };
                WorldNode {
                    nothing_happened: skipped.then(|| nothing_happened_line(&not_happened)),
                    not_happened,
                    executed: if parsed.has_ordered_execution() { executed_in(language, reasoner, kb) } else { vec![] },
                    index: w,
                    name: model.name(w).to_string(),
                    label: model.name(w).to_string(),
                    designated: state.designated().contains(&w),
                    consistent: reasoner.consistent(language, kb),
                    constraints,
                }
            })
            .collect();
        let order = model.order();
        let mut orders = Vec::with_capacity(model.agents());
        let mut edges = Vec::new();
        let mut junctions = Vec::new();
        for a in 0..model.agents() {
            let mut classes: Vec<Vec<Vec<usize>>> = vec![Vec::new(); order.class_count(a)];
            for w in 0..n {
                let (k, r) = (order.class(a, w) as usize, order.rank(a, w) as usize);
                let levels = &mut classes[k];
                if levels.len() <= r {
                    levels.resize(r + 1, Vec::new());
                }
                levels[r].push(w);
            }
            for (k, levels) in classes.iter().enumerate() {
                for (r, level) in levels.iter().enumerate() {
                    for pair in level.windows(2) {
                        edges.push(PlausibilityEdge {
                            agent: a,
                            from: pair[0],
                            to: pair[1],
                            kind: EdgeKind::EquallyPlausible,
                        });
                    }
                    let Some(above) = r.checked_sub(1).map(|q| &levels[q]) else { continue };
                    if level.len().saturating_mul(above.len()) > JUNCTION_ABOVE {
                        junctions.push(Junction { agent: a, class: k, rank: r });
                        continue;
                    }
                    for &from in level {
                        for &to in above {
                            edges.push(PlausibilityEdge { agent: a, from, to, kind: EdgeKind::MorePlausible });
                        }
                    }
                }
            }
            orders.push(classes);
        }
        ModelGraph {
            agents: language.agents().to_vec(),
            worlds,
            orders,
            edges,
            junctions,
            legend: vec![
                "Each box is a world listing its knowledge base; designated worlds are bold.".to_string(),
                "A single arrow from w to v labelled a: agent a finds v strictly more plausible than w.".to_string(),
                "A double-headed arrow labelled a: agent a finds both worlds equally plausible.".to_string(),
                "No arrow for a: the worlds are in different classes of a (a tells them apart).".to_string(),
                "Implied and not drawn: self loops (every world is plausible to itself), and arrows that follow by transitivity.".to_string(),
                "Constraints marked * are not in every world's knowledge base.".to_string(),
            ],
        }
        .with_nothing_happened_legend()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::load_model;

    const FIGURE1: &str = include_str!("../../domains/models/figure1.json");
    const CASE2: &str = include_str!("../../domains/models/breakfast_case2.json");

    #[test]
    fn model_graph_figure1_follows_the_legend() {
        let mut m = load_model(FIGURE1, "figure1.json").unwrap();
        let g = ModelGraph::new(&m.language, &mut m.reasoner, &m.state);
        assert_eq!(g.agents, ["a", "b"]);
        // a tells the worlds apart: no arrow; b finds w2 strictly more plausible: w1 → w2.
        assert_eq!(g.edges, [PlausibilityEdge { agent: 1, from: 0, to: 1, kind: EdgeKind::MorePlausible }]);
        assert_eq!(g.orders[0], vec![vec![vec![0]], vec![vec![1]]]);
        assert_eq!(g.orders[1], vec![vec![vec![1], vec![0]]]);
        assert!(g.worlds[0].designated && !g.worlds[1].designated);
        assert_eq!(g.worlds[0].constraints.len(), 1);
        let p = &g.worlds[0].constraints[0];
        assert_eq!((p.name.as_deref(), p.text.as_str(), p.kind, p.differs), (Some("P"), "p=yes", "task", true));
        assert!(g.worlds.iter().all(|w| w.consistent));
        assert!(g.legend.iter().any(|l| l.contains("self loops")));
    }

    #[test]
    fn model_graph_case2_equiplausible_for_r_and_shared_c1() {
        let mut m = load_model(CASE2, "case2.json").unwrap();
        let g = ModelGraph::new(&m.language, &mut m.reasoner, &m.state);
        assert_eq!(g.edges, [PlausibilityEdge { agent: 0, from: 0, to: 1, kind: EdgeKind::EquallyPlausible }]);
        let differs: Vec<(&str, bool)> = g.worlds[0].constraints.iter().map(|c| (c.text.as_str(), c.differs)).collect();
        assert_eq!(differs.len(), 2);
        assert!(differs.contains(&("drink=coffee", true)));
        assert!(differs.iter().any(|&(t, d)| t.contains('|') && !d));
        let json = serde_json::to_string(&g).unwrap();
        assert!(json.contains(r#""kind":"equally_plausible""#), "{json}");
    }

    #[test]
    fn model_graph_strict_arrows_only_between_adjacent_levels() {
        let text = FIGURE1
            .replace(r#"{"name": "w2", "kb": []}"#, r#"{"name": "w2", "kb": []}, {"name": "w3", "kb": []}"#)
            .replace(r#""a": [[["w1"]], [["w2"]]]"#, r#""a": [[["w1"]], [["w2", "w3"]]]"#)
            .replace(r#""b": [[["w2"], ["w1"]]]"#, r#""b": [[["w3"], ["w2"], ["w1"]]]"#);
        let mut m = load_model(&text, "three.json").unwrap();
        // Contraction is not applied on load, so the three worlds stay.
        assert_eq!(m.state.model().len(), 3);
        let g = ModelGraph::new(&m.language, &mut m.reasoner, &m.state);
        let b: Vec<(usize, usize, EdgeKind)> =
            g.edges.iter().filter(|e| e.agent == 1).map(|e| (e.from, e.to, e.kind)).collect();
        assert_eq!(b, [(1, 2, EdgeKind::MorePlausible), (0, 1, EdgeKind::MorePlausible)]);
        let a: Vec<(usize, usize, EdgeKind)> =
            g.edges.iter().filter(|e| e.agent == 0).map(|e| (e.from, e.to, e.kind)).collect();
        assert_eq!(a, [(1, 2, EdgeKind::EquallyPlausible)]);
    }

    /// The graph of a model of `below + above` empty worlds where b finds
    /// the first `above` strictly more plausible than the other `below`, and
    /// a finds them all equally plausible.
    fn two_levels(above: usize, below: usize) -> ModelGraph {
        let names: Vec<String> = (0..above + below).map(|i| format!("w{i}")).collect();
        let model = serde_json::json!({
            "agents": ["a", "b"],
            "worlds": names.iter().map(|n| serde_json::json!({"name": n, "kb": []})).collect::<Vec<_>>(),
            "plausibility": {"a": [[names]], "b": [[&names[..above], &names[above..]]]},
            "designated": ["w0"],
        });
        let mut m = load_model(&model.to_string(), "levels.json").unwrap();
        ModelGraph::new(&m.language, &mut m.reasoner, &m.state)
    }

    #[test]
    fn model_graph_joins_two_levels_of_many_arrows_once() {
        let strict = |g: &ModelGraph| g.edges.iter().filter(|e| e.kind == EdgeKind::MorePlausible).count();
        // 4 × 4 = 16 arrows: drawn one by one.
        let g = two_levels(4, 4);
        assert_eq!((strict(&g), g.junctions.len()), (JUNCTION_ABOVE, 0));
        // 5 × 4 = 20 arrows: one junction of b's only class, from rank 1 to rank 0.
        let g = two_levels(5, 4);
        assert_eq!(strict(&g), 0);
        assert_eq!(g.junctions, [Junction { agent: 1, class: 0, rank: 1 }]);
        assert_eq!(g.orders[1][0].iter().map(Vec::len).collect::<Vec<_>>(), [5, 4]);
        // The equally plausible arrows stay one per neighbouring pair: a's 8, b's 4 + 3.
        assert_eq!(g.edges.len(), 8 + 4 + 3);
        // 2048 × 2048: four million arrows one by one, one junction here.
        let g = two_levels(2048, 2048);
        assert_eq!((strict(&g), g.junctions.len()), (0, 1));
        assert!(serde_json::to_string(&g).unwrap().len() < 2_000_000);
    }
}
