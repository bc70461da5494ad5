//! The commands of the `epike` binary (not part of the library): `eval`,
//! `show`, `update`, `check`, `run`, `tree`, `bench`, `generate` and
//! `experiment`, with their help texts and exit codes (`docs/cli.md`).
//! Commands return their output as strings; `main.rs` prints them, owns the
//! clock and sets the exit code.

mod args;
mod bench;
mod check;
mod eval;
#[cfg(not(target_arch = "wasm32"))]
mod experiment;
mod generate;
mod run;
mod show;
mod source;
mod tree;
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
    /// Text for stderr (reports about some of many inputs; usually empty).
    pub stderr: String,
    /// The exit code.
    pub code: u8,
}

impl Outcome {
    fn ok(stdout: String) -> Outcome {
        Outcome { stdout, stderr: String::new(), code: EXIT_OK }
    }

    fn with_code(stdout: String, code: u8) -> Outcome {
        Outcome { stdout, stderr: String::new(), code }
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
    /// A monotonic clock (read by `bench` and by the `--timeout-ms` deadlines).
    pub now: &'a dyn Fn() -> Duration,
    /// This thread's CPU time, where the platform has a CPU clock (`bench`).
    pub cpu: &'a dyn Fn() -> Option<Duration>,
    /// A fresh nanosecond clock for the reasoner's solver timing (`bench`).
    pub solver_clock: &'a dyn Fn() -> epike::kb::Clock,
    /// The peak resident memory of the process, if the platform tells it (`bench`).
    pub peak_memory: &'a dyn Fn() -> Option<String>,
    /// The machine, for benchmark reports: processors and CPU model.
    pub machine: &'a dyn Fn() -> String,
}

const USAGE: &str = "\
epike — Epistemic Pike (Zhang & Williams, ICAPS 2023): nested beliefs about plans

Usage:
  epike show CASE|MODEL [--json | --dot]      a case (plan library, feasible subplans, initial model,
                                              perspectives) or a model, as text, JSON or Graphviz DOT
  epike check CASE... | --all                 run the cases' checks
  epike eval CASE|MODEL [FORMULA...]          truth of formulas at every world and at w* / the state
  epike run CASE [--team epike,pike] [--iterations N] [--seed S] [--max-steps K]
            [--timeout-ms T] [--json]         run a team on a case: the transcript and the outcome
  epike tree CASE --step K [--team ...] [--seed S] [--iterations N] [--max-nodes N]
            [--min-visits V] [--json | --dot] the search tree of decision K of a run
  epike update MODEL ACTION.json [--json | --dot]
                                              apply the actions of ACTION.json and print the new model
  epike bench [MODEL] [--only kb,decisions,sweep] [--cases IDS] [--iterations N,...]
            [--seeds N] [--sweep-seeds N] [--rounds N] [--trace FILE] [--json]
                                              time KB queries, decisions and a whole sweep
  epike generate random/v8-d3-o14-c8-diff3-s0 [-o FILE]
                                              the case file of a random sequential task
  epike experiment success|runtime [--quick] [--out DIR] [--threads N] [--fresh]
                                              the paper's experiments: CSV, SVG plots, tables
  epike --help | -h                           this text (and `epike COMMAND --help`)
  epike --version                             the version

CASE is a case file (domains/README.md), a registry id such as
breakfast/case1, looked up in domains/index.json under the current directory
(--index PATH for another registry), or a random task id such as
random/v8-d3-o14-c8-diff3-s0 (docs/generator.md), generated on the spot.
MODEL is a model file; `-` reads standard input. Formats and the formula
syntax: docs/formats.md; the commands: docs/cli.md; example files: domains/.

Exit codes: 0 ok; 1 a formula or check is false, an expectation failed, or a
run ended in failure or a hang; 2 bad input or usage (the error is on stderr,
naming the file and the JSON path or the character position).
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
        "check" => check::run(rest, env),
        "run" => run::run(rest, env),
        "tree" => tree::run(rest, env),
        "update" => update::run(rest, env),
        "bench" => bench::run(rest, env),
        "generate" => generate::run(rest, env),
        #[cfg(not(target_arch = "wasm32"))]
        "experiment" => experiment::run(rest, env),
        other => Err(Failure::Usage(
            format!("unknown command {other:?} (commands: show, check, eval, run, tree, update, bench, generate, experiment)"),
            "",
        )),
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
