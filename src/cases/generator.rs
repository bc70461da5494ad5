//! Random sequential tasks (paper, "Experiment Results": "randomly generated
//! sequential tasks" that vary in the number of variables `V`, ordering
//! constraints `O`, constraints `C` and the constraints the agents differ on,
//! `Diff`; `docs/algorithm.md`, "Cases"). The procedure is documented in `docs/generator.md`.
//!
//! A [`RandomTask`] names the parameters and a seed; [`RandomTask::generate`]
//! writes a case file (JSON text in the format of `domains/README.md`, family
//! `random`), so any random case can be saved, shown and replayed. The same
//! parameters and seed always give the same text, natively and in wasm: every
//! draw is a `u32` range from one `StdRng` seeded with the seed.

use super::case::Case;
use super::case_file::load_case;
use crate::error::{Error, Result};
use crate::files::json::{compact, Layout, Member, Named};
use crate::kb::Reasoner;
use crate::logic::{parse_constraint, ConstraintId, ConstraintKind, Language, Vocabulary};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

/// Fewest decision variables (steps) of a random task.
pub const MIN_RANDOM_VARIABLES: u32 = 2;
/// Most decision variables (steps) of a random task.
pub const MAX_RANDOM_VARIABLES: u32 = 30;
/// Fewest values (options) per step.
pub const MIN_RANDOM_DOMAIN: u32 = 2;
/// Most values (options) per step.
pub const MAX_RANDOM_DOMAIN: u32 = 4;
/// Most constraints of a random task.
pub const MAX_RANDOM_CONSTRAINTS: u32 = 32;
/// Most constraints the agents may differ on (the paper uses 0–3).
pub const MAX_RANDOM_DIFF: u32 = 6;
/// Draws tried for one constraint before the generator gives up.
pub const CONSTRAINT_TRIES: u32 = 1000;

/// Which agent knows the truth about each private constraint of a random task.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Knower {
    /// A fair coin per private constraint: the robot or the human (the
    /// generator's first procedure; ids without a knower part mean this).
    #[default]
    Random,
    /// The ego (the robot, asked first) knows every private constraint.
    Ego,
    /// The other agent (the human) knows every private constraint.
    Other,
}

impl Knower {
    /// Every knower, the default first.
    pub const ALL: [Knower; 3] = [Knower::Random, Knower::Ego, Knower::Other];

    /// `random`, `ego` or `other`.
    pub fn name(self) -> &'static str {
        match self {
            Knower::Random => "random",
            Knower::Ego => "ego",
            Knower::Other => "other",
        }
    }

    /// Parse `random`, `ego` or `other`.
    pub fn parse(s: &str) -> Option<Knower> {
        Knower::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// The parameters of a random sequential task, and its seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct RandomTask {
    /// `V`: decision variables, one per step of the sequence.
    pub variables: u32,
    /// Values per variable (options per step).
    pub domain: u32,
    /// `O`: ordering constraints between time points of consecutive steps.
    pub orderings: u32,
    /// `C`: constraints over pairs of variables.
    pub constraints: u32,
    /// `Diff`: how many of the `C` constraints the agents differ on.
    pub diff: u32,
    /// The seed of the draws.
    pub seed: u64,
    /// Who knows the private constraints (default [`Knower::Random`]).
    #[serde(default)]
    pub knower: Knower,
}

impl Default for RandomTask {
    fn default() -> Self {
        RandomTask { variables: 3, domain: 2, orderings: 4, constraints: 3, diff: 1, seed: 0, knower: Knower::Random }
    }
}

/// The parts of a random task id after `random/`, in order: prefix and parameter name.
const ID_PARTS: [(&str, &str); 6] =
    [("v", "variables"), ("d", "domain"), ("o", "orderings"), ("c", "constraints"), ("diff", "diff"), ("s", "seed")];

/// The form of a random task id, for error messages.
const ID_FORM: &str = "random/v{V}-d{domain}-o{O}-c{C}-diff{Diff}[-k{ego|other}]-s{seed}";

