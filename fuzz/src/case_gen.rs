//! Structure-aware cases: a [`CaseSpec`] drawn by `arbitrary` from the
//! fuzzer's bytes is a small plan library (decision variables, time points
//! with guards, orderings), named constraints, agents, a compact belief
//! description or an explicit model, a history and checks, written as a case
//! file (format: `domains/README.md`; the paper's "Online Execution Problem"
//! and `docs/algorithm.md`, "Cases"). Every index is taken modulo what exists,
//! so most specs give a case that loads; the rest exercise the loader's
//! errors. Counts are capped so that a run stays short.

use arbitrary::Arbitrary;
use epike::agents::{AgentKind, KeptTrees, RunOptions};
use serde_json::{json, Map, Value};

/// Most agents in a generated case.
pub const MAX_AGENTS: usize = 3;
/// Most decision variables.
pub const MAX_VARIABLES: usize = 3;
/// Most values per variable.
pub const MAX_VALUES: usize = 3;
/// Most time points besides the one per assignment.
pub const MAX_EXTRA_TIME_POINTS: usize = 2;
/// Most ordering constraints.
pub const MAX_ORDERINGS: usize = 6;
/// Most named constraints.
pub const MAX_CONSTRAINTS: usize = 4;
/// Most belief pieces.
pub const MAX_BELIEFS: usize = 4;
/// Most worlds of an explicit model.
pub const MAX_WORLDS: usize = 4;
/// Most history actions.
pub const MAX_HISTORY: usize = 2;
/// Most checks.
pub const MAX_CHECKS: usize = 3;
/// Deepest constraint or formula written (deeper parts become `true`).
pub const MAX_DEPTH: usize = 4;
/// Most MCTS iterations per decision in the simulation.
pub const MAX_SIM_ITERATIONS: u32 = 8;
/// Most steps of the simulation.
pub const MAX_SIM_STEPS: u32 = 4;

/// A constraint over the vocabulary (indices are taken modulo what exists).
#[derive(Arbitrary, Debug, Clone)]
pub enum ExprSpec {
    /// `true`
    True,
    /// `false`
    False,
    /// `var=value`
    Assign(u8, u8),
    /// A bare value (every value name is unique, so it names one assignment).
    Value(u8, u8),
    /// A time point.
    TimePoint(u8),
    /// `!c`
    Not(Box<ExprSpec>),
    /// `(a & b)`
    And(Box<ExprSpec>, Box<ExprSpec>),
    /// `(a | b)`
    Or(Box<ExprSpec>, Box<ExprSpec>),
    /// `(a -> b)`
    Implies(Box<ExprSpec>, Box<ExprSpec>),
    /// `(a <-> b)`
    Iff(Box<ExprSpec>, Box<ExprSpec>),
}

/// The argument of `in`, `entailed` and `sat`.
#[derive(Arbitrary, Debug, Clone)]
pub enum ArgSpec {
    /// A named constraint of the case.
    Named(u8),
    /// A constraint written out.
    Expr(ExprSpec),
}

/// A formula of `L_KB` (paper, "Conditional Doxastic Logic on Knowledge Bases").
#[derive(Arbitrary, Debug, Clone)]
pub enum FormulaSpec {
    /// `true`
    True,
    /// `false`
    False,
    /// `suc`
    Suc,
    /// `in(c)`
    In(ArgSpec),
    /// `entailed(c)`
    Entailed(ArgSpec),
    /// `sat(c)`
    Sat(ArgSpec),
    /// `!f`
    Not(Box<FormulaSpec>),
    /// `(f & g)`
    And(Box<FormulaSpec>, Box<FormulaSpec>),
    /// `(f | g)`
    Or(Box<FormulaSpec>, Box<FormulaSpec>),
    /// `(f -> g)`
    Implies(Box<FormulaSpec>, Box<FormulaSpec>),
    /// `(f <-> g)`
    Iff(Box<FormulaSpec>, Box<FormulaSpec>),
    /// `B[a] f` or `B[a | c] f`
    Believes(u8, Option<Box<FormulaSpec>>, Box<FormulaSpec>),
}

