//! `epike update MODEL.json ACTION.json [--json | --dot]`: apply the actions
//! of an action file in order (the action-priority update) and print the
//! resulting model.

use super::args::Args;
use super::show::render;
use super::{load, read_stdin, usage, Env, Failure, Format, Outcome};
use epike::files::{apply_actions, load_actions, load_actions_file};
use std::path::Path;

const HELP: &str = "\
epike update — apply actions to a model

Usage: epike update MODEL.json ACTION.json [--json | --dot]

Applies the action (or the array of actions) of ACTION.json in order and
prints the resulting model: as text (default), as model-file JSON (--json;
pipe it back with `epike eval - ...`), or as Graphviz DOT (--dot). The JSON
keeps the model's formulas without their expectations, which were about the
model before the update.

Example:
  epike update domains/models/breakfast_case1.json domains/models/explain_c1.json --json \\
    | epike eval - 'B[H] in(C1)'

Exit codes: 0 ok; 2 bad input, or an action that is not applicable (no
designated event's precondition holds at a designated world).
";

/// Run `epike update` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &["--json", "--dot"], &[]), "update")?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let format = Format::from_args(&a, "update")?;
    let [model_path, action_path] = a.positional.as_slice() else {
        return Err(Failure::Usage("update needs a model file and an action file".into(), "update"));
    };
    if model_path == "-" && action_path == "-" {
        return Err(Failure::Usage("only one of the files can be standard input".into(), "update"));
    }
    let mut m = load(model_path, env)?;
    let (actions, action_file) = if action_path == "-" {
        let text = read_stdin(env.stdin)?;
        (load_actions(&text, "<stdin>", &mut m.language)?, "<stdin>".to_string())
    } else {
        (load_actions_file(Path::new(action_path), &mut m.language)?, action_path.clone())
    };
    m.state = apply_actions(&m.state, &m.language, &mut m.reasoner, &actions).map_err(|mut e| {
        e.location = format!("{action_file}: {}", e.location);
        e
    })?;
    let summaries: Vec<&str> = actions.iter().map(|a| a.summary.as_str()).collect();
    let after = format!("After: {}.", summaries.join("; then "));
    m.description = Some(match m.description.take() {
        Some(d) => format!("{d} {after}"),
        None => after,
    });
    for f in &mut m.formulas {
        f.expect = None;
    }
    let mut out = String::new();
    if format == Format::Text {
        for a in &actions {
            out.push_str(&format!("applied: {}\n", a.summary));
        }
        out.push('\n');
    }
    out.push_str(&render(&mut m, format));
    Ok(Outcome::ok(out))
}