/// The three shapes a random constraint over steps `i < j` can take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    /// `!(x_i=d & x_j=e)`.
    Forbid,
    /// `x_i=d -> x_j=e`.
    Require,
    /// `x_i=d | x_j=e`.
    Either,
}

/// One drawn constraint: its text and its label for people.
#[derive(Clone, Debug)]
struct Drawn {
    text: String,
    label: String,
}

/// A private constraint: who knows the truth about it, and whether it holds.
#[derive(Clone, Copy, Debug)]
struct Secret {
    index: usize,
    knower: usize,
    holds: bool,
}

const AGENTS: [&str; 2] = ["R", "H"];
const AGENT_WORDS: [&str; 2] = ["the robot", "the human"];
const VALUE_NAMES: [&str; MAX_RANDOM_DOMAIN as usize] = ["a", "b", "c", "d"];

#[derive(Serialize)]
struct VariableOut {
    label: String,
    values: Named<String>,
}

#[derive(Serialize)]
struct TimePointOut {
    owner: &'static str,
    guard: String,
    label: String,
}

#[derive(Serialize)]
struct OrderingOut {
    before: String,
    after: String,
    guard: String,
}

#[derive(Serialize)]
struct ConstraintOut<'a> {
    constraint: &'a str,
    label: &'a str,
}

#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum BeliefOut {
    Shared { constraint: String, holds: bool },
    Private { constraint: String, holds: bool, knowers: Vec<&'static str>, others_believe: &'static str },
}

#[derive(Serialize)]
struct CheckOut {
    formula: String,
    expect: bool,
    why: String,
}

fn variable(i: u32) -> String {
    format!("x{}", i + 1)
}

fn time_point(i: u32, d: u32) -> String {
    format!("x{}_{}", i + 1, VALUE_NAMES[d as usize])
}

fn assign(i: u32, d: u32) -> String {
    format!("x{}={}", i + 1, VALUE_NAMES[d as usize])
}

/// The owner of step `i` (0-based): the robot for odd steps as people count them, the human for even ones.
fn owner(i: u32) -> usize {
    (i % 2) as usize
}

/// `k` distinct indices below `n`, drawn by a partial Fisher–Yates shuffle, in increasing order.
fn choose(rng: &mut StdRng, n: u32, k: u32) -> Vec<u32> {
    let mut pool: Vec<u32> = (0..n).collect();
    for s in 0..k {
        let j = rng.random_range(s..n);
        pool.swap(s as usize, j as usize);
    }
    let mut out = pool[..k as usize].to_vec();
    out.sort_unstable();
    out
}

impl RandomTask {
    /// Check the parameters are in range, with an error naming the parameter.
    pub fn validate(&self) -> Result<()> {
        let range = |name: &str, value: u32, lo: u32, hi: u32| {
            if value < lo || value > hi {
                Err(Error::invalid(name, format!("must be between {lo} and {hi} (got {value})")))
            } else {
                Ok(())
            }
        };
        range("variables", self.variables, MIN_RANDOM_VARIABLES, MAX_RANDOM_VARIABLES)?;
        range("domain", self.domain, MIN_RANDOM_DOMAIN, MAX_RANDOM_DOMAIN)?;
        range("orderings", self.orderings, 0, self.max_orderings())?;
        range("constraints", self.constraints, 0, MAX_RANDOM_CONSTRAINTS)?;
        if self.diff > self.constraints.min(MAX_RANDOM_DIFF) {
            return Err(Error::invalid(
                "diff",
                format!(
                    "must be between 0 and {} (at most the number of constraints, {}, and at most {MAX_RANDOM_DIFF}; got {})",
                    self.constraints.min(MAX_RANDOM_DIFF),
                    self.constraints,
                    self.diff
                ),
            ));
        }
        Ok(())
    }

    /// Most ordering constraints these dimensions allow: one per pair of time points of consecutive steps.
    pub fn max_orderings(&self) -> u32 {
        self.variables.saturating_sub(1) * self.domain * self.domain
    }

