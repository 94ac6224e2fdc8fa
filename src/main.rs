//! The `flexrobot` command line: the library's jobs for people who don't write Rust.
//!
//! Exit codes: 0 success, 2 bad input (a robot file that does not load, bad arguments), 1 other failure,
//! 130 (SIGINT, Ctrl-C) or 143 (SIGTERM) for `simulate`, `sweep`, `size`, `compare`, `paper` and `modes`
//! (its spin sweep) stopped by the signal, with no partial output file left behind (the library's `interrupt` module).
//! Each command lives in its own file in `cli/`; this file parses the command line and dispatches.

use clap::{Parser, Subcommand};
use cli::{
    check, codegen, compare, dynamics, equations, info, linearize, modes, paper, simulate, size,
    sweep,
};
use std::process::ExitCode;

mod cli;

/// Model, simulate and linearize robots with flexible links.
#[derive(Parser, Debug)]
#[command(name = "flexrobot", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bars and no "wrote FILE" notes (results and errors still print).
    #[arg(long, short, global = true)]
    quiet: bool,
}

/// The commands; each one's help is the doc comment of its options struct.
#[derive(Subcommand, Debug)]
enum Command {
    Check(check::CheckArgs),
    Info(info::InfoArgs),
    Simulate(simulate::SimulateArgs),
    Dynamics(dynamics::DynamicsArgs),
    Linearize(linearize::LinearizeArgs),
    Modes(modes::ModesArgs),
    Sweep(sweep::SweepArgs),
    Size(size::SizeArgs),
    Compare(compare::CompareArgs),
    Paper(paper::PaperArgs),
    Equations(equations::EquationsArgs),
    Codegen(codegen::CodegenArgs),
}

fn main() -> ExitCode {
    // A panic is a bug, never the user's fault: report it as a failure (exit 1), not Rust's 101.
    std::panic::catch_unwind(run).unwrap_or_else(|_| {
        eprintln!("error: internal error (a bug in flexrobot; please report it with the input that caused it)");
        ExitCode::from(1)
    })
}

fn run() -> ExitCode {
    let cli = match Cli::try_parse_from(cli::args::attach_negative_lists(std::env::args_os())) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    cli::common::set_quiet(cli.quiet);
    // The long commands poll the stop flag of SIGINT/SIGTERM; the others keep the default action (the
    // signal ends them at once, and they write their outputs only at the end, atomically).
    let polls = match &cli.command {
        Command::Simulate(_)
        | Command::Sweep(_)
        | Command::Size(_)
        | Command::Compare(_)
        | Command::Paper(_) => true,
        Command::Modes(a) => a.sweeps_spin(),
        _ => false,
    };
    if polls && let Err(f) = cli::common::stop_on_signals() {
        eprintln!("error: {}", f.message);
        return ExitCode::from(f.code);
    }
    let result = match &cli.command {
        Command::Check(a) => check::run(a),
        Command::Info(a) => info::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Dynamics(a) => dynamics::run(a),
        Command::Linearize(a) => linearize::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Size(a) => size::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Paper(a) => paper::run(a),
        Command::Equations(a) => equations::run(a),
        Command::Codegen(a) => codegen::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            let f = cli::common::after_stop(f);
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
