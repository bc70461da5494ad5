//! A model as a page shows it (`docs/formats.md`): the picture of a state
//! seen along a perspective, as data and as DOT; the file's formulas with
//! their truth; a formula typed by a person evaluated at every world and
//! read as a nested belief; the feasible subplans of one world's knowledge
//! base (paper, "Task Representation & Encoding"). Built natively; the
//! bindings only pass these values on.

use super::dot::{agent_colour, DotOptions};
use super::model_graph::{ModelGraph, NOTHING_HAPPENED_LEGEND};
use super::perspective::Perspective;
use super::MAX_DRAWN_WORLDS;
use crate::agents::{world_words, StateWords};
use crate::error::{Error, Result};
use crate::files::LoadedModel;
use crate::logic::{parse_formula_at, Language};
use crate::model::Truth;
use crate::plan::feasible_subplans;
use serde::Serialize;

/// Most feasible subplans listed for one world.
pub const MAX_LISTED_SUBPLANS: usize = 200;

/// A view of a model from a perspective: the picture as data and as DOT.
#[derive(Clone, Debug, Serialize)]
pub struct ModelView {
    /// The perspective chain (agent names), `[]` for the outside view.
    pub perspective: Vec<String>,
    /// The designated worlds of the view (bold in the picture).
    pub designated: Vec<usize>,
    /// The worlds the last agent of the chain cannot rule out; all for the outside view.
    pub considered: Vec<usize>,
    /// The true world, when the model is the real situation's (or shares its worlds).
    pub true_world: Option<usize>,
    /// The picture as data.
    pub graph: ModelGraph,
    /// People's words of each world's constraints, in the order of `graph`.
    pub words: Vec<Vec<String>>,
    /// The words of the constraints every world shares (plan-library ones
    /// aside), in the first world's order: pictures and lists fold them into
    /// one "In every world" list. Empty when there is one world or none shared.
    pub common: Vec<String>,
    /// The picture as Graphviz DOT, with its legend (for export).
    pub dot: String,
    /// The same without the legend, for the page (which draws its own).
    /// Both are empty, and the graph lists no arrows, when the model has more
    /// than [`MAX_DRAWN_WORLDS`] worlds; `no_picture` then says why.
    pub picture_dot: String,
    /// The page's picture with every shared constraint in every world's box
    /// (the page's toggle); `picture_dot` lists them once, in "In every world".
    /// The same as `picture_dot` when nothing is folded.
    pub picture_dot_unfolded: String,
    /// Why there is no picture, when there is none.
    pub no_picture: Option<String>,
    /// The legend's line for the dashed "nothing happened" worlds
    /// ([`NOTHING_HAPPENED_LEGEND`]), when the view has one; else `None`.
    pub nothing_happened_legend: Option<&'static str>,
}

/// An agent of a model, for the page.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ModelAgent {
    /// The agent's name in formulas (`R`).
    pub name: String,
    /// The agent's name for people (`Robot`); the same as `name` for model files.
    pub label: String,
    /// Its colour in pictures.
    pub colour: &'static str,
}

/// One of a model file's formulas, with its truth at the state.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct FormulaTruth {
    /// As written in the file.
    pub text: String,
    /// As the core prints it (`var=value` atoms, minimal parentheses).
    pub display: String,
    /// What it says, for people.
    pub description: Option<String>,
    /// Its expected truth, if given.
    pub expect: Option<bool>,
    /// True at every designated world.
    pub holds: bool,
}

/// A formula's truth at one world.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct WorldTruth {
    /// The world's index.
    pub index: usize,
    /// The world's name.
    pub name: String,
    /// Does the formula hold there?
    pub holds: bool,
}

/// A formula typed by a person, evaluated.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Evaluation {
    /// As typed.
    pub text: String,
    /// As the core prints it.
    pub display: String,
    /// What its truth at the view's designated worlds says about the state:
    /// `B[R] B[H] φ` for the perspective `["R", "H"]`.
    pub reading: String,
    /// The formula in plain English ("R believes that the drink is coffee").
    pub sentence: String,
    /// The reading in plain English.
    pub reading_sentence: String,
    /// The perspective.
    pub perspective: Vec<String>,
    /// The truth at every world.
    pub worlds: Vec<WorldTruth>,
    /// The worlds where it holds.
    pub matching: Vec<usize>,
    /// The designated worlds of the view.
    pub designated: Vec<usize>,
    /// True at every designated world of the view.
    pub holds: bool,
}

/// The feasible subplans of one world's knowledge base.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SubplanList {
    /// The world's index.
    pub world: usize,
    /// The world's name.
    pub name: String,
    /// The decision variables, for people.
    pub variables: Vec<String>,
    /// The feasible subplans (at most [`MAX_LISTED_SUBPLANS`]): one value name per variable.
    pub plans: Vec<Vec<String>>,
    /// How many there are in all.
    pub count: usize,
}

