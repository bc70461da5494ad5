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
    let solver_clock = || -> epike::kb::Clock {
        let origin = Instant::now();
        Box::new(move || origin.elapsed().as_nanos() as u64)
    };
    let mut env = cli::Env {
        stdin: &mut input,
        now: &now,
        cpu: &thread_cpu_time,
        solver_clock: &solver_clock,
        peak_memory: &peak_memory,
        machine: &machine,
    };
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

/// This thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`, Unix only).
#[cfg(unix)]
fn thread_cpu_time() -> Option<std::time::Duration> {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec into the valid pointer it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    ok.then(|| std::time::Duration::new(t.tv_sec as u64, t.tv_nsec as u32))
}

/// No CPU clock here.
#[cfg(not(unix))]
fn thread_cpu_time() -> Option<std::time::Duration> {
    None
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
