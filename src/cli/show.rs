//! `epike show MODEL.json [--json | --dot]`: a model as text, as model-file
//! JSON, or as Graphviz DOT.

use super::args::Args;
use super::{load, usage, Env, Failure, Format, Outcome};
use epike::files::LoadedModel;
use epike::view::{model_text, ModelGraph};

const HELP: &str = "\
epike show — print a model file

Usage: epike show MODEL.json [--json | --dot]

  (default)  text: variables, constraints, worlds with their knowledge bases,
             and each agent's plausibility order
  --json     the model-file JSON (normalised; can be read back by every command)
  --dot      Graphviz DOT of the plausibility model (render with `dot -Tsvg`)

Exit codes: 0 ok; 2 bad input.
";

/// The model in the chosen format.
pub(super) fn render(m: &mut LoadedModel, format: Format) -> String {
    match format {
        Format::Json => m.to_json(),
        Format::Dot => ModelGraph::new(&m.language, &mut m.reasoner, &m.state).to_dot(),
        Format::Text => {
            let graph = ModelGraph::new(&m.language, &mut m.reasoner, &m.state);
            let mut out = String::new();
            if let Some(d) = &m.description {
                out.push_str(d);
                out.push('\n');
            }
            out.push_str(&model_text(&m.language, &graph));
            out
        }
    }
}

/// Run `epike show` with the arguments after the command name.
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let a = usage(Args::parse(args, &["--json", "--dot"], &[]), "show")?;
    if a.help {
        return Ok(Outcome::ok(HELP.to_string()));
    }
    let format = Format::from_args(&a, "show")?;
    let [path] = a.positional.as_slice() else {
        return Err(Failure::Usage("show needs exactly one model file".into(), "show"));
    };
    let mut m = load(path, env)?;
    Ok(Outcome::ok(render(&mut m, format)))
}