/// The picture of `m` along `chain`; `words` (a run's state) and the true world mark it.
pub fn model_view(
    m: &mut LoadedModel,
    chain: Vec<String>,
    words: Option<&StateWords>,
    true_world: Option<usize>,
) -> Result<ModelView> {
    let Perspective { state, considered, .. } = Perspective::along(&m.language, &m.state, &chain)?;
    let mut graph = ModelGraph::new(&m.language, &mut m.reasoner, &state);
    let said = world_words(&graph, words);
    name_worlds(&mut graph, &m.language, words);
    let common: Vec<String> = match graph.folds_common() {
        true => graph.worlds[0]
            .constraints
            .iter()
            .zip(&said[0])
            .filter(|(c, _)| !c.differs && c.kind != "encoding")
            .map(|(c, w)| match &c.name {
                Some(n) => format!("{n}: {w}"),
                None => w.clone(),
            })
            .collect(),
        false => vec![],
    };
    let worlds = graph.worlds.len();
    let no_picture = (worlds > MAX_DRAWN_WORLDS).then(|| {
        format!(
            "This model has {worlds} worlds: too many to draw (pictures have at most {MAX_DRAWN_WORLDS}). \
             Its worlds are listed below; a formula can still be checked on them."
        )
    });
    let (dot, picture_dot, picture_dot_unfolded) = if no_picture.is_some() {
        graph.edges = Vec::new();
        graph.junctions = Vec::new();
        (String::new(), String::new(), String::new())
    } else {
        let options = DotOptions { words: words.map(|_| said.as_slice()), true_world, legend: true, common: None };
        let page = DotOptions { legend: false, ..options };
        let unfolded = graph.to_dot_with(&page);
        // Folded in both kinds of picture: a run's state's (in words) and a model file's (formulas).
        let folded = if common.is_empty() {
            unfolded.clone()
        } else {
            graph.to_dot_with(&DotOptions { common: Some(&common), ..page })
        };
        (graph.to_dot_with(&options), folded, unfolded)
    };
    let graph_has_nothing_happened = graph.worlds.iter().any(|w| w.nothing_happened.is_some());
    Ok(ModelView {
        perspective: chain,
        designated: state.designated().to_vec(),
        considered,
        true_world,
        graph,
        words: said,
        common,
        dot,
        picture_dot,
        picture_dot_unfolded,
        no_picture,
        nothing_happened_legend: graph_has_nothing_happened.then_some(NOTHING_HAPPENED_LEGEND),
    })
}

/// Give each world its name for people ([`StateWords::world_label`]; when
/// two worlds would read alike, both keep their own names) and a "nothing
/// happened" world its line in people's words.
fn name_worlds(graph: &mut ModelGraph, language: &Language, words: Option<&StateWords>) {
    let plain;
    let words = match words {
        Some(w) => w,
        None => {
            plain = StateWords::plain(language);
            &plain
        }
    };
    let labels: Vec<String> = graph.worlds.iter().map(|w| words.world_label(language, &w.name, &w.executed)).collect();
    for w in graph.worlds.iter_mut().filter(|w| w.nothing_happened.is_some()) {
        w.nothing_happened = Some(words.nothing_happened(language, &w.not_happened));
    }
    let mut seen = std::collections::HashMap::new();
    for l in &labels {
        *seen.entry(l.as_str()).or_insert(0) += 1;
    }
    for (w, l) in graph.worlds.iter_mut().zip(&labels) {
        w.label = if seen[l.as_str()] == 1 { l.clone() } else { w.name.clone() };
    }
}

/// The agents of a model, with people's names from `words` when given.
pub fn model_agents(language: &Language, words: Option<&StateWords>) -> Vec<ModelAgent> {
    let names = language.agents().iter().enumerate();
    names
        .map(|(a, n)| ModelAgent {
            name: n.clone(),
            label: words.and_then(|w| w.agents.get(a)).cloned().unwrap_or_else(|| n.clone()),
            colour: agent_colour(a),
        })
        .collect()
}

/// The file's formulas with their truth at the designated worlds.
pub fn formula_truths(m: &mut LoadedModel) -> Vec<FormulaTruth> {
    let LoadedModel { language, reasoner, state, formulas, .. } = m;
    let mut truth = Truth::new(state.model());
    formulas
        .iter()
        .map(|f| {
            let ext = truth.extension(language, reasoner, &f.formula);
            FormulaTruth {
                text: f.text.clone(),
                display: f.formula.display(language).to_string(),
                description: f.description.clone(),
                expect: f.expect,
                holds: state.designated().iter().all(|&w| ext.contains(w)),
            }
        })
        .collect()
}

/// Evaluate `formula` (typed by a person) at every world of `m`, and at the
/// designated worlds of the view along `chain`.
pub fn evaluate(m: &mut LoadedModel, formula: &str, chain: Vec<String>) -> Result<Evaluation> {
    evaluate_in(m, formula, chain, None)
}

