//! A model open for people to look at and ask about: a model file, or a
//! state of a run copied with its words (`docs/algorithm.md`, "The run
//! session"; model files: `docs/formats.md`). The page keeps these by
//! handle; what it is sent about one is assembled here.

use super::words::StateWords;
use crate::error::Result;
use crate::files::{load_model, LoadedModel};
use crate::view::{
    evaluate_in, formula_truths, model_agents, model_view, world_subplans, Evaluation, FormulaTruth, ModelAgent,
    ModelView, SubplanList,
};
use serde::Serialize;

/// An open model: a model file, or a copy of a run's state with its words and true world.
pub struct OpenModel {
    /// The model.
    pub model: LoadedModel,
    /// A run's state's words (absent for a model file).
    pub words: Option<StateWords>,
    /// The true world, when the state is the truth of a run.
    pub true_world: Option<usize>,
}

/// What a model is, as it is first shown: its description, agents,
/// formulas with their truth, and its picture from the outside.
#[derive(Serialize)]
pub struct ModelSummary {
    /// The description for people.
    pub description: Option<String>,
    /// The agents: name, label, colour.
    pub agents: Vec<ModelAgent>,
    /// The model file's formulas with their truth.
    pub formulas: Vec<FormulaTruth>,
    /// The picture from the outside (`[]`).
    pub view: ModelView,
}

impl OpenModel {
    /// A model file's text (`file` names it in errors).
    pub fn load(text: &str, file: &str) -> Result<OpenModel> {
        Ok(OpenModel { model: load_model(text, file)?, words: None, true_world: None })
    }

    /// The model as it is first shown.
    pub fn summary(&mut self) -> Result<ModelSummary> {
        let agents = model_agents(&self.model.language, self.words.as_ref());
        let formulas = formula_truths(&mut self.model);
        let view = self.view(Vec::new())?;
        Ok(ModelSummary { description: self.model.description.clone(), agents, formulas, view })
    }

    /// The picture from a perspective (a chain of agent names; `[]`: the outside).
    pub fn view(&mut self, chain: Vec<String>) -> Result<ModelView> {
        model_view(&mut self.model, chain, self.words.as_ref(), self.true_world)
    }

    /// A formula typed by a person, evaluated from a perspective (its sentences in the state's words).
    pub fn evaluate(&mut self, formula: &str, chain: Vec<String>) -> Result<Evaluation> {
        evaluate_in(&mut self.model, formula, chain, self.words.as_ref())
    }

    /// The feasible subplans of world `world`'s KB.
    pub fn subplans(&mut self, world: usize) -> Result<SubplanList> {
        world_subplans(&mut self.model, world, self.words.as_ref())
    }

    /// The model as a model file (`docs/formats.md`).
    pub fn file(&self) -> String {
        self.model.to_json()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE1: &str = include_str!("../../domains/models/breakfast_case1.json");

    #[test]
    fn a_model_file_opens_with_its_formulas_and_picture() {
        let mut m = OpenModel::load(CASE1, "m.json").unwrap();
        let s = m.summary().unwrap();
        assert!(!s.agents.is_empty() && !s.formulas.is_empty());
        assert!(s.formulas.iter().all(|f| Some(f.holds) == f.expect || f.expect.is_none()), "expectations hold");
        assert!(m.view(vec!["nobody".into()]).is_err(), "an unknown agent is an error");
        assert!(m.file().contains("worlds"));
        assert!(OpenModel::load("{", "m.json").err().is_some_and(|e| e.to_string().contains("m.json")));
    }
}