    /// The case id, e.g. `random/v3-d2-o4-c3-diff1-s0`.
    /// A knower other than `random` is the part `k{ego|other}` before the seed:
    /// `random/v3-d2-o4-c3-diff1-kego-s0`.
    pub fn id(&self) -> String {
        let knower = match self.knower {
            Knower::Random => String::new(),
            k => format!("-k{}", k.name()),
        };
        format!(
            "random/v{}-d{}-o{}-c{}-diff{}{knower}-s{}",
            self.variables, self.domain, self.orderings, self.constraints, self.diff, self.seed
        )
    }

    /// Parse a case id of the form [`RandomTask::id`] writes, e.g.
    /// `random/v8-d3-o14-c8-diff3-s0`, and check the parameters are in range.
    ///
    /// The error's location is the id; its message names the bad part (such
    /// as `v99`), the parameter and the allowed range. Only the canonical
    /// spelling is accepted (no leading zeros or signs), so
    /// `RandomTask::from_id(&t.id()) == Ok(t)` and `from_id(id)?.id() == id`.
    pub fn from_id(id: &str) -> Result<RandomTask> {
        let bad = |message: String| Error::invalid(id, message);
        let Some(rest) = id.strip_prefix("random/") else {
            return Err(bad(format!("a random task id starts with \"random/\" (the form is {ID_FORM})")));
        };
        let mut parts: Vec<&str> = rest.split('-').collect();
        let mut knower = Knower::Random;
        if parts.len() == ID_PARTS.len() + 1 && parts[ID_PARTS.len() - 1].starts_with('k') {
            let part = parts.remove(ID_PARTS.len() - 1);
            knower = match part.strip_prefix('k').and_then(Knower::parse) {
                Some(Knower::Random) => {
                    return Err(bad(format!(
                        "{part:?}: knower random is the default and is written without a part (the form is {ID_FORM})"
                    )))
                }
                Some(k) => k,
                None => {
                    return Err(bad(format!(
                        "part {} is {part:?} but the knower must be kego or kother (the form is {ID_FORM})",
                        ID_PARTS.len()
                    )))
                }
            };
        }
        if parts.len() != ID_PARTS.len() {
            return Err(bad(format!(
                "a random task id has {} parts separated by '-' (7 with a knower), not {} (the form is {ID_FORM})",
                ID_PARTS.len(),
                parts.len()
            )));
        }
        let mut values = [0u64; 6];
        for (k, (&part, &(prefix, name))) in parts.iter().zip(ID_PARTS.iter()).enumerate() {
            let Some(digits) = part.strip_prefix(prefix) else {
                return Err(bad(format!(
                    "part {} is {part:?} but must be {prefix} followed by {name} (the form is {ID_FORM})",
                    k + 1
                )));
            };
            let canonical = !digits.is_empty()
                && digits.bytes().all(|b| b.is_ascii_digit())
                && (digits == "0" || !digits.starts_with('0'));
            let max = if k == 5 { u64::MAX } else { u64::from(u32::MAX) };
            match digits.parse::<u64>() {
                Ok(n) if canonical && n <= max => values[k] = n,
                _ => {
                    return Err(bad(format!(
                        "{part:?}: {name} must be a whole number from 0 to {max}, in digits without leading zeros, not {digits:?}"
                    )))
                }
            }
        }
        let narrow = |k: usize| values[k] as u32;
        let task = RandomTask {
            variables: narrow(0),
            domain: narrow(1),
            orderings: narrow(2),
            constraints: narrow(3),
            diff: narrow(4),
            seed: values[5],
            knower,
        };
        task.validate().map_err(|e| {
            let k = ID_PARTS.iter().position(|&(_, name)| name == e.location).unwrap_or(0);
            let message = match e.kind {
                crate::error::ErrorKind::Invalid(m) => m,
                other => Error { location: String::new(), kind: other }.to_string(),
            };
            bad(format!("{:?}: {} {message}", parts[k], ID_PARTS[k].1))
        })?;
        Ok(task)
    }