/// A formula of the explainable fragment `φ ::= ¬φ | B_a φ | in(c)`.
#[derive(Arbitrary, Debug, Clone)]
pub enum ExplainSpec {
    /// `in(c)`
    In(ArgSpec),
    /// `!φ`
    Not(Box<ExplainSpec>),
    /// `B[a] φ`
    Believes(u8, Box<ExplainSpec>),
}

/// What the others believe of a private constraint.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum OpinionSpec {
    /// `present`
    Present,
    /// `absent`
    Absent,
    /// `unsure`
    Unsure,
}

/// One piece of the compact belief description (agent sets are bit masks).
#[derive(Arbitrary, Debug, Clone)]
pub enum BeliefSpec {
    /// `{"shared": …}`
    Shared {
        /// Which named constraint.
        constraint: u8,
        /// Whether it holds.
        holds: bool,
    },
    /// `{"private": …}`
    Private {
        /// Which named constraint.
        constraint: u8,
        /// Whether it holds.
        holds: bool,
        /// Who knows (mask).
        knowers: u8,
        /// What the others believe.
        others_believe: OpinionSpec,
        /// What the knowers think the others believe.
        knowers_think: Option<OpinionSpec>,
        /// Who distrusts the knowers (mask).
        distrusted_by: u8,
    },
    /// `{"choice": …}`
    Choice {
        /// Which variable.
        variable: u8,
        /// The chosen value.
        chosen: u8,
        /// The candidate values (mask), if given.
        candidates: Option<u8>,
        /// Who chose (mask).
        choosers: u8,
        /// The value the others believe, if given.
        others_believe: Option<u8>,
    },
}

/// One world of an explicit model, with its place in each agent's order.
#[derive(Arbitrary, Debug, Clone)]
pub struct WorldSpec {
    /// Which named constraints are in its KB (mask).
    kb: u8,
    /// An intent `var=value` in its KB, if any.
    intent: Option<(u8, u8)>,
    /// Per agent: the epistemic class (taken modulo 2).
    classes: [u8; MAX_AGENTS],
    /// Per agent: the rank level within the class (taken modulo 3).
    ranks: [u8; MAX_AGENTS],
}

/// An explicit initial model: worlds and the true world.
#[derive(Arbitrary, Debug, Clone)]
pub struct ModelSpec {
    /// The worlds (at least one is written).
    worlds: Vec<WorldSpec>,
    /// The true world.
    truth: u8,
}

/// An action taken before the case starts.
#[derive(Arbitrary, Debug, Clone)]
pub enum HistorySpec {
    /// `{"execute": e}`
    Execute(u8),
    /// `{"intent": {"agent", "constraint"}}`
    Intent(u8, ExprSpec),
    /// `{"explain": {"agent", "formula"}}`
    Explain(u8, ExplainSpec),
}

/// A time point besides the one per assignment: guarded by an assignment
/// (or by `true`, or by two assignments), with its owner.
#[derive(Arbitrary, Debug, Clone)]
pub struct TimePointSpec {
    variable: u8,
    value: u8,
    owner: u8,
    guard: u8,
}

/// A time point as written: its owner and its guard's assignments.
struct TimePointOut {
    owner: usize,
    guard: Vec<(usize, usize)>,
}

/// The whole case, and the run made on it.
#[derive(Arbitrary, Debug, Clone)]
pub struct CaseSpec {
    /// The seed of the run.
    pub seed: u64,
    agents: u8,
    ego: u8,
    variables: Vec<u8>,
    owners: Vec<u8>,
    time_points: Vec<TimePointSpec>,
    orderings: Vec<(u8, u8, u8)>,
    constraints: Vec<ExprSpec>,
    beliefs: Vec<BeliefSpec>,
    model: Option<ModelSpec>,
    history: Vec<HistorySpec>,
    checks: Vec<(FormulaSpec, bool)>,
    pike: u8,
    iterations: u8,
    max_steps: u8,
}

