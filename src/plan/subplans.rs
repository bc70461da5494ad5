//! The feasible subplans of a knowledge base (paper, "Task Representation &
//! Encoding": a subplan is a full assignment `g` of `V`; it is feasible with
//! respect to the execution state iff `KB ∧ g` is consistent).

use crate::error::{Error, Result};
use crate::kb::{KbId, Reasoner};
use crate::logic::{Language, VarId};

/// Most subplans one enumeration returns.
pub const MAX_SUBPLANS: usize = 10_000;

/// Every full assignment `g` (value index per variable) with `KB ∧ g`
/// consistent, in lexicographic order; prefixes are pruned by the solver.
pub fn feasible_subplans(language: &Language, reasoner: &mut Reasoner, kb: KbId) -> Result<Vec<Vec<u32>>> {
    let mut out = Vec::new();
    let mut prefix = Vec::new();
    extend(language, reasoner, kb, &mut prefix, &mut out)?;
    Ok(out)
}

fn extend(
    language: &Language,
    reasoner: &mut Reasoner,
    kb: KbId,
    prefix: &mut Vec<(VarId, u32)>,
    out: &mut Vec<Vec<u32>>,
) -> Result<()> {
    if !reasoner.satisfiable_with(language, kb, prefix) {
        return Ok(());
    }
    let vars = language.vocabulary().variables();
    if prefix.len() == vars.len() {
        if out.len() >= MAX_SUBPLANS {
            return Err(Error::limit(
                "",
                format!("more than {MAX_SUBPLANS} feasible subplans (plan::MAX_SUBPLANS): too many to enumerate"),
            ));
        }
        out.push(prefix.iter().map(|&(_, d)| d).collect());
        return Ok(());
    }
    let v = VarId::new(prefix.len() as u32);
    for d in 0..vars[prefix.len()].values.len() as u32 {
        prefix.push((v, d));
        extend(language, reasoner, kb, prefix, out)?;
        prefix.pop();
    }
    Ok(())
}