    /// The case's title, stating the parameters and the seed.
    pub fn name(&self) -> String {
        let knower = match self.knower {
            Knower::Random => String::new(),
            k => format!(", knower {}", k.name()),
        };
        format!(
            "Random task: V={}, domain {}, O={}, C={}, Diff={}{knower} (seed {})",
            self.variables, self.domain, self.orderings, self.constraints, self.diff, self.seed
        )
    }

    /// Generate the case file as JSON text (family `random`); same parameters, same text.
    pub fn generate(&self) -> Result<String> {
        self.validate()?;
        let mut rng = StdRng::seed_from_u64(self.seed);
        let n = self.domain;

        // The ordering constraints: O of the (V−1)·D² pairs (option d of step i, option e of step i+1).
        let orderings: Vec<(u32, u32, u32)> = choose(&mut rng, self.max_orderings(), self.orderings)
            .into_iter()
            .map(|k| (k / (n * n), k / n % n, k % n))
            .collect();

        // The constraints, each checked with the reasoner as it is drawn.
        let drawn = self.draw_constraints(&mut rng)?;

        // Diff of them are private: one agent knows whether it holds, the other believes the opposite.
        let secrets: Vec<Secret> = choose(&mut rng, self.constraints, self.diff)
            .into_iter()
            .map(|index| {
                // The coin is drawn whatever the knower, so the tasks of one seed
                // differ only in who knows (agent 0, the robot, is the ego).
                let coin = rng.random_range(0..2u32) as usize;
                let knower = match self.knower {
                    Knower::Random => coin,
                    Knower::Ego => 0,
                    Knower::Other => 1,
                };
                let holds = rng.random_range(0..2u32) == 0;
                Secret { index: index as usize, knower, holds }
            })
            .collect();

        Ok(self.write(&orderings, &drawn, &secrets))
    }

    /// Generate and load the case (its id is [`RandomTask::id`]).
    pub fn load(&self) -> Result<Case> {
        let text = self.generate()?;
        let id = self.id();
        load_case(&text, &id, &id)
    }

    /// Draw `C` constraints over pairs of steps. A draw is kept when it is new,
    /// not entailed by the ones kept so far (it rules out at least one
    /// subplan) and satisfiable together with them (all `C` together leave at
    /// least one feasible subplan, so no world of the initial model is
    /// inconsistent); otherwise it is drawn again, at most [`CONSTRAINT_TRIES`] times.
    fn draw_constraints(&self, rng: &mut StdRng) -> Result<Vec<Drawn>> {
        let (v, n) = (self.variables, self.domain);
        let mut voc = Vocabulary::new();
        for i in 0..v {
            let values: Vec<&str> = VALUE_NAMES[..n as usize].to_vec();
            voc.add_variable(&variable(i), &values)?;
        }
        let mut language = Language::new(voc, &AGENTS)?;
        let mut reasoner = Reasoner::new(&language);
        let mut kept: Vec<ConstraintId> = Vec::new();
        let mut out = Vec::new();
        for k in 0..self.constraints {
            let mut accepted = None;
            for _ in 0..CONSTRAINT_TRIES {
                let i = rng.random_range(0..v);
                let mut j = rng.random_range(0..v - 1);
                if j >= i {
                    j += 1;
                }
                let (i, j) = (i.min(j), i.max(j));
                let (d, e) = (rng.random_range(0..n), rng.random_range(0..n));
                let shape = [Shape::Forbid, Shape::Require, Shape::Either][rng.random_range(0..3u32) as usize];
                let drawn = describe(shape, i, d, j, e);
                let expr = parse_constraint(&drawn.text, language.vocabulary())
                    .map_err(|e| Error::parse(format!("constraints[{k}]"), e))?;
                let c = language.intern(&expr, ConstraintKind::Task)?;
                if kept.contains(&c) {
                    continue;
                }
                let before = reasoner.kb(kept.iter().copied());
                if reasoner.entails(&language, before, c) {
                    continue;
                }
                let after = reasoner.kb(kept.iter().copied().chain(std::iter::once(c)));
                if !reasoner.consistent(&language, after) {
                    continue;
                }
                accepted = Some((c, drawn));
                break;
            }
            let Some((c, drawn)) = accepted else {
                return Err(Error::invalid(
                    "constraints",
                    format!(
                        "could not draw constraint {} of {} (new, not redundant, jointly satisfiable) in {CONSTRAINT_TRIES} \
                         tries with {v} variables of {n} values: ask for fewer constraints or a larger task",
                        k + 1,
                        self.constraints
                    ),
                ));
            };
            kept.push(c);
            out.push(drawn);
        }
        Ok(out)
    }

