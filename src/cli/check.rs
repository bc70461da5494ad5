//! `epike check CASE... | --all`: run each case's checks (formulas with their
//! expected truth at `(M, w*)`), one line per check.

use super::args::Args;
use super::source::{index_path, load_case_arg, registry_ids};
use super::{usage, Env, Failure, Outcome, EXIT_BAD_INPUT, EXIT_FALSE, EXIT_OK};
use serde_json::{json, Value};
use std::fmt::Write;

const HELP: &str = "\
epike check — run the checks of cases

Usage: epike check CASE... [--json] [--index PATH]
       epike check --all [--json] [--index PATH]

Loads each case (a case file, or a registry id such as breakfast/case1) and
evaluates its \"checks\" at the initial state (M, w*): one line per check,
`ok` or `FAILED` with the formula, its expected and actual truth, and the
case's reason for it. --all checks every case of the registry
(domains/index.json, or --index PATH). A case that does not load is reported
on stderr and the others are still checked. --json prints the results as
JSON instead.

Example:
  epike check domains/breakfast/*.json

Exit codes: 0 every check held; 1 a check failed; 2 bad input (a case did
not load).
";

/// Run `epike check` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &["--all", "--json"], &["--index"]), "check")?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let index = index_path(&a);
    let cases: Vec<String> = match (a.flag("--all"), a.positional.is_empty()) {
        (true, true) => registry_ids(&index)?,
        (true, false) => return Err(Failure::Usage("give cases or --all, not both".into(), "check")),
        (false, true) => return Err(Failure::Usage("check needs a case (or --all)".into(), "check")),
        (false, false) => a.positional.clone(),
    };
    let mut out = String::new();
    let mut err = String::new();
    let mut results = Vec::new();
    let (mut total, mut failed, mut unloaded) = (0, 0, 0);
    for arg in &cases {
        let (mut case, file) = match load_case_arg(arg, env, &index) {
            Ok(c) => c,
            Err(f) => {
                unloaded += 1;
                let _ = writeln!(err, "{}", f.report());
                let _ = writeln!(out, "{arg}: did not load (see stderr)\n");
                results.push(json!({"case": arg, "loaded": false, "error": f.report()}));
                continue;
            }
        };
        let checks = case.run_checks();
        let _ = writeln!(out, "{} ({file}): {} checks", case.id, checks.len());
        let mut entries: Vec<Value> = Vec::new();
        for (r, c) in checks.iter().zip(&case.checks) {
            total += 1;
            let ok = r.actual == r.expect;
            if !ok {
                failed += 1;
            }
            let why = c.why.as_deref().map_or(String::new(), |w| format!("  — {w}"));
            if ok {
                let _ = writeln!(out, "  ok      {}{why}", r.formula);
            } else {
                let _ = writeln!(out, "  FAILED  {}: expected {}, but it is {}{why}", r.formula, r.expect, r.actual);
            }
            entries.push(json!({"formula": r.formula, "expect": r.expect, "actual": r.actual, "ok": ok, "why": c.why}));
        }
        out.push('\n');
        results.push(json!({"case": case.id, "file": file, "loaded": true, "checks": entries}));
    }
    let code = if unloaded > 0 {
        EXIT_BAD_INPUT
    } else if failed > 0 {
        EXIT_FALSE
    } else {
        EXIT_OK
    };
    let plural = |n: usize, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
    let _ = writeln!(
        out,
        "result: {} — {}, {}, {failed} failed{}",
        if code == EXIT_OK { "ok" } else { "FAILED" },
        plural(cases.len() - unloaded, "case"),
        plural(total, "check"),
        if unloaded > 0 { format!("; {} did not load", plural(unloaded, "case")) } else { String::new() },
    );
    if a.flag("--json") {
        let doc =
            json!({"ok": code == EXIT_OK, "checks": total, "failed": failed, "unloaded": unloaded, "cases": results});
        out = serde_json::to_string_pretty(&doc).unwrap_or_default();
        out.push('\n');
    }
    Ok(Outcome { stdout: out, stderr: err, code })
}