/// The sizes of the vocabulary written, for taking indices modulo them.
struct Shape {
    agents: usize,
    values: Vec<usize>,
    time_points: Vec<TimePointOut>,
    constraints: usize,
}

fn agent_name(i: usize) -> String {
    format!("A{i}")
}

fn variable_name(i: usize) -> String {
    format!("v{i}")
}

/// Values are unique across variables (`a0`, `b1`, …), so bare values are unambiguous.
fn value_name(var: usize, d: usize) -> String {
    format!("{}{d}", (b'a' + var as u8) as char)
}

fn time_point_name(i: usize) -> String {
    format!("t{i}")
}

fn constraint_name(i: usize) -> String {
    format!("C{i}")
}

impl Shape {
    fn assignment(&self, var: u8, value: u8) -> (usize, usize) {
        let v = var as usize % self.values.len();
        (v, value as usize % self.values[v])
    }

    fn assign_text(&self, var: u8, value: u8) -> String {
        let (v, d) = self.assignment(var, value);
        format!("{}={}", variable_name(v), value_name(v, d))
    }

    fn guard_text(guard: &[(usize, usize)]) -> String {
        if guard.is_empty() {
            return "true".into();
        }
        let parts: Vec<String> =
            guard.iter().map(|&(v, d)| format!("{}={}", variable_name(v), value_name(v, d))).collect();
        parts.join(" & ")
    }

    fn agents_in(&self, mask: u8) -> Vec<String> {
        (0..self.agents).filter(|i| mask & (1 << i) != 0).map(agent_name).collect()
    }

    /// Some agents but not all (when there are two or more): the knowers of a private constraint.
    fn some_agents(&self, mask: u8) -> Vec<String> {
        let all = (1u8 << self.agents) - 1;
        let mut m = mask & all;
        if m == 0 {
            m = 1 << (mask as usize % self.agents);
        }
        if m == all && self.agents > 1 {
            m &= !(1 << (mask as usize % self.agents));
        }
        self.agents_in(m)
    }

    fn agent(&self, i: u8) -> String {
        agent_name(i as usize % self.agents)
    }

    fn expr(&self, e: &ExprSpec, depth: usize) -> String {
        let bin = |op: &str, a: &ExprSpec, b: &ExprSpec| {
            format!("({} {op} {})", self.expr(a, depth + 1), self.expr(b, depth + 1))
        };
        match e {
            ExprSpec::True => "true".into(),
            ExprSpec::False => "false".into(),
            ExprSpec::Assign(v, d) => self.assign_text(*v, *d),
            ExprSpec::Value(v, d) => {
                let (v, d) = self.assignment(*v, *d);
                value_name(v, d)
            }
            ExprSpec::TimePoint(t) if !self.time_points.is_empty() => {
                time_point_name(*t as usize % self.time_points.len())
            }
            ExprSpec::TimePoint(_) => "true".into(),
            _ if depth >= MAX_DEPTH => "true".into(),
            ExprSpec::Not(a) => format!("!{}", self.expr(a, depth + 1)),
            ExprSpec::And(a, b) => bin("&", a, b),
            ExprSpec::Or(a, b) => bin("|", a, b),
            ExprSpec::Implies(a, b) => bin("->", a, b),
            ExprSpec::Iff(a, b) => bin("<->", a, b),
        }
    }

    fn arg(&self, a: &ArgSpec, depth: usize) -> String {
        match a {
            ArgSpec::Named(i) if self.constraints > 0 => constraint_name(*i as usize % self.constraints),
            ArgSpec::Named(_) => "true".into(),
            ArgSpec::Expr(e) => self.expr(e, depth),
        }
    }