    fn write(&self, orderings: &[(u32, u32, u32)], drawn: &[Drawn], secrets: &[Secret]) -> String {
        let (v, n) = (self.variables, self.domain);
        let secret = |k: usize| secrets.iter().find(|s| s.index == k);
        let cname = |k: usize| format!("C{}", k + 1);

        let mut description = vec![
            format!(
                "A randomly generated sequential task (seed {}): V={} steps with {} options each, O={} ordering \
                 constraints, C={} constraints, of which the agents differ on Diff={}.",
                self.seed, v, n, self.orderings, self.constraints, self.diff
            ),
            "The robot carries out steps 1, 3, 5, … and the human steps 2, 4, 6, …; carrying out a step means \
             choosing one of its options. An ordering constraint says that, if both options are chosen, one option \
             of a step is carried out before one option of the next step."
                .to_string(),
        ];
        if secrets.is_empty() {
            description.push("Every constraint holds and is common knowledge (the common-knowledge condition).".into());
        } else {
            let mut sentences: Vec<String> = secrets
                .iter()
                .map(|s| {
                    let (k, o) = (AGENT_WORDS[s.knower], AGENT_WORDS[1 - s.knower]);
                    if s.holds {
                        format!("{} holds, but only {k} knows it; {o} believes it does not.", cname(s.index))
                    } else {
                        format!("{} does not hold: {k} knows that, but {o} believes it does.", cname(s.index))
                    }
                })
                .collect();
            sentences.push("The other constraints hold and are common knowledge.".to_string());
            match self.knower {
                Knower::Random => {}
                Knower::Ego => {
                    sentences.push("The robot, the ego, knows every private constraint (knower ego).".into())
                }
                Knower::Other => {
                    sentences.push("The human, not the ego, knows every private constraint (knower other).".into())
                }
            }
            description.push(sentences.join(" "));
        }
        description.push(
            "Generated by the random task generator (docs/generator.md); there is no designed behaviour.".to_string(),
        );

        let mut doc = Layout::default();
        doc.field("$schema", compact("../case.schema.json"));
        doc.field("name", compact(&self.name()));
        doc.field("family", compact("random"));
        doc.expanded("description", false, description.iter().map(|p| Member::Item(compact(p))).collect());
        doc.field(
            "expected_behaviour",
            compact("No designed behaviour: EPike should succeed at least as often as Pike, and fail no more often."),
        );
        doc.field(
            "agents",
            compact(&Named(vec![("R".to_string(), "Robot".to_string()), ("H".into(), "Human".into())])),
        );
        doc.field("ego", compact("R"));
        let variables = (0..v)
            .map(|i| {
                let values = Named(
                    (0..n)
                        .map(|d| (VALUE_NAMES[d as usize].to_string(), format!("option {}", VALUE_NAMES[d as usize])))
                        .collect(),
                );
                Member::Keyed(variable(i), compact(&VariableOut { label: format!("step {}", i + 1), values }))
            })
            .collect();
        doc.expanded("variables", true, variables);
        let mut time_points = Vec::new();
        for i in 0..v {
            for d in 0..n {
                let tp = TimePointOut {
                    owner: AGENTS[owner(i)],
                    guard: assign(i, d),
                    label: format!("do step {} with option {}", i + 1, VALUE_NAMES[d as usize]),
                };
                time_points.push(Member::Keyed(time_point(i, d), compact(&tp)));
            }
        }
        doc.expanded("time_points", true, time_points);
        let orderings = orderings
            .iter()
            .map(|&(i, d, e)| {
                Member::Item(compact(&OrderingOut {
                    before: time_point(i, d),
                    after: time_point(i + 1, e),
                    guard: format!("{} & {}", assign(i, d), assign(i + 1, e)),
                }))
            })
            .collect();
        doc.expanded("orderings", false, orderings);
        let constraints = drawn
            .iter()
            .enumerate()
            .map(|(k, c)| Member::Keyed(cname(k), compact(&ConstraintOut { constraint: &c.text, label: &c.label })))
            .collect();
        doc.expanded("constraints", true, constraints);
        let beliefs = (0..drawn.len())
            .map(|k| {
                let b = match secret(k) {
                    None => BeliefOut::Shared { constraint: cname(k), holds: true },
                    Some(s) => BeliefOut::Private {
                        constraint: cname(k),
                        holds: s.holds,
                        knowers: vec![AGENTS[s.knower]],
                        others_believe: if s.holds { "absent" } else { "present" },
                    },
                };
                Member::Item(compact(&b))
            })
            .collect();
        doc.expanded("beliefs", false, beliefs);
        doc.expanded("checks", false, checks(drawn.len(), secrets).iter().map(|c| Member::Item(compact(c))).collect());
        doc.finish()
    }
}

