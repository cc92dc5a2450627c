//! Evaluation: many runs of a scenario in parallel, summarized as the paper reports them
//! (section 2.7), with JSON-lines traces of the executed motion.

use crate::scenario::Scenario;
use crate::sim::{RunResult, Sim, SimConfig, TickView};
pub use crate::trace::trace_line;
use rayon::prelude::*;
use serde::Serialize;
use std::io::Write;
use std::sync::Mutex;
use std::time::Instant;

/// A robot that has not reached stalled when, over the last this many seconds of its run
/// (s), it came no closer to its destination than [`STALL_PROGRESS`] below the closest it
/// had been before: it stands or oscillates without progress.
pub const STALL_WINDOW_S: f64 = 5.0;
/// See [`STALL_WINDOW_S`] (m).
pub const STALL_PROGRESS: f64 = 0.1;

/// Min, mean and max of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MinAvgMax {
    /// Minimum.
    pub min: f64,
    /// Mean.
    pub avg: f64,
    /// Maximum.
    pub max: f64,
}

impl MinAvgMax {
    /// Of a non-empty list; `None` when empty.
    pub fn of(values: &[f64]) -> Option<MinAvgMax> {
        if values.is_empty() {
            return None;
        }
        Some(MinAvgMax {
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            avg: values.iter().sum::<f64>() / values.len() as f64,
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    }
}

/// Planning time per call (ms).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanningMs {
    /// Mean over all calls of all runs.
    pub avg: f64,
    /// Mean over runs of each run's largest call.
    pub avg_of_run_max: f64,
    /// Median call.
    pub median: f64,
    /// 99th percentile of all calls.
    pub p99: f64,
    /// Largest call.
    pub max: f64,
}

/// Collision counts over all runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Collisions {
    /// Contacts (overlaps of two robots, at least one planner-controlled).
    pub contacts: u64,
    /// Contacts with a relative speed above 1.5 m/s.
    pub bot_crashes: u64,
}

/// Trajectories generated per call.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectoriesPerCall {
    /// Mean.
    pub avg: f64,
    /// Maximum.
    pub max: u32,
}

/// Safety verdicts and state resets over all calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CallEvents {
    /// Calls with a reduced velocity limit.
    pub reduce_speed: u64,
    /// Calls with the emergency brake.
    pub emergency_brakes: u64,
    /// Calls that reset the assumed state from the measurement.
    pub state_resets: u64,
    /// Calls that failed (the robot kept its previous trajectory).
    pub errors: u64,
    /// Calls that reached the planner's cap on trajectories per call.
    pub trajectory_cap_hits: u64,
    /// Calls that reached the planner's cap on grid cells per call (the global path's
    /// search went on in the next call).
    pub grid_cap_hits: u64,
    /// Most grid cells one call's global path searches closed.
    pub max_grid_cells: u32,
}

/// One run in brief.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunBrief {
    /// Run index.
    pub run: usize,
    /// The seed the run's scenario came from.
    pub seed: u64,
    /// Whether every planner-controlled robot reached.
    pub reached: bool,
    /// The latest reach time when all reached (s).
    pub reach_time_s: Option<f64>,
    /// Largest distance of a robot to its destination at the end (m).
    pub max_final_distance_m: f64,
    /// Whether a robot stalled (see [`STALL_WINDOW_S`]).
    pub stalled: bool,
    /// Planning calls.
    pub calls: usize,
    /// Mean planning time per call (ms).
    pub planning_ms_avg: f64,
    /// Largest planning call (ms).
    pub planning_ms_max: f64,
    /// Contacts.
    pub contacts: u32,
    /// Bot crashes.
    pub bot_crashes: u32,
    /// Defense area entries.
    pub defense_area_entries: u32,
    /// Field exits (center beyond a field line).
    pub field_exits: u32,
    /// Longest time a planner-controlled robot overlapped another robot (s).
    pub time_inside_s: f64,
}

