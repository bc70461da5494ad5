//! `epike generate random/… [-o FILE]`: write the case file of a random
//! sequential task (`RandomTask::generate`, `docs/generator.md`) to standard
//! output or to a file.

use super::args::Args;
use super::{usage, Env, Failure, Outcome};
use epike::cases::{
    RandomTask, MAX_RANDOM_CONSTRAINTS, MAX_RANDOM_DIFF, MAX_RANDOM_DOMAIN, MAX_RANDOM_VARIABLES, MIN_RANDOM_DOMAIN,
    MIN_RANDOM_VARIABLES,
};
use epike::error::{Error, ErrorKind};

/// The help text, with the generator's current ranges.
fn help() -> String {
    format!(
        "\
epike generate — write the case file of a random sequential task

Usage: epike generate random/v{{V}}-d{{domain}}-o{{O}}-c{{C}}-diff{{Diff}}-s{{seed}} [-o FILE]

Generates the random task the id names (docs/generator.md) and writes its
case file (JSON, family \"random\") to standard output, or to FILE with
-o FILE (--output FILE; -o - is standard output). The same id always gives
the same text; every command that takes a CASE also takes the id itself, so
writing the file is only needed to keep or edit it.

Ranges: V {MIN_RANDOM_VARIABLES}–{MAX_RANDOM_VARIABLES}; domain {MIN_RANDOM_DOMAIN}–{MAX_RANDOM_DOMAIN}; \
O 0–(V−1)·domain²; C 0–{MAX_RANDOM_CONSTRAINTS};
Diff 0–min(C, {MAX_RANDOM_DIFF}); seed 0–2^64−1.

Example:
  epike generate random/v8-d3-o14-c8-diff3-s0 -o v8.json
  epike check v8.json

Exit codes: 0 ok; 2 bad usage, a bad id (the message names the part and its
range), constraints that cannot all be drawn, or a file that cannot be written.
"
    )
}

/// Run `epike generate` with the arguments after the command name.
pub fn run(args: &[String], _env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &[], &["-o", "--output"]), "generate")?;
    if a.help {
        return Ok(Outcome::ok(help()));
    }
    let u = |m: String| Failure::Usage(m, "generate");
    let id = match a.positional.as_slice() {
        [id] => id,
        [] => return Err(u("generate needs a random task id, e.g. random/v8-d3-o14-c8-diff3-s0".into())),
        more => return Err(u(format!("generate takes one random task id, not {}", more.len()))),
    };
    let output = match (a.value("-o"), a.value("--output")) {
        (Some(_), Some(_)) => return Err(u("give -o or --output, not both".into())),
        (o, p) => o.or(p),
    };
    let task = RandomTask::from_id(id)?;
    let text = task.generate().map_err(|e| Error { location: format!("{id}: {}", e.location), kind: e.kind })?;
    match output {
        None | Some("-") => Ok(Outcome::ok(text)),
        Some(path) => {
            std::fs::write(path, &text)
                .map_err(|e| Error { location: path.to_string(), kind: ErrorKind::Io(format!("cannot write: {e}")) })?;
            Ok(Outcome::ok(format!("{}: wrote {path} ({} bytes)\n", task.id(), text.len())))
        }
    }
}
