//! `epike eval CASE|MODEL [FORMULA…]`: the truth of each formula at every
//! world and at the state (all designated worlds; for a case, the true world
//! `w*`), with the file's expectations (a case's checks) checked.

use super::args::Args;
use super::source::{index_path, load_any, Loaded};
use super::{usage, Env, Failure, Outcome, EXIT_FALSE, EXIT_OK};
use epike::files::{LoadedModel, ModelFormula};
use epike::logic::parse_formula_at;
use epike::model::Truth;
use std::fmt::Write;

const HELP: &str = "\
epike eval — evaluate formulas on a case or a model file

Usage: epike eval CASE|MODEL [FORMULA...] [--index PATH]

Prints, for each formula, its truth at every world and at the state: true
when it holds at every designated world. For a model file the formulas are
the file's \"formulas\" when none are given; they may have \"expect\":
true/false, which is checked. For a case (a case file or a registry id such
as breakfast/case1) the state is the initial model pointed at the true world
w*, and the formulas are the case's checks when none are given.

Examples:
  epike eval domains/models/breakfast_case1.json 'B[R] B[H] sat(mug & juice)'
  epike eval breakfast/case1 'B[H] in(C1)' 'B[R] B[H] !in(C1)'

Exit codes: 0 every formula true at the state (or as expected); 1 a formula
false at the state, or an expectation failed; 2 bad input.
";

/// Run `epike eval` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &[], &["--index"]), "eval")?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let Some((path, texts)) = a.positional.split_first() else {
        return Err(Failure::Usage("eval needs a case or a model file".into(), "eval"));
    };
    let (mut m, title, state_name) = match load_any(path, env, &index_path(&a))? {
        Loaded::Model(m, name) => (*m, format!("model: {name}"), "the state"),
        Loaded::Case(case, file) => {
            let case = *case;
            let title = format!("case: {} ({file})", case.id);
            let formulas = case
                .checks
                .iter()
                .map(|c| ModelFormula {
                    text: c.text.clone(),
                    formula: c.formula.clone(),
                    expect: Some(c.expect),
                    description: c.why.clone(),
                })
                .collect();
            let m = LoadedModel {
                description: Some(case.name.clone()),
                language: case.language,
                reasoner: case.reasoner,
                state: case.initial,
                formulas,
            };
            (m, title, "w*")
        }
    };
    let formulas: Vec<ModelFormula> = if texts.is_empty() {
        m.formulas.clone()
    } else {
        let mut out = Vec::with_capacity(texts.len());
        for (i, t) in texts.iter().enumerate() {
            let formula = parse_formula_at(t, &mut m.language, &format!("formula argument {}", i + 1))?;
            out.push(ModelFormula { text: t.clone(), formula, expect: None, description: None });
        }
        out
    };

    let mut out = String::new();
    let model = m.state.model();
    let names: Vec<String> = (0..model.len())
        .map(|w| {
            if m.state.designated().contains(&w) {
                format!("{} (designated)", model.name(w))
            } else {
                model.name(w).to_string()
            }
        })
        .collect();
    let _ = writeln!(out, "{title}");
    if let Some(d) = &m.description {
        let _ = writeln!(out, "  {d}");
    }
    let _ = writeln!(out, "worlds: {}", names.join(", "));
    if formulas.is_empty() {
        let _ = writeln!(out, "\nno formulas: give some after the file, or list them in it (\"formulas\", \"checks\")");
        return Ok(Outcome::ok(out));
    }
    let designated: Vec<&str> = m.state.designated().iter().map(|&w| model.name(w)).collect();
    let mut truth = Truth::new(model);
    let (mut true_at_state, mut held, mut failed, mut false_unchecked) = (0, 0, 0, 0);
    for (i, f) in formulas.iter().enumerate() {
        let ext = truth.extension(&m.language, &mut m.reasoner, &f.formula);
        let at_state = m.state.designated().iter().all(|&w| ext.contains(w));
        let _ = writeln!(out, "\n[{}] {}", i + 1, f.text);
        if let Some(d) = &f.description {
            let _ = writeln!(out, "    {d}");
        }
        let worlds: Vec<String> = (0..model.len()).map(|w| format!("{} {}", model.name(w), ext.contains(w))).collect();
        let _ = writeln!(out, "    at worlds: {}", worlds.join(", "));
        let check = match f.expect {
            Some(e) if e == at_state => {
                held += 1;
                format!(" (expected {e}: ok)")
            }
            Some(e) => {
                failed += 1;
                format!(" (expected {e}: FAILED)")
            }
            None => {
                if !at_state {
                    false_unchecked += 1;
                }
                String::new()
            }
        };
        if at_state {
            true_at_state += 1;
        }
        let _ = writeln!(out, "    at {state_name} ({}): {at_state}{check}", designated.join(", "));
    }
    let ok = failed == 0 && false_unchecked == 0;
    let _ = writeln!(
        out,
        "\nresult: {} — {} formula{}, {true_at_state} true at the state; expectations: {held} held, {failed} failed",
        if ok { "ok" } else { "FAILED" },
        formulas.len(),
        if formulas.len() == 1 { "" } else { "s" },
    );
    Ok(Outcome::with_code(out, if ok { EXIT_OK } else { EXIT_FALSE }))
}
