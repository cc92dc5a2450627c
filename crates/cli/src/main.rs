//! `sslplan`: the command-line program. Thin: parsing, printing, wiring; the work is in the
//! library crates.

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod bench;
mod bench_plan;
mod closed;
mod evaluate;
mod output;
mod rate;
mod run;
mod serve;
mod traj;
mod view;

/// sslplan: time-optimal trajectories, path planning, evaluation and pass rating for the
/// RoboCup Small Size League.
#[derive(Parser)]
#[command(name = "sslplan", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Generate trajectories: JSON lines in on stdin, JSON lines out on stdout.
    Traj(traj::Args),
    /// Benchmarks (`sslplan bench traj`, `sslplan bench plan`).
    Bench(bench::Args),
    /// The built-in simulator (`sslplan sim serve`: a network peer speaking the league's
    /// protocols).
    Sim(serve::SimArgs),
    /// The AI: vision and referee in, robot commands out, 100 Hz control loop.
    Run(run::Args),
    /// The paper's evaluation on the built-in simulator: `random` (1000 crowded
    /// constellations), `wall`, `rows` (16 vs 16) or a scenario file.
    Evaluate(evaluate::Args),
    /// Rate pass targets of a situation (JSON), write ratings (JSON) and heatmaps (PNG).
    Rate(rate::Args),
    /// Replay an `evaluate --trace` file in the browser (the live field view).
    View(view::Args),
}

/// Runs the command; an error is printed as one clear message (with its causes), never as a
/// backtrace, and the exit status is 1. When the reader of standard output went away (a
/// closed pipe, `sslplan ... | head`), the program ends quietly with status 141.
fn main() -> ExitCode {
    match dispatch(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if output::is_stdout_closed(&e) => ExitCode::from(output::EXIT_STDOUT_CLOSED),
        Err(e) => {
            output::note!("sslplan: error: {}", error_message(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes joined by `: `, leaving out a cause whose text the message
/// already carries (library errors often embed their source in their own message).
fn error_message(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let text = cause.to_string();
        if !msg.contains(&text) {
            msg.push_str(": ");
            msg.push_str(&text);
        }
    }
    msg
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Traj(a) => traj::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Sim(a) => serve::run(a),
        Command::Run(a) => run::run(a),
        Command::Evaluate(a) => evaluate::run(a),
        Command::Rate(a) => rate::run(a),
        Command::View(a) => view::run(a),
    }
}