/// [`evaluate`], its sentences in `words` (a run's state) when given, else in the model's own names.
pub fn evaluate_in(
    m: &mut LoadedModel,
    formula: &str,
    chain: Vec<String>,
    words: Option<&StateWords>,
) -> Result<Evaluation> {
    let view = Perspective::along(&m.language, &m.state, &chain)?;
    let parsed = parse_formula_at(formula, &mut m.language, "formula")?;
    let model = m.state.model();
    let ext = Truth::new(model).extension(&m.language, &mut m.reasoner, &parsed);
    let worlds: Vec<WorldTruth> = (0..model.len())
        .map(|w| WorldTruth { index: w, name: model.name(w).to_string(), holds: ext.contains(w) })
        .collect();
    let reading = view.reading(&parsed);
    let plain;
    let said = match words {
        Some(w) => w,
        None => {
            plain = StateWords::plain(&m.language);
            &plain
        }
    };
    Ok(Evaluation {
        text: formula.to_string(),
        display: parsed.display(&m.language).to_string(),
        reading: reading.display(&m.language).to_string(),
        sentence: upper_first(&said.sentence(&m.language, &parsed)),
        reading_sentence: upper_first(&said.sentence(&m.language, &reading)),
        perspective: chain,
        matching: worlds.iter().filter(|w| w.holds).map(|w| w.index).collect(),
        designated: view.state.designated().to_vec(),
        holds: view.state.designated().iter().all(|&w| ext.contains(w)),
        worlds,
    })
}

fn upper_first(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().collect::<String>() + c.as_str())
}

/// The feasible subplans of world `w`'s knowledge base, in people's words when given.
pub fn world_subplans(m: &mut LoadedModel, w: usize, words: Option<&StateWords>) -> Result<SubplanList> {
    let n = m.state.model().len();
    if w >= n {
        return Err(Error::invalid("world", format!("no world {w} (the model has {n})")));
    }
    let kb = m.state.model().kb(w);
    let plans = feasible_subplans(&m.language, &mut m.reasoner, kb)?;
    let vars = m.language.vocabulary().variables();
    let variables =
        vars.iter().enumerate().map(|(i, v)| words.map_or(&*v.name, |x| x.variable(i, &v.name)).to_string());
    let name_of = |v: usize, d: u32| -> String {
        let said = words.and_then(|x| x.value(v, d as usize));
        said.or_else(|| vars.get(v).and_then(|x| x.values.get(d as usize)).map(String::as_str))
            .unwrap_or_default()
            .to_string()
    };
    Ok(SubplanList {
        world: w,
        name: m.state.model().name(w).to_string(),
        variables: variables.collect(),
        plans: plans
            .iter()
            .take(MAX_LISTED_SUBPLANS)
            .map(|p| p.iter().enumerate().map(|(v, &d)| name_of(v, d)).collect())
            .collect(),
        count: plans.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::load_model;

    const CASE1: &str = include_str!("../../domains/models/breakfast_case1.json");

    #[test]
    fn model_view_of_case1_from_the_robot_thinks_human_view() {
        let mut m = load_model(CASE1, "breakfast_case1.json").unwrap();
        let outside = model_view(&mut m, vec![], None, None).unwrap();
        assert_eq!(outside.designated, [0]);
        assert_eq!(outside.considered, [0, 1]);
        assert!(outside.dot.contains("labelloc=b") && outside.picture_dot.contains("  label=\"\";"));
        assert!(outside.no_picture.is_none());
        let view = model_view(&mut m, vec!["R".into(), "H".into()], None, Some(0)).unwrap();
        assert_eq!(view.perspective, ["R", "H"]);
        assert_eq!(view.designated, [1], "the robot thinks the human believes the world without C1");
        assert!(model_view(&mut m, vec!["X".into()], None, None).is_err());
    }

    #[test]
    fn evaluate_reads_a_formula_as_the_nested_belief_and_lists_its_worlds() {
        let mut m = load_model(CASE1, "breakfast_case1.json").unwrap();
        let e = evaluate(&mut m, "in((mug & coffee) | (glass & juice))", vec!["R".into(), "H".into()]).unwrap();
        assert!(e.reading.starts_with("B[R] B[H]"), "{}", e.reading);
        assert_eq!(e.matching, [0]);
        assert!(!e.holds);
        assert_eq!(e.worlds.len(), 2);
        let bad = evaluate(&mut m, "in(", vec![]).unwrap_err();
        assert_eq!(bad.location, "formula");
        let formulas = formula_truths(&mut m);
        assert!(formulas.iter().all(|f| f.expect.is_none_or(|x| x == f.holds)), "the file's expectations hold");
        let agents = model_agents(&m.language, None);
        assert_eq!(agents[0].label, agents[0].name);
    }

    #[test]
    fn world_subplans_of_case1_are_the_two_breakfasts() {
        let mut m = load_model(CASE1, "breakfast_case1.json").unwrap();
        let s = world_subplans(&mut m, 0, None).unwrap();
        assert_eq!(s.count, 2);
        assert_eq!(s.plans.len(), 2);
        assert_eq!(s.variables.len(), s.plans[0].len());
        assert_eq!(world_subplans(&mut m, 9, None).unwrap_err().location, "world");
    }
}