/// The summary of an evaluation (the JSON of `sslplan evaluate --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Number of runs.
    pub runs: usize,
    /// Base seed: run `r` uses seed `seed + r`.
    pub seed: u64,
    /// Worker threads.
    pub threads: usize,
    /// Whether robots applied the planner's safety verdicts (`--apply-safety`).
    pub safety_applied: bool,
    /// The team model's opponent motion model acceleration (m/s^2).
    pub opponent_acc: Option<f64>,
    /// The team model's opponent horizon at rest (s).
    pub opponent_horizon: Option<f64>,
    /// The team model's opponent horizon at full speed (s).
    pub opponent_moving_horizon: Option<f64>,
    /// The team model's margin around planner-controlled own robots (m).
    pub own_margin: Option<f64>,
    /// Whether the priority map was used.
    pub priority_map: bool,
    /// Runs in which every planner-controlled robot reached.
    pub reached: usize,
    /// Planner-controlled robots over all runs, and how many of them reached.
    pub robots: usize,
    /// See `robots`.
    pub robots_reached: usize,
    /// Reach time over reached runs (s; a run's is its latest robot's); null when none.
    pub reach_time_s: Option<MinAvgMax>,
    /// Reach time over every robot that reached (s).
    pub robot_reach_time_s: Option<MinAvgMax>,
    /// Runs with a stalled robot.
    pub stalled: usize,
    /// Planning time per call (ms, monotonic clock around each call).
    pub planning_ms: PlanningMs,
    /// CPU time of the planning thread per call (ms): the same calls without the time other
    /// processes took the core (0 where the platform has no thread clock).
    pub planning_cpu_ms: PlanningMs,
    /// Planning calls in all runs.
    pub calls: u64,
    /// Collisions.
    pub collisions: Collisions,
    /// Defense area entries.
    pub defense_area_entries: u64,
    /// Times a planner-controlled robot's center left the field into the run-off area.
    pub field_exits: u64,
    /// Time a planner-controlled robot overlapped another robot (s, per run its longest
    /// robot's), over all runs; an overlap from the start counts (scenarios with
    /// `allow_start_overlap`), and so does any contact's.
    pub time_inside_s: Option<MinAvgMax>,
    /// Path quality (issue 11): the executed path's length over the straight distance from
    /// its start to where it reached, per robot that reached (from more than 0.1 m away).
    pub path_length_ratio: Option<MinAvgMax>,
    /// Changes of the intermediate destination per second of driving (until reached, or
    /// the whole run), per robot: the jitter of the plan.
    pub intermediate_switches_per_s: Option<MinAvgMax>,
    /// Smallest gap between a robot's body and another robot's over its run (m), per robot
    /// that has company.
    pub min_clearance_m: Option<MinAvgMax>,
    /// Trajectories generated per call.
    pub trajectories_per_call: TrajectoriesPerCall,
    /// Safety verdicts, resets, errors.
    pub call_events: CallEvents,
    /// Simulated time over all runs (s).
    pub simulated_s: f64,
    /// Wall clock of the whole evaluation (s).
    pub wall_clock_s: f64,
    /// Every run in brief.
    pub per_run: Vec<RunBrief>,
}

/// Whether a robot that has not reached stalled (see [`STALL_WINDOW_S`]); `path` has one
/// point per tick of `dt` seconds.
pub fn stalled(path: &[glam::DVec2], dest: glam::DVec2, reached: bool, dt: f64) -> bool {
    if reached || path.len() < 2 {
        return false;
    }
    let n = ((STALL_WINDOW_S / dt).round() as usize).min(path.len() - 1);
    let (before, window) = path.split_at(path.len() - n);
    let closest = |ps: &[glam::DVec2]| {
        ps.iter()
            .map(|p| (*p - dest).length())
            .fold(f64::INFINITY, f64::min)
    };
    closest(window) > closest(before) - STALL_PROGRESS
}