    fn formula(&self, f: &FormulaSpec, depth: usize) -> String {
        let bin = |op: &str, a: &FormulaSpec, b: &FormulaSpec| {
            format!("({} {op} {})", self.formula(a, depth + 1), self.formula(b, depth + 1))
        };
        match f {
            FormulaSpec::True => "true".into(),
            FormulaSpec::False => "false".into(),
            FormulaSpec::Suc => "suc".into(),
            FormulaSpec::In(a) => format!("in({})", self.arg(a, depth + 1)),
            FormulaSpec::Entailed(a) => format!("entailed({})", self.arg(a, depth + 1)),
            FormulaSpec::Sat(a) => format!("sat({})", self.arg(a, depth + 1)),
            _ if depth >= MAX_DEPTH => "true".into(),
            FormulaSpec::Not(a) => format!("!{}", self.formula(a, depth + 1)),
            FormulaSpec::And(a, b) => bin("&", a, b),
            FormulaSpec::Or(a, b) => bin("|", a, b),
            FormulaSpec::Implies(a, b) => bin("->", a, b),
            FormulaSpec::Iff(a, b) => bin("<->", a, b),
            FormulaSpec::Believes(a, None, body) => format!("B[{}] {}", self.agent(*a), self.formula(body, depth + 1)),
            FormulaSpec::Believes(a, Some(c), body) => {
                format!("B[{} | {}] {}", self.agent(*a), self.formula(c, depth + 1), self.formula(body, depth + 1))
            }
        }
    }

    fn explainable(&self, f: &ExplainSpec, depth: usize) -> String {
        match f {
            ExplainSpec::In(a) => format!("in({})", self.arg(a, depth + 1)),
            _ if depth >= MAX_DEPTH => "in(true)".into(),
            ExplainSpec::Not(a) => format!("!{}", self.explainable(a, depth + 1)),
            ExplainSpec::Believes(a, body) => format!("B[{}] {}", self.agent(*a), self.explainable(body, depth + 1)),
        }
    }

    fn opinion(o: OpinionSpec) -> &'static str {
        match o {
            OpinionSpec::Present => "present",
            OpinionSpec::Absent => "absent",
            OpinionSpec::Unsure => "unsure",
        }
    }

    fn belief(&self, b: &BeliefSpec) -> Value {
        let named = |c: u8| constraint_name(c as usize % self.constraints.max(1));
        match b {
            BeliefSpec::Shared { constraint, holds } => {
                json!({"shared": {"constraint": named(*constraint), "holds": holds}})
            }
            BeliefSpec::Private { constraint, holds, knowers, others_believe, knowers_think, distrusted_by } => {
                let mut p = Map::new();
                p.insert("constraint".into(), named(*constraint).into());
                p.insert("holds".into(), (*holds).into());
                let knowers = self.some_agents(*knowers);
                p.insert("others_believe".into(), Self::opinion(*others_believe).into());
                if let Some(k) = knowers_think {
                    p.insert("knowers_think_others_believe".into(), Self::opinion(*k).into());
                }
                let distrust: Vec<String> =
                    self.agents_in(*distrusted_by).into_iter().filter(|a| !knowers.contains(a)).collect();
                p.insert("knowers".into(), knowers.into());
                if !distrust.is_empty() {
                    p.insert("distrusted_by".into(), distrust.into());
                }
                json!({ "private": p })
            }
            BeliefSpec::Choice { variable, chosen, candidates, choosers, others_believe } => {
                let v = *variable as usize % self.values.len();
                let n = self.values[v];
                let chosen = *chosen as usize % n;
                let mut p = Map::new();
                p.insert("variable".into(), variable_name(v).into());
                p.insert("chosen".into(), value_name(v, chosen).into());
                if let Some(mask) = candidates {
                    // The chosen value and at least one other, when there is one.
                    let mut m = (*mask as usize | 1 << chosen) & ((1 << n) - 1);
                    if m.count_ones() < 2 && n > 1 {
                        m |= 1 << ((chosen + 1) % n);
                    }
                    let cs: Vec<String> = (0..n).filter(|d| m & (1 << d) != 0).map(|d| value_name(v, d)).collect();
                    p.insert("candidates".into(), cs.into());
                }
                let all = (1u8 << self.agents) - 1;
                let m = if choosers & all == 0 { 1 << (*choosers as usize % self.agents) } else { choosers & all };
                p.insert("choosers".into(), self.agents_in(m).into());
                if let Some(o) = others_believe {
                    p.insert("others_believe".into(), value_name(v, *o as usize % n).into());
                }
                json!({ "choice": p })
            }
        }
    }

    fn model(&self, m: &ModelSpec) -> Value {
        let worlds: Vec<WorldSpec> = if m.worlds.is_empty() {
            vec![WorldSpec { kb: 0xff, intent: None, classes: [0; MAX_AGENTS], ranks: [0; MAX_AGENTS] }]
        } else {
            m.worlds.iter().take(MAX_WORLDS).cloned().collect()
        };
        let name = |i: usize| format!("w{i}");
        let world_values: Vec<Value> = worlds
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let mut kb: Vec<Value> = (0..self.constraints)
                    .filter(|c| w.kb & (1 << c) != 0)
                    .map(|c| Value::from(constraint_name(c)))
                    .collect();
                if let Some((v, d)) = w.intent {
                    kb.push(self.assign_text(v, d).into());
                }
                json!({"name": name(i), "kb": kb})
            })
            .collect();
        let mut plausibility = Map::new();
        for a in 0..self.agents {
            let mut classes = Vec::new();
            for class in 0..2u8 {
                let mut levels = Vec::new();
                for rank in 0..3u8 {
                    let level: Vec<String> = (0..worlds.len())
                        .filter(|&i| worlds[i].classes[a] % 2 == class && worlds[i].ranks[a] % 3 == rank)
                        .map(name)
                        .collect();
                    if !level.is_empty() {
                        levels.push(level);
                    }
                }
                if !levels.is_empty() {
                    classes.push(levels);
                }
            }
            plausibility.insert(agent_name(a), json!(classes));
        }
        json!({
            "worlds": world_values,
            "plausibility": plausibility,
            "truth": name(m.truth as usize % worlds.len()),
        })
    }
}

