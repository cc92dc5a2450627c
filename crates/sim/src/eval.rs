//! Evaluation: many runs of a scenario in parallel, summarized as the paper reports them
//! (section 2.7), with JSON-lines traces of the executed motion.

use crate::scenario::Scenario;
use crate::sim::{RunResult, Sim, SimConfig, TickView};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write;
use std::sync::Mutex;
use std::time::Instant;

/// A robot that has not reached and moved less than this (m) ...
pub const STALL_DISTANCE: f64 = 0.3;
/// ... over the last this many seconds of its run stalled (s).
pub const STALL_WINDOW_S: f64 = 3.0;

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
    /// Whether a robot stalled (see [`STALL_DISTANCE`]).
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
    /// Planning time per call (ms).
    pub planning_ms: PlanningMs,
    /// Planning calls in all runs.
    pub calls: u64,
    /// Collisions.
    pub collisions: Collisions,
    /// Defense area entries.
    pub defense_area_entries: u64,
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

/// Whether a robot that has not reached stalled: over the last [`STALL_WINDOW_S`] of its
/// path it stayed within [`STALL_DISTANCE`] of where the window started.
pub fn stalled(path: &[glam::DVec2], reached: bool, dt: f64) -> bool {
    if reached || path.is_empty() {
        return false;
    }
    let n = ((STALL_WINDOW_S / dt).round() as usize).min(path.len() - 1);
    let last = &path[path.len() - 1 - n..];
    let p0 = last[0];
    last.iter().all(|p| (*p - p0).length() < STALL_DISTANCE)
}

/// Writes one trace line (the `--trace` format) for a tick of run `run`.
pub fn trace_line(out: &mut String, run: usize, view: &TickView<'_>) {
    let t = (view.t * 1e9).round() / 1e9;
    let _ = write!(out, "{{\"run\":{run},\"t\":{t},\"robots\":[");
    for (i, r) in view.robots.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(
            out,
            "{{\"id\":{},\"team\":\"{}\",\"pos\":[{},{}],\"vel\":[{},{}]}}",
            r.id,
            r.side.as_str(),
            r.pos.x,
            r.pos.y,
            r.vel.x,
            r.vel.y
        );
    }
    match view.ball {
        Some(b) => {
            let _ = writeln!(out, "],\"ball\":{{\"pos\":[{},{}]}}}}", b.x, b.y);
        }
        None => {
            let _ = writeln!(out, "],\"ball\":null}}");
        }
    }
}

/// Runs one scenario to the end; with `trace`, appends its trace lines.
pub fn run_one(
    scenario: &Scenario,
    config: SimConfig,
    seed: u64,
    run: usize,
    trace: Option<&mut String>,
) -> RunResult {
    let sim = Sim::new(scenario, config, seed);
    match trace {
        Some(out) => sim.run(|v| trace_line(out, run, v)),
        None => sim.run(|_| {}),
    }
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

/// The summary of finished runs.
pub fn summarize(
    ev: &Evaluation<'_>,
    threads: usize,
    results: &[RunResult],
    wall_clock_s: f64,
) -> Summary {
    let dt = ev.config.dt;
    let mut all_ms: Vec<f64> = results
        .iter()
        .flat_map(|r| r.calls.planning_ms.iter().copied())
        .collect();
    all_ms.sort_by(f64::total_cmp);
    let calls = all_ms.len();
    let run_max: Vec<f64> = results
        .iter()
        .filter(|r| !r.calls.planning_ms.is_empty())
        .map(|r| r.calls.planning_ms.iter().copied().fold(0.0, f64::max))
        .collect();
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
                    .zip(&r.reach_times)
                    .any(|(p, t)| stalled(p, t.is_some(), dt)),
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
            }
        })
        .collect();
    let sum_u = |f: &dyn Fn(&RunResult) -> u32| results.iter().map(|r| f(r) as u64).sum::<u64>();
    Summary {
        scenario: ev.name.clone(),
        runs: results.len(),
        seed: ev.seed,
        threads,
        reached: results.iter().filter(|r| r.all_reached()).count(),
        robots: results.iter().map(|r| r.reach_times.len()).sum(),
        robots_reached: robot_reach.len(),
        reach_time_s: MinAvgMax::of(&reach),
        robot_reach_time_s: MinAvgMax::of(&robot_reach),
        stalled: per_run.iter().filter(|b| b.stalled).count(),
        planning_ms: PlanningMs {
            avg: if calls > 0 {
                all_ms.iter().sum::<f64>() / calls as f64
            } else {
                0.0
            },
            avg_of_run_max: if run_max.is_empty() {
                0.0
            } else {
                run_max.iter().sum::<f64>() / run_max.len() as f64
            },
            median: percentile(&all_ms, 0.5),
            p99: percentile(&all_ms, 0.99),
            max: all_ms.last().copied().unwrap_or(0.0),
        },
        calls: calls as u64,
        collisions: Collisions {
            contacts: sum_u(&|r| r.events.contacts),
            bot_crashes: sum_u(&|r| r.events.bot_crashes),
        },
        defense_area_entries: sum_u(&|r| r.events.defense_area_entries),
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
        },
        simulated_s: results.iter().map(|r| r.end_time).sum(),
        wall_clock_s,
        per_run,
    }
}
