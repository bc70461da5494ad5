//! The commands of the `epike` binary (not part of the library): `eval`,
//! `show`, `update` and `bench`, with their help texts and exit codes
//! (`docs/formats.md`, "Command line"). Commands return their output as a
//! string; `main.rs` prints it, owns the clock and sets the exit code.

mod args;
mod bench;
mod eval;
mod show;
mod update;

use epike::error::{Error, ErrorKind};
use epike::files::{load_model, load_model_file, LoadedModel, MAX_FILE_BYTES};
use std::io::Read;
use std::path::Path;
use std::time::Duration;

/// Exit code: everything held.
pub const EXIT_OK: u8 = 0;
/// Exit code: a formula is false at the designated worlds, or an expectation failed.
pub const EXIT_FALSE: u8 = 1;
/// Exit code: bad input or bad usage (the report is on stderr).
pub const EXIT_BAD_INPUT: u8 = 2;

/// What a command printed and how it ended.
pub struct Outcome {
    /// Text for stdout.
    pub stdout: String,
    /// The exit code.
    pub code: u8,
}

impl Outcome {
    fn ok(stdout: String) -> Outcome {
        Outcome { stdout, code: EXIT_OK }
    }
}

/// Why a command could not run (exit code 2).
pub enum Failure {
    /// Bad arguments: the message and the command whose help to point to.
    Usage(String, &'static str),
    /// Bad input: the library's error, with location.
    Input(Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Input(e)
    }
}

impl Failure {
    /// The text for stderr.
    pub fn report(&self) -> String {
        match self {
            Failure::Usage(m, "") => format!("epike: {m}\nRun `epike --help` for usage."),
            Failure::Usage(m, cmd) => format!("epike {cmd}: {m}\nRun `epike {cmd} --help` for usage."),
            Failure::Input(e) => format!("epike: {}", e.report()),
        }
    }
}

/// What the commands may use from the outside world.
pub struct Env<'a> {
    /// Standard input (for the file name `-`).
    pub stdin: &'a mut dyn Read,
    /// A monotonic clock (only `bench` reads it).
    pub now: &'a dyn Fn() -> Duration,
}

const USAGE: &str = "\
epike — Epistemic Pike (Zhang & Williams, ICAPS 2023): nested beliefs about plans

Usage:
  epike eval MODEL.json [FORMULA...]          truth of formulas at every world and at the state
  epike show MODEL.json [--json | --dot]      print a model as text, model-file JSON or Graphviz DOT
  epike update MODEL.json ACTION.json [--json | --dot]
                                              apply the actions of ACTION.json and print the new model
  epike bench [MODEL.json] [--rounds N] [--seed S]
                                              benchmark knowledge-base queries on a model
  epike --help | -h                           this text (and `epike COMMAND --help`)
  epike --version                             the version

A file name `-` reads standard input. File formats and the formula syntax:
docs/formats.md; example files: domains/models/.

Exit codes: 0 ok; 1 a formula is false at the designated worlds or an
expectation failed; 2 bad input or usage (the error is on stderr, naming the
file and the JSON path or the character position).
";

/// Run the command line `args` (without the program name).
pub fn run(args: &[String], env: &mut Env<'_>) -> Result<Outcome, Failure> {
    let Some((command, rest)) = args.split_first() else {
        return Ok(Outcome::ok(USAGE.to_string()));
    };
    match command.as_str() {
        "-h" | "--help" | "help" => Ok(Outcome::ok(USAGE.to_string())),
        "-V" | "--version" => Ok(Outcome::ok(format!("epike {}\n", env!("CARGO_PKG_VERSION")))),
        "eval" => eval::run(rest, env),
        "show" => show::run(rest, env),
        "update" => update::run(rest, env),
        "bench" => bench::run(rest, env),
        other => Err(Failure::Usage(format!("unknown command {other:?} (commands: eval, show, update, bench)"), "")),
    }
}

/// Read all of standard input as text, within the file-size limit.
fn read_stdin(stdin: &mut dyn Read) -> Result<String, Error> {
    let io = |m: String| Error { location: "<stdin>".into(), kind: ErrorKind::Io(m) };
    let mut bytes = Vec::new();
    stdin.take(MAX_FILE_BYTES as u64 + 1).read_to_end(&mut bytes).map_err(|e| io(format!("cannot read: {e}")))?;
    if bytes.len() > MAX_FILE_BYTES {
        return Err(Error::limit("<stdin>", format!("the input is larger than {MAX_FILE_BYTES} bytes")));
    }
    String::from_utf8(bytes).map_err(|_| Error::invalid("<stdin>", "not UTF-8 text"))
}

/// Load the model file `path` (`-` for standard input).
fn load(path: &str, env: &mut Env<'_>) -> Result<LoadedModel, Failure> {
    if path == "-" {
        let text = read_stdin(env.stdin)?;
        Ok(load_model(&text, "<stdin>")?)
    } else {
        Ok(load_model_file(Path::new(path))?)
    }
}

/// How to print a model.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Text,
    Json,
    Dot,
}

impl Format {
    fn from_args(a: &args::Args, command: &'static str) -> Result<Format, Failure> {
        match (a.flag("--json"), a.flag("--dot")) {
            (true, true) => Err(Failure::Usage("give --json or --dot, not both".into(), command)),
            (true, false) => Ok(Format::Json),
            (false, true) => Ok(Format::Dot),
            (false, false) => Ok(Format::Text),
        }
    }
}

fn usage(a: Result<args::Args, String>, command: &'static str) -> Result<args::Args, Failure> {
    a.map_err(|m| Failure::Usage(m, command))
}
