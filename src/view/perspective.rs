//! A perspective: a chain of agents, "R thinks H thinks …" (paper,
//! "Background": nested beliefs `B_R B_H φ`). Starting from a state's
//! designated worlds, each agent `a` of the chain in turn replaces them by
//! `min_a(cc_a(W_d))` ([`State::perspective`]); the truth of `φ` at the
//! designated worlds of the view is the truth of `B[R] B[H] φ` at the state.

use crate::error::{Error, Result};
use crate::logic::{AgentId, Formula, Language};
use crate::model::State;

/// A state seen along a perspective chain.
#[derive(Clone, Debug)]
pub struct Perspective {
    /// The chain's agents, outermost first.
    pub agents: Vec<AgentId>,
    /// The state with the view's designated worlds.
    pub state: State,
    /// The worlds the chain's last agent cannot rule out (`cc_a` of the
    /// previous view's designated worlds); every world for the outside view.
    pub considered: Vec<usize>,
}

impl Perspective {
    /// `state` seen along `chain` (agent names in formulas; `[]`: the outside
    /// view). An unknown name is an error naming its place in the chain.
    pub fn along(language: &Language, state: &State, chain: &[String]) -> Result<Perspective> {
        let mut state = state.clone();
        let mut considered: Vec<usize> = (0..state.model().len()).collect();
        let mut agents = Vec::with_capacity(chain.len());
        for (i, name) in chain.iter().enumerate() {
            let Some(a) = language.agent(name) else {
                return Err(Error::invalid(
                    format!("perspective[{i}]"),
                    format!("unknown agent {name:?} (agents: {})", language.agents().join(", ")),
                ));
            };
            considered = state.local(a).designated().to_vec();
            state = state.perspective(a);
            agents.push(a);
        }
        Ok(Perspective { agents, state, considered })
    }

    /// What the truth of `phi` at the view's designated worlds says about the
    /// state: `B[R] B[H] phi` for the chain `R, H`.
    pub fn reading(&self, phi: &Formula) -> Formula {
        self.agents.iter().rev().fold(phi.clone(), |f, &a| f.believed_by(a))
    }
}

/// A chain without repeats (`R R H` is `R H`: an agent believes what it
/// believes it believes).
pub fn chain_without_repeats(chain: &[String]) -> Vec<String> {
    let mut out = chain.to_vec();
    out.dedup();
    out
}

/// A chain of people's names in words: "Robot thinks Human thinks" (`""` for the outside view).
pub fn chain_words<S: AsRef<str>>(labels: &[S]) -> String {
    labels.iter().map(|l| format!("{} thinks", l.as_ref())).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::load_model;
    use crate::logic::parse_formula;

    const CASE1: &str = include_str!("../../domains/models/breakfast_case1.json");

    #[test]
    fn perspective_robot_thinks_human_thinks_reads_as_nested_belief() {
        let mut m = load_model(CASE1, "breakfast_case1.json").unwrap();
        let chain = vec!["R".to_string(), "H".to_string()];
        let p = Perspective::along(&m.language, &m.state, &chain).unwrap();
        assert_eq!(p.agents.len(), 2);
        let phi = parse_formula("in((mug & coffee) | (glass & juice))", &mut m.language).unwrap();
        let reading = p.reading(&phi);
        // The view's designated worlds satisfy phi exactly when the state satisfies B[R] B[H] phi.
        let at_view = p.state.satisfies(&m.language, &mut m.reasoner, &phi);
        let nested = m.state.satisfies(&m.language, &mut m.reasoner, &reading);
        assert_eq!(at_view, nested);
        assert_eq!(reading.display(&m.language).to_string().matches("B[").count(), 2);
    }

    #[test]
    fn perspective_outside_view_considers_every_world_and_unknown_agents_are_errors() {
        let m = load_model(CASE1, "breakfast_case1.json").unwrap();
        let p = Perspective::along(&m.language, &m.state, &[]).unwrap();
        assert_eq!(p.considered, (0..m.state.model().len()).collect::<Vec<_>>());
        assert_eq!(p.state.designated(), m.state.designated());
        let e = Perspective::along(&m.language, &m.state, &["R".into(), "Q".into()]).unwrap_err();
        assert_eq!(e.location, "perspective[1]");
        assert!(e.to_string().contains("unknown agent \"Q\""), "{e}");
    }

    #[test]
    fn chain_words_say_who_thinks_and_repeats_go() {
        assert_eq!(chain_words(&["Robot", "Human"]), "Robot thinks Human thinks");
        assert_eq!(chain_words::<&str>(&[]), "");
        let c = chain_without_repeats(&["R".into(), "R".into(), "H".into()]);
        assert_eq!(c, ["R", "H"]);
    }
}