fn checks(constraints: usize, secrets: &[Secret]) -> Vec<CheckOut> {
    let mut out = vec![
        CheckOut {
            formula: "!entailed(false) & !suc".into(),
            expect: true,
            why: "Nothing has happened yet: no failure, no success.".into(),
        },
        CheckOut {
            formula: "!B[R] entailed(false) & !B[H] entailed(false)".into(),
            expect: true,
            why: "Every world has a feasible subplan, so nobody believes the task has failed.".into(),
        },
    ];
    for k in 0..constraints {
        let c = format!("C{}", k + 1);
        out.push(match secrets.iter().find(|s| s.index == k) {
            None => CheckOut {
                formula: format!("B[R] in({c}) & B[H] in({c}) & B[R] B[H] in({c}) & B[H] B[R] in({c})"),
                expect: true,
                why: format!("{c} is common knowledge."),
            },
            Some(s) => {
                let (k_, o) = (AGENTS[s.knower], AGENTS[1 - s.knower]);
                let (yes, no) = if s.holds { ("", "!") } else { ("!", "") };
                CheckOut {
                    formula: format!("B[{k_}] {yes}in({c}) & B[{o}] {no}in({c}) & B[{k_}] B[{o}] {no}in({c})"),
                    expect: true,
                    why: format!(
                        "{} knows whether {c} holds; {} believes the opposite, and {} knows it.",
                        upper_first(AGENT_WORDS[s.knower]),
                        AGENT_WORDS[1 - s.knower],
                        AGENT_WORDS[s.knower]
                    ),
                }
            }
        });
    }
    out
}

fn describe(shape: Shape, i: u32, d: u32, j: u32, e: u32) -> Drawn {
    let (si, sj) = (i + 1, j + 1);
    let (od, oe) = (VALUE_NAMES[d as usize], VALUE_NAMES[e as usize]);
    match shape {
        Shape::Forbid => Drawn {
            text: format!("!({} & {})", assign(i, d), assign(j, e)),
            label: format!("Option {od} of step {si} does not go with option {oe} of step {sj}."),
        },
        Shape::Require => Drawn {
            text: format!("{} -> {}", assign(i, d), assign(j, e)),
            label: format!("If step {si} takes option {od}, step {sj} must take option {oe}."),
        },
        Shape::Either => Drawn {
            text: format!("{} | {}", assign(i, d), assign(j, e)),
            label: format!("Step {si} takes option {od}, or step {sj} takes option {oe}."),
        },
    }
}

fn upper_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
