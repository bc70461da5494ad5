//! The `epike` command-line tool: show cases and models, run their checks,
//! evaluate formulas, run teams of EPike and Pike agents on cases, export
//! search trees, apply action files, and benchmark (`epike --help`;
//! `docs/cli.md`, formats in `docs/formats.md`).
//!
//! This file owns what the library never touches: the arguments, standard
//! streams, the clock (`bench` and the `--timeout-ms` deadlines read it), the
//! process's memory figures and the exit code.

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
    let mut env = cli::Env { stdin: &mut input, now: &now, peak_memory: &peak_memory, machine: &machine };
    match cli::run(&args, &mut env) {
        Ok(outcome) => {
            if !outcome.stderr.is_empty() {
                eprint!("{}", outcome.stderr);
            }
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

/// The peak resident set size (`VmHWM` in `/proc/self/status`, Linux only).
fn peak_memory() -> Option<String> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.trim_start_matches("VmHWM:").trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(format!("{:.1} MiB", kib as f64 / 1024.0))
}

/// Processors and the CPU model (from `/proc/cpuinfo` on Linux).
fn machine() -> String {
    let cpus = std::thread::available_parallelism().map_or("? processors".to_string(), |n| format!("{n} processors"));
    let model = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|info| {
        info.lines()
            .find(|l| l.starts_with("model name"))
            .and_then(|l| l.split_once(':'))
            .map(|(_, m)| m.trim().to_string())
    });
    match model {
        Some(m) => format!("{cpus}, {m}"),
        None => cpus,
    }
}