impl CaseSpec {
    fn shape(&self) -> Shape {
        let mut values: Vec<usize> =
            self.variables.iter().take(MAX_VARIABLES).map(|&n| 1 + n as usize % MAX_VALUES).collect();
        if values.is_empty() {
            values.push(2);
        }
        let agents = 1 + self.agents as usize % MAX_AGENTS;
        // One time point per assignment, as in the paper's plan libraries, then the extras.
        let mut time_points = Vec::new();
        for (v, &n) in values.iter().enumerate() {
            for d in 0..n {
                let k = time_points.len();
                let owner = self.owners.get(k).map_or(k, |&o| o as usize) % agents;
                time_points.push(TimePointOut { owner, guard: vec![(v, d)] });
            }
        }
        for t in self.time_points.iter().take(MAX_EXTRA_TIME_POINTS) {
            let v = t.variable as usize % values.len();
            let first = (v, t.value as usize % values[v]);
            let guard = match t.guard % 4 {
                0 => vec![],
                1 if values.len() > 1 => {
                    let w = (v + 1) % values.len();
                    vec![first, (w, (t.guard / 4) as usize % values[w])]
                }
                _ => vec![first],
            };
            time_points.push(TimePointOut { owner: t.owner as usize % agents, guard });
        }
        Shape { agents, values, time_points, constraints: self.constraints.len().min(MAX_CONSTRAINTS) }
    }

    /// The number of agents of the case written.
    pub fn agent_count(&self) -> usize {
        self.shape().agents
    }

    /// The team: EPike agents, with a Pike agent where the `pike` mask says so.
    pub fn team(&self) -> Vec<AgentKind> {
        (0..self.agent_count())
            .map(|i| if self.pike & (1 << i) != 0 { AgentKind::Pike } else { AgentKind::Epike })
            .collect()
    }

    /// The run's options: a tiny iteration budget and step cap, the seed from the input.
    pub fn run_options(&self) -> RunOptions {
        RunOptions {
            iterations: 1 + u32::from(self.iterations) % MAX_SIM_ITERATIONS,
            seed: self.seed,
            max_steps: 1 + u32::from(self.max_steps) % MAX_SIM_STEPS,
            keep_tree: KeptTrees::None,
            patience: None,
        }
    }

