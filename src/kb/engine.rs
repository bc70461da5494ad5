//! Which procedure answers the knowledge-base queries the cache cannot
//! (`docs/algorithm.md`, "The KB query engine"). Every engine gives the same
//! answers; they differ only in how often they call the SAT solver.

use crate::error::{Error, Result};

/// Most total assignments (decision values × time points) for which
/// [`Engine::Auto`] chooses the exact engine.
pub const EXACT_MAX_ASSIGNMENTS: u64 = 1 << 12;

/// How the reasoner answers a query it has not cached.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    /// Every query is one varisat call under the KB's activation literals
    /// (the engine of the first release; kept for comparison).
    Sat,
    /// varisat, but first the satisfying assignments (witnesses) and the
    /// unsatisfiable cores the solver has returned so far, checked with bit
    /// operations; syntactic entailment of members and executed time points.
    Witness,
    /// Truth tables as bitsets over every total assignment; no solver at all.
    /// Refused when there are more than [`EXACT_MAX_ASSIGNMENTS`] assignments.
    Exact,
    /// `Exact` when the assignments are few enough, `Witness` otherwise.
    #[default]
    Auto,
}

impl Engine {
    /// Every engine, in the order of their wire names.
    pub const ALL: [Engine; 4] = [Engine::Sat, Engine::Witness, Engine::Exact, Engine::Auto];

    /// The engine's name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Sat => "sat",
            Engine::Witness => "witness",
            Engine::Exact => "exact",
            Engine::Auto => "auto",
        }
    }

    /// A short description for people.
    pub fn label(self) -> &'static str {
        match self {
            Engine::Sat => "one SAT call per uncached query",
            Engine::Witness => "SAT with witnesses, cores and syntactic shortcuts",
            Engine::Exact => "truth tables over all assignments",
            Engine::Auto => "exact when small, witness otherwise",
        }
    }

    /// The engine with this name.
    pub fn from_name(name: &str) -> Result<Engine> {
        Engine::ALL
            .into_iter()
            .find(|e| e.name() == name)
            .ok_or_else(|| Error::invalid("engine", Engine::unknown(name)))
    }

    /// The message for a name that is no engine: it lists the engines.
    pub fn unknown(name: &str) -> String {
        let names: Vec<&str> = Engine::ALL.iter().map(|e| e.name()).collect();
        format!("unknown engine {name:?}; the engines are {}", names.join(", "))
    }
}

impl std::fmt::Display for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
