//! The `epike` command-line tool: evaluate formulas on model files, apply
//! action files, print models as text, JSON or Graphviz DOT, and benchmark
//! the reasoner (`epike --help`; formats in `docs/formats.md`).
//!
//! This file owns what the library never touches: the arguments, standard
//! streams, the clock (only `bench` reads it) and the exit code.

mod cli;

use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let mut args = Vec::new();
    for a in std::env::args_os().skip(1) {
        match a.into_string() {
            Ok(s) => args.push(s),
            Err(bad) => {
                eprintln!("epike: an argument is not valid UTF-8: {}", bad.to_string_lossy());
                return ExitCode::from(cli::EXIT_BAD_INPUT);
            }
        }
    }
    let start = Instant::now();
    let now = move || start.elapsed();
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    let mut env = cli::Env { stdin: &mut input, now: &now };
    match cli::run(&args, &mut env) {
        Ok(outcome) => {
            let mut stdout = std::io::stdout().lock();
            // A closed pipe (`epike show … | head`) is not an error of ours.
            let _ = stdout.write_all(outcome.stdout.as_bytes()).and_then(|_| stdout.flush());
            ExitCode::from(outcome.code)
        }
        Err(failure) => {
            eprintln!("{}", failure.report());
            ExitCode::from(cli::EXIT_BAD_INPUT)
        }
    }
}
