//! `sslplan`: the command-line program. Thin: parsing, printing, wiring; the work is in the
//! library crates.

use anyhow::Result;
use clap::{Parser, Subcommand};

mod bench;
mod evaluate;
mod rate;
mod run;
mod serve;
mod traj;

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
    /// Benchmarks (`sslplan bench traj`).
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
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Traj(a) => traj::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Sim(a) => serve::run(a),
        Command::Run(a) => run::run(a),
        Command::Evaluate(a) => evaluate::run(a),
        Command::Rate(a) => rate::run(a),
    }
}