/// What an [`Observer`] is told about a run.
#[derive(Debug, Clone, Copy)]
pub enum Observed<'a, 'b> {
    /// The run starts on this field.
    Start(&'a sslplan_world::Field),
    /// A tick (the start, then after every tick).
    Tick(&'a TickView<'b>),
    /// The run has ended.
    Done,
}

/// Watches the runs of an evaluation as they are computed (the live field view): called
/// with the run number from the worker threads; it must not block for long.
pub type Observer<'a> = &'a (dyn Fn(usize, Observed<'_, '_>) + Sync);

/// Runs one scenario to the end; with `trace`, appends its trace lines; with `observe`,
/// shows it every tick.
pub fn run_one(
    scenario: &Scenario,
    config: SimConfig,
    seed: u64,
    run: usize,
    mut trace: Option<&mut String>,
    observe: Option<Observer<'_>>,
) -> RunResult {
    let sim = Sim::new(scenario, config, seed);
    let mut field = Some(scenario.field);
    if let Some(o) = observe {
        o(run, Observed::Start(&scenario.field));
    }
    let res = sim.run(|v| {
        if let Some(out) = trace.as_deref_mut() {
            trace_line(out, run, v, field.take());
        }
        if let Some(o) = observe {
            o(run, Observed::Tick(v));
        }
    });
    if let Some(o) = observe {
        o(run, Observed::Done);
    }
    res
}

/// What to evaluate.
pub struct Evaluation<'a> {
    /// Scenario name for the summary.
    pub name: String,
    /// The scenario of run `r` from seed `seed + r`.
    pub scenario: &'a (dyn Fn(u64) -> Scenario + Sync),
    /// Number of runs.
    pub runs: usize,
    /// Base seed.
    pub seed: u64,
    /// Simulator settings.
    pub config: SimConfig,
}

/// Ordered output of per-run traces: runs finish in any order, the file gets them in run
/// order.
struct TraceSink<'w> {
    next: usize,
    pending: std::collections::BTreeMap<usize, String>,
    out: &'w mut (dyn Write + Send),
    error: Option<std::io::Error>,
}

impl TraceSink<'_> {
    fn put(&mut self, run: usize, text: String) {
        self.pending.insert(run, text);
        while let Some(t) = self.pending.remove(&self.next) {
            if self.error.is_none() {
                if let Err(e) = self.out.write_all(t.as_bytes()) {
                    self.error = Some(e);
                }
            }
            self.next += 1;
        }
    }
}

/// Runs an evaluation on the current rayon pool (runs in parallel), calling `progress`
/// after each run, writing traces in run order to `trace` when given. Returns the summary
/// and every run's result.
pub fn evaluate(
    ev: &Evaluation<'_>,
    threads: usize,
    trace: Option<&mut (dyn Write + Send)>,
    progress: &(dyn Fn() + Sync),
) -> std::io::Result<(Summary, Vec<RunResult>)> {
    evaluate_observed(ev, threads, trace, progress, None)
}

