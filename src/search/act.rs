//! The actions an agent can take, as small values the search can hash and
//! compare (paper, "Dynamic Model of Evolution" and "Online Execution
//! Problem": execution, intent announcement, explanation, question, noop).

use crate::error::Result;
use crate::logic::{AgentId, ConstraintId, Formula, Language, TimePointId};
use crate::plan::PlanLibrary;
use crate::update::{actions, ActionModel};

/// The kinds of action, in the order a decision node expands them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ActKind {
    /// Execute a time point.
    Execution,
    /// Wait.
    Noop,
    /// Explain a belief.
    Explanation,
    /// Ask a question.
    Question,
    /// Announce an intent.
    Intent,
}

impl ActKind {
    /// Every kind, in the order a decision node expands them.
    pub const ALL: [ActKind; 5] =
        [ActKind::Execution, ActKind::Noop, ActKind::Explanation, ActKind::Question, ActKind::Intent];

    /// Is it a communication (explanation, question, intent)?
    pub fn is_communication(self) -> bool {
        matches!(self, ActKind::Explanation | ActKind::Question | ActKind::Intent)
    }

    /// The kind's one name on the wire (`execution`, `noop`, `explanation`, `question`, `intent`).
    pub fn wire_name(self) -> &'static str {
        match self {
            ActKind::Execution => "execution",
            ActKind::Noop => "noop",
            ActKind::Explanation => "explanation",
            ActKind::Question => "question",
            ActKind::Intent => "intent",
        }
    }

    /// The kind for people, as a verb (`Do`, `Wait`, `Tell`, `Ask`, `Announce`).
    pub fn label(self) -> &'static str {
        match self {
            ActKind::Execution => "Do",
            ActKind::Noop => "Wait",
            ActKind::Explanation => "Tell",
            ActKind::Question => "Ask",
            ActKind::Intent => "Announce",
        }
    }
}

/// What an agent does.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Act {
    /// Execute time point `e` (its owner acts).
    Execute(TimePointId),
    /// Announce the intent `c`.
    Intent(ConstraintId),
    /// Explain `φ` (`φ ::= ¬φ | B_b φ | in(c)`).
    Explain(Formula),
    /// Ask agent `to` about `φ`.
    Ask {
        /// Who is asked.
        to: AgentId,
        /// What about.
        formula: Formula,
    },
    /// Answer a question about `φ` asked by someone: 0 yes, 1 no, 2 unsure.
    Answer {
        /// What the question was about.
        formula: Formula,
        /// The answer.
        answer: u8,
    },
    /// Wait.
    Noop,
}

impl Act {
    /// The kind of this action (an answer counts as an explanation).
    pub fn kind(&self) -> ActKind {
        match self {
            Act::Execute(_) => ActKind::Execution,
            Act::Intent(_) => ActKind::Intent,
            Act::Explain(_) | Act::Answer { .. } => ActKind::Explanation,
            Act::Ask { .. } => ActKind::Question,
            Act::Noop => ActKind::Noop,
        }
    }

    /// Is this a communication (explanation, question, intent)?
    pub fn is_communication(&self) -> bool {
        self.kind().is_communication()
    }

    /// The action model of `actor` taking this action.
    pub fn model(&self, actor: AgentId, language: &mut Language, library: &PlanLibrary) -> Result<ActionModel> {
        self.model_seen(actor, language, library, false)
    }

    /// [`Act::model`], with an execution seen by everyone when `public`
    /// (how Pike, assuming common knowledge, sees every action).
    pub fn model_seen(
        &self,
        actor: AgentId,
        language: &mut Language,
        library: &PlanLibrary,
        public: bool,
    ) -> Result<ActionModel> {
        match self {
            Act::Execute(e) if public => library.public_execution(language, *e),
            Act::Execute(e) => library.execution(language, *e),
            Act::Intent(c) => Ok(actions::intent_of(language, actor, *c)),
            Act::Explain(f) => actions::explanation(language, actor, f.clone()),
            Act::Ask { to, formula } => actions::question(language, actor, *to, formula.clone()),
            Act::Answer { formula, answer } => actions::answer(language, actor, formula, *answer as usize),
            Act::Noop => Ok(actions::noop(language, actor)),
        }
    }

    /// Short machine-readable text, e.g. `execute e_mug`, `explain in(C1)`.
    pub fn text(&self, language: &Language) -> String {
        match self {
            Act::Execute(e) => format!("execute {}", language.vocabulary().time_point(*e).name),
            Act::Intent(c) => format!("intent {}", language.constraint_text(*c)),
            Act::Explain(f) => format!("explain {}", f.display(language)),
            Act::Ask { to, formula } => format!("ask {} {}", language.agent_name(*to), formula.display(language)),
            Act::Answer { formula, answer } => {
                format!("answer {} {}", formula.display(language), ["yes", "no", "unsure"][(*answer as usize).min(2)])
            }
            Act::Noop => "noop".to_string(),
        }
    }
}

/// The multiplication factor on the utility of an action of this kind
/// (paper: 0.9 for explanations and questions, 0.85 for intents, 1 otherwise).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Penalties {
    /// Explanation penalty.
    pub explanation: f64,
    /// Question penalty.
    pub question: f64,
    /// Intent penalty.
    pub intent: f64,
}

impl Default for Penalties {
    fn default() -> Self {
        Penalties { explanation: 0.9, question: 0.9, intent: 0.85 }
    }
}

impl Penalties {
    /// The penalty of an action kind.
    pub fn of(&self, kind: ActKind) -> f64 {
        match kind {
            ActKind::Explanation => self.explanation,
            ActKind::Question => self.question,
            ActKind::Intent => self.intent,
            ActKind::Execution | ActKind::Noop => 1.0,
        }
    }
}