    /// The case file, as JSON text.
    pub fn to_json(&self) -> String {
        let s = self.shape();
        let mut agents = Map::new();
        for a in 0..s.agents {
            agents.insert(agent_name(a), format!("agent {a}").into());
        }
        let mut variables = Map::new();
        for (v, &n) in s.values.iter().enumerate() {
            let mut values = Map::new();
            for d in 0..n {
                values.insert(value_name(v, d), format!("value {d} of {v}").into());
            }
            variables.insert(variable_name(v), json!({ "values": values }));
        }
        let mut time_points = Map::new();
        for (i, t) in s.time_points.iter().enumerate() {
            time_points.insert(
                time_point_name(i),
                json!({"owner": agent_name(t.owner), "guard": Shape::guard_text(&t.guard), "label": format!("step {i}")}),
            );
        }
        // Two distinct time points; the guard is both of theirs (which the
        // loader requires), or now and then `true`.
        let mut orderings = Vec::new();
        let n = s.time_points.len();
        {
            let conflict = |x: &TimePointOut, y: &TimePointOut| {
                x.guard.iter().any(|&(v, d)| y.guard.iter().any(|&(w, e)| v == w && d != e))
            };
            for &(a, b, g) in self.orderings.iter().take(MAX_ORDERINGS) {
                let a = a as usize % n;
                let others: Vec<usize> =
                    (0..n).filter(|&j| j != a && !conflict(&s.time_points[a], &s.time_points[j])).collect();
                if others.is_empty() {
                    continue;
                }
                let b = others[b as usize % others.len()];
                let mut guard = s.time_points[a].guard.clone();
                for &x in &s.time_points[b].guard {
                    if !guard.contains(&x) {
                        guard.push(x);
                    }
                }
                if g % 8 == 0 {
                    guard.clear();
                }
                orderings.push(json!({
                    "before": time_point_name(a),
                    "after": time_point_name(b),
                    "guard": Shape::guard_text(&guard),
                }));
            }
        }
        let mut constraints = Map::new();
        for (i, c) in self.constraints.iter().take(MAX_CONSTRAINTS).enumerate() {
            constraints.insert(constraint_name(i), json!({"constraint": s.expr(c, 0), "label": format!("rule {i}")}));
        }
        let mut doc = Map::new();
        doc.insert("name".into(), "fuzz case".into());
        doc.insert("family".into(), "fuzz".into());
        doc.insert("description".into(), json!(["A case written by the structure-aware fuzz target."]));
        doc.insert("agents".into(), agents.into());
        doc.insert("ego".into(), s.agent(self.ego).into());
        doc.insert("variables".into(), variables.into());
        doc.insert("time_points".into(), time_points.into());
        doc.insert("orderings".into(), orderings.into());
        doc.insert("constraints".into(), constraints.into());
        match &self.model {
            Some(m) => doc.insert("model".into(), s.model(m)),
            None => doc.insert(
                "beliefs".into(),
                self.beliefs
                    .iter()
                    .take(MAX_BELIEFS)
                    .filter(|b| s.constraints > 0 || matches!(b, BeliefSpec::Choice { .. }))
                    .map(|b| s.belief(b))
                    .collect::<Vec<_>>()
                    .into(),
            ),
        };
        let history: Vec<Value> = self
            .history
            .iter()
            .take(MAX_HISTORY)
            .map(|h| match h {
                HistorySpec::Execute(t) => json!({"execute": time_point_name(*t as usize % s.time_points.len())}),
                HistorySpec::Intent(a, e) => json!({"intent": {"agent": s.agent(*a), "constraint": s.expr(e, 0)}}),
                HistorySpec::Explain(a, f) => {
                    json!({"explain": {"agent": s.agent(*a), "formula": s.explainable(f, 0)}})
                }
            })
            .collect();
        if !history.is_empty() {
            doc.insert("history".into(), history.into());
        }
        let checks: Vec<Value> = self
            .checks
            .iter()
            .take(MAX_CHECKS)
            .map(|(f, expect)| json!({"formula": s.formula(f, 0), "expect": expect}))
            .collect();
        doc.insert("checks".into(), checks.into());
        Value::Object(doc).to_string()
    }
}
