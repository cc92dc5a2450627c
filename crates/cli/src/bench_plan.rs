//! `sslplan bench plan`: planning calls of fixed workloads replayed through the team planner
//! on the built-in simulator (the path `evaluate` measures), every run once with the
//! baseline planner and once with the default one, back to back, so that the figures are
//! ratios measured on the same machine at the same moment.

use anyhow::{ensure, Result};
use serde::Serialize;
use sslplan_sim::bench::{replay, same_outcome, scenario_files, CallFigures};
use sslplan_sim::scenario::Scenario;
use sslplan_sim::RunResult;
use std::path::PathBuf;

/// Arguments of `sslplan bench plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Runs of the `random` workload (constellations 0, 1, ...).
    #[arg(long, default_value_t = 200)]
    random_runs: usize,
    /// Runs of the `rows` workload (16 vs 16, seeds 0, 1, ...).
    #[arg(long, default_value_t = 3)]
    rows_runs: usize,
    /// Directory of the hard-case scenario files (every `*.json` in it, one run each).
    #[arg(long, default_value = "scenarios")]
    scenarios: PathBuf,
    /// Worker threads for the runs (each run plans on one of them).
    #[arg(long, default_value_t = 2)]
    threads: usize,
}

/// One workload: both planners' figures, their ratio and whether they planned alike.
#[derive(Serialize)]
struct WorkloadReport {
    name: String,
    runs: usize,
    baseline: CallFigures,
    current: CallFigures,
    /// current / baseline of the average per call.
    ratio_avg: f64,
    /// current / baseline of the average run maximum.
    ratio_avg_run_max: f64,
    /// Runs whose robots drove the same paths bit for bit with both planners.
    same_paths: usize,
}

#[derive(Serialize)]
struct Report {
    /// `thread-cpu`: time on a core of the planning thread.
    clock: &'static str,
    workloads: Vec<WorkloadReport>,
    /// Every call of the scenario files together.
    hard_cases: WorkloadReport,
}

fn report(name: &str, results: &[[RunResult; 2]]) -> WorkloadReport {
    let side = |k: usize| results.iter().map(|r| &r[k]).collect::<Vec<_>>();
    let (baseline, current) = (CallFigures::of(&side(0)), CallFigures::of(&side(1)));
    WorkloadReport {
        name: name.to_string(),
        runs: results.len(),
        baseline,
        current,
        ratio_avg: current.avg_ms / baseline.avg_ms,
        ratio_avg_run_max: current.avg_run_max_ms / baseline.avg_run_max_ms,
        same_paths: results
            .iter()
            .filter(|r| same_outcome(&r[0], &r[1]))
            .count(),
    }
}

pub fn run(a: PlanArgs) -> Result<()> {
    ensure!(a.threads > 0, "--threads must be at least 1");
    ensure!(
        sslplan_world::cputime::thread_cpu_ns().is_some(),
        "bench plan needs thread CPU time (Linux and other Unix systems)"
    );
    let files = scenario_files(&a.scenarios)?;
    let random = sslplan_sim::bench::random(a.random_runs);
    let rows = sslplan_sim::bench::rows(a.rows_runs);
    let mut workloads = Vec::new();
    if !random.is_empty() {
        workloads.push(report("random", &replay(&random, a.threads)?));
    }
    if !rows.is_empty() {
        workloads.push(report("rows", &replay(&rows, a.threads)?));
    }
    let hard: Vec<Scenario> = files.iter().map(|(_, s)| s.clone()).collect();
    let hard_results = replay(&hard, a.threads)?;
    for ((name, _), r) in files.iter().zip(&hard_results) {
        workloads.push(report(name, std::slice::from_ref(r)));
    }
    let report = Report {
        clock: "thread-cpu",
        hard_cases: report("hard cases (all files)", &hard_results),
        workloads,
    };
    if a.json {
        crate::output::outln!("{}", serde_json::to_string(&report)?);
    } else {
        print_table(&report)?;
    }
    Ok(())
}

fn print_table(r: &Report) -> Result<()> {
    crate::output::outln!(
        "sslplan bench plan: thread CPU time per planning call (ms); baseline and current planner, every run back to back"
    );
    crate::output::outln!(
        "{:<28} {:>5} {:>7} {:>9} {:>7} {:>7} {:>8} {:>7} {:>7} {:>6} {:>6}",
        "workload",
        "runs",
        "calls",
        "planner",
        "avg",
        "median",
        "p99",
        "run max",
        "max",
        "traj",
        "ratio"
    );
    for w in r.workloads.iter().chain(std::iter::once(&r.hard_cases)) {
        for (label, f) in [("baseline", &w.baseline), ("current", &w.current)] {
            let ratio = if label == "current" {
                format!("{:.2}", w.ratio_avg)
            } else {
                String::new()
            };
            crate::output::outln!(
                "{:<28} {:>5} {:>7} {:>9} {:>7.4} {:>7.4} {:>8.4} {:>7.4} {:>7.3} {:>6.0} {:>6}",
                w.name,
                w.runs,
                f.calls,
                label,
                f.avg_ms,
                f.median_ms,
                f.p99_ms,
                f.avg_run_max_ms,
                f.max_ms,
                f.trajectories_per_call,
                ratio
            );
        }
        crate::output::outln!(
            "{:<28} same paths in {} of {} runs",
            "",
            w.same_paths,
            w.runs
        );
    }
    Ok(())
}