/// [`evaluate`], with every tick of every run shown to `observe` as it is computed.
pub fn evaluate_observed(
    ev: &Evaluation<'_>,
    threads: usize,
    trace: Option<&mut (dyn Write + Send)>,
    progress: &(dyn Fn() + Sync),
    observe: Option<Observer<'_>>,
) -> std::io::Result<(Summary, Vec<RunResult>)> {
    let start = Instant::now();
    let want_trace = trace.is_some();
    let sink = trace.map(|out| {
        Mutex::new(TraceSink {
            next: 0,
            pending: Default::default(),
            out,
            error: None,
        })
    });
    let results: Vec<RunResult> = (0..ev.runs)
        .into_par_iter()
        .map(|r| {
            let seed = ev.seed.wrapping_add(r as u64);
            let scenario = (ev.scenario)(seed);
            let mut text = String::new();
            let res = run_one(
                &scenario,
                ev.config,
                seed,
                r,
                want_trace.then_some(&mut text),
                observe,
            );
            if let Some(s) = &sink {
                if let Ok(mut s) = s.lock() {
                    s.put(r, text);
                }
            }
            progress();
            res
        })
        .collect();
    if let Some(s) = sink {
        let s = s
            .into_inner()
            .map_err(|_| std::io::Error::other("trace writer poisoned"))?;
        if let Some(e) = s.error {
            return Err(e);
        }
        s.out.flush()?;
    }
    let summary = summarize(ev, threads, &results, start.elapsed().as_secs_f64());
    Ok((summary, results))
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Statistics of per-call times (ms), one list per run.
fn planning_stats<'a>(runs: impl Iterator<Item = &'a Vec<f64>>) -> PlanningMs {
    let runs: Vec<&Vec<f64>> = runs.collect();
    let mut all: Vec<f64> = runs.iter().flat_map(|r| r.iter().copied()).collect();
    all.sort_by(f64::total_cmp);
    let run_max: Vec<f64> = runs
        .iter()
        .filter(|r| !r.is_empty())
        .map(|r| r.iter().copied().fold(0.0, f64::max))
        .collect();
    let mean = |v: &[f64]| {
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    PlanningMs {
        avg: mean(&all),
        avg_of_run_max: mean(&run_max),
        median: percentile(&all, 0.5),
        p99: percentile(&all, 0.99),
        max: all.last().copied().unwrap_or(0.0),
    }
}

/// Path length over the straight distance between its ends (where it started and where
/// it reached, within the reach distance of the destination) of every robot that reached
/// from more than 0.1 m.
fn path_ratios(results: &[RunResult]) -> Vec<f64> {
    let mut out = Vec::new();
    for r in results {
        for (path, reached) in r.paths.iter().zip(&r.reach_times) {
            let (Some(&start), Some(&end)) = (path.first(), path.last()) else {
                continue;
            };
            let straight = (end - start).length();
            if reached.is_none() || straight <= 0.1 {
                continue;
            }
            let length: f64 = path.windows(2).map(|w| (w[1] - w[0]).length()).sum();
            out.push(length / straight);
        }
    }
    out
}

/// Intermediate destination changes per second of every robot, counted until it reached
/// (the whole run when it did not).
fn switch_rates(results: &[RunResult]) -> Vec<f64> {
    let mut out = Vec::new();
    for r in results {
        for (&n, reached) in r.intermediate_switches.iter().zip(&r.reach_times) {
            let t = reached.unwrap_or(r.end_time);
            if t > 0.0 {
                out.push(n as f64 / t);
            }
        }
    }
    out
}

/// The summary of finished runs.
pub fn summarize(
    ev: &Evaluation<'_>,
    threads: usize,
    results: &[RunResult],
    wall_clock_s: f64,
) -> Summary {
    let dt = ev.config.dt;
    let planning_ms = planning_stats(results.iter().map(|r| &r.calls.planning_ms));
    let planning_cpu_ms = planning_stats(results.iter().map(|r| &r.calls.planning_cpu_ms));
    let calls: usize = results.iter().map(|r| r.calls.planning_ms.len()).sum();
    let reach: Vec<f64> = results.iter().filter_map(|r| r.reach_time()).collect();
    let robot_reach: Vec<f64> = results
        .iter()
        .flat_map(|r| r.reach_times.iter().flatten().copied())
        .collect();
    let traj: Vec<u32> = results
        .iter()
        .flat_map(|r| r.calls.trajectories.iter().copied())
        .collect();
    let per_run: Vec<RunBrief> = results
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let n = r.calls.planning_ms.len();
            RunBrief {
                run: i,
                seed: ev.seed.wrapping_add(i as u64),
                reached: r.all_reached(),
                reach_time_s: r.reach_time(),
                max_final_distance_m: r.final_distance.iter().copied().fold(0.0, f64::max),
                stalled: r
                    .paths
                    .iter()
                    .zip(&r.dests)
                    .zip(&r.reach_times)
                    .any(|((p, d), t)| stalled(p, *d, t.is_some(), dt)),
                calls: n,
                planning_ms_avg: if n > 0 {
                    r.calls.planning_ms.iter().sum::<f64>() / n as f64
                } else {
                    0.0
                },
                planning_ms_max: r.calls.planning_ms.iter().copied().fold(0.0, f64::max),
                contacts: r.events.contacts,
                bot_crashes: r.events.bot_crashes,
                defense_area_entries: r.events.defense_area_entries,
                field_exits: r.events.field_exits,
                time_inside_s: r.time_inside.iter().copied().fold(0.0, f64::max),
            }
        })
        .collect();
    let sum_u = |f: &dyn Fn(&RunResult) -> u32| results.iter().map(|r| f(r) as u64).sum::<u64>();
    Summary {
        scenario: ev.name.clone(),
        runs: results.len(),
        seed: ev.seed,
        threads,
        safety_applied: ev.config.apply_safety,
        opponent_acc: Some(ev.config.team.opponent.acc),
        opponent_horizon: Some(ev.config.team.opponent.horizon),
        opponent_moving_horizon: Some(ev.config.team.opponent.moving_horizon),
        own_margin: Some(ev.config.team.own_planned_margin),
        priority_map: ev.config.team.priority_map,
        reached: results.iter().filter(|r| r.all_reached()).count(),
        robots: results.iter().map(|r| r.reach_times.len()).sum(),
        robots_reached: robot_reach.len(),
        reach_time_s: MinAvgMax::of(&reach),
        robot_reach_time_s: MinAvgMax::of(&robot_reach),
        stalled: per_run.iter().filter(|b| b.stalled).count(),
        planning_ms,
        planning_cpu_ms,
        calls: calls as u64,
        collisions: Collisions {
            contacts: sum_u(&|r| r.events.contacts),
            bot_crashes: sum_u(&|r| r.events.bot_crashes),
        },
        defense_area_entries: sum_u(&|r| r.events.defense_area_entries),
        field_exits: sum_u(&|r| r.events.field_exits),
        time_inside_s: MinAvgMax::of(&per_run.iter().map(|b| b.time_inside_s).collect::<Vec<_>>()),
        path_length_ratio: MinAvgMax::of(&path_ratios(results)),
        intermediate_switches_per_s: MinAvgMax::of(&switch_rates(results)),
        min_clearance_m: MinAvgMax::of(
            &results
                .iter()
                .flat_map(|r| r.min_clearance.iter().copied())
                .filter(|g| g.is_finite())
                .collect::<Vec<_>>(),
        ),
        trajectories_per_call: TrajectoriesPerCall {
            avg: if traj.is_empty() {
                0.0
            } else {
                traj.iter().map(|&t| t as f64).sum::<f64>() / traj.len() as f64
            },
            max: traj.iter().copied().max().unwrap_or(0),
        },
        call_events: CallEvents {
            reduce_speed: sum_u(&|r| r.calls.reduce_speed),
            emergency_brakes: sum_u(&|r| r.calls.emergency_brakes),
            state_resets: sum_u(&|r| r.calls.state_resets),
            errors: sum_u(&|r| r.calls.errors),
            trajectory_cap_hits: sum_u(&|r| r.calls.trajectory_cap_hits),
            grid_cap_hits: sum_u(&|r| r.calls.grid_cap_hits),
            max_grid_cells: results
                .iter()
                .flat_map(|r| r.calls.grid_cells.iter().copied())
                .max()
                .unwrap_or(0),
        },
        simulated_s: results.iter().map(|r| r.end_time).sum(),
        wall_clock_s,
        per_run,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn stall_means_no_progress_in_the_last_window() {
        let dest = DVec2::new(10.0, 0.0);
        let dt = 0.01;
        // Oscillating between x = 0 and 1 for 20 s: never closer than 9 m.
        let osc: Vec<DVec2> = (0..2000)
            .map(|i| DVec2::new(((i as f64 * dt).sin()).abs(), 0.0))
            .collect();
        assert!(stalled(&osc, dest, false, dt));
        // Approaching steadily: progress in the window.
        let go: Vec<DVec2> = (0..2000)
            .map(|i| DVec2::new(i as f64 * 0.004, 0.0))
            .collect();
        assert!(!stalled(&go, dest, false, dt));
        assert!(!stalled(&osc, dest, true, dt), "reached runs never stall");
        assert!(!stalled(&[], dest, false, dt));
    }
}
