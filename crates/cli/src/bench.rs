//! `sslplan bench ...`: benchmarks of the library on one core.

use anyhow::{ensure, Result};
use clap::Subcommand;
use serde::Serialize;
use sslplan_traj_testkit::{bisection_2d, requests, Request, Workload};
use sslplan_trajectory::{Composed2d, Limits, Request2d, Traj1d, Traj2d, TrajError};
use std::hint::black_box;
use std::time::Instant;

/// Arguments of `sslplan bench`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(Subcommand)]
enum What {
    /// Trajectory generation, sampling and composition on random requests (positions uniform
    /// in the 12 x 9 m field, start speed up to 3 m/s, vmax 3 m/s, amax 3 m/s^2).
    Traj(TrajArgs),
    /// Planning calls of fixed workloads (`random`, `rows`, the scenario files) through the
    /// team planner on the simulator, with the baseline planner in the same run.
    Plan(crate::bench_plan::PlanArgs),
}

#[derive(clap::Args)]
struct TrajArgs {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Random requests per repetition.
    #[arg(long, default_value_t = 1_000_000)]
    count: usize,
    /// Seed of the random requests.
    #[arg(long, default_value_t = 2019)]
    seed: u64,
    /// Repetitions; the figures are medians over them.
    #[arg(long, default_value_t = 5)]
    reps: usize,
}

pub fn run(args: Args) -> Result<()> {
    match args.what {
        What::Traj(a) => traj(a),
        What::Plan(a) => crate::bench_plan::run(a),
    }
}

/// The benchmark's figures (ns are medians over the repetitions).
#[derive(Serialize)]
struct Report {
    count: usize,
    seed: u64,
    reps: usize,
    /// `thread-cpu` (time on a core, Linux) or `wall`.
    clock: &'static str,
    ns_per_1d: f64,
    ns_per_2d: f64,
    /// 2D generation by `Traj2d::new_batch` in batches of 64 (the single call above is
    /// its baseline).
    ns_per_2d_batched: f64,
    /// Requests whose batched trajectory differs from the single call's in any bit (0).
    batched_mismatches: usize,
    trajectories_per_second: f64,
    ns_per_sample: f64,
    ns_per_composition: f64,
    /// Median over single 2D generations (TSC-timed; robust to preemption), if available.
    ns_per_2d_median_single: Option<f64>,
    /// Median over single 1D generations, likewise.
    ns_per_1d_median_single: Option<f64>,
    /// Baseline in the same run: 2D by plain 60-step bisection over alpha.
    ns_per_2d_bisection: f64,
    bisection_requests: usize,
    /// Largest |t_x - t_y| over all 2D requests (s), degenerate axes excluded.
    max_sync_error_s: f64,
    /// Largest amount by which a 2D total time exceeds the bisection's (s); <= 0 is better.
    max_excess_over_bisection_s: f64,
}

/// Median of `reps` runs of `f`, each returning the ns per operation.
fn median(reps: usize, mut f: impl FnMut() -> f64) -> f64 {
    let mut v: Vec<f64> = (0..reps).map(|_| f()).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A stopwatch of the time this thread spent on a core (`CLOCK_THREAD_CPUTIME_ID` on Unix),
/// so that time spent waiting for a core on a busy machine does not count; elsewhere
/// wall-clock time.
#[derive(Clone, Copy)]
enum Stopwatch {
    ThreadCpu(u64),
    Wall(Instant),
}

use sslplan_world::cputime::thread_cpu_ns;

impl Stopwatch {
    fn start() -> Self {
        match thread_cpu_ns() {
            Some(ns) => Stopwatch::ThreadCpu(ns),
            None => Stopwatch::Wall(Instant::now()),
        }
    }

    fn kind() -> &'static str {
        match Self::start() {
            Stopwatch::ThreadCpu(_) => "thread-cpu",
            Stopwatch::Wall(_) => "wall",
        }
    }

    fn elapsed_ns(self) -> f64 {
        match self {
            Stopwatch::ThreadCpu(start) => {
                thread_cpu_ns().map_or(f64::NAN, |now| now.saturating_sub(start) as f64)
            }
            Stopwatch::Wall(start) => start.elapsed().as_secs_f64() * 1e9,
        }
    }
}

/// Median time of single calls (ns): each call of `f(i)` for `i` in `0..n` is timed alone
/// with the time-stamp counter, minus the median overhead of timing nothing, and the
/// counter is calibrated against the wall clock. Preemption hits few single calls, so the
/// median is robust on a busy machine. `None` where there is no invariant TSC (non-x86_64).
#[cfg(target_arch = "x86_64")]
fn median_single_ns(n: usize, mut f: impl FnMut(usize)) -> Option<f64> {
    use std::arch::x86_64::{__rdtscp, _rdtsc};
    let ticks = |f: &mut dyn FnMut()| {
        let mut aux = 0u32;
        // SAFETY: rdtsc/rdtscp only read the time-stamp counter (x86_64 always has it).
        let t0 = unsafe { _rdtsc() };
        f();
        // SAFETY: as above; rdtscp waits for the call's instructions to finish.
        let t1 = unsafe { __rdtscp(&mut aux) };
        t1.wrapping_sub(t0)
    };
    let median_of = |mut v: Vec<u64>| {
        v.sort_unstable();
        v[v.len() / 2]
    };
    let overhead = median_of((0..n.min(10_000)).map(|_| ticks(&mut || ())).collect());
    let wall = Instant::now();
    // SAFETY: reads the time-stamp counter.
    let tsc0 = unsafe { _rdtsc() };
    let per_call: Vec<u64> = (0..n).map(|i| ticks(&mut || f(i))).collect();
    // SAFETY: reads the time-stamp counter.
    let tsc1 = unsafe { _rdtsc() };
    let ns_per_tick = wall.elapsed().as_secs_f64() * 1e9 / tsc1.wrapping_sub(tsc0) as f64;
    let median = median_of(per_call).saturating_sub(overhead);
    Some(median as f64 * ns_per_tick)
}

#[cfg(not(target_arch = "x86_64"))]
fn median_single_ns(_n: usize, _f: impl FnMut(usize)) -> Option<f64> {
    None
}

fn ns_per(ops: usize, start: Stopwatch) -> f64 {
    start.elapsed_ns() / ops as f64
}

fn traj(a: TrajArgs) -> Result<()> {
    ensure!(a.count > 0, "--count must be at least 1");
    ensure!(a.reps > 0, "--reps must be at least 1");
    let limits = Limits::new(3.0, 3.0)?;
    let reqs = requests(a.count, a.seed, Workload::Field);
    // Trajectories to sample and compose from: a pool that fits in cache, like a planner's.
    const POOL: usize = 4096;
    let pool: Vec<Traj2d> = reqs
        .iter()
        .cycle()
        .take(POOL)
        .map(|r| Traj2d::new(r.s0, r.v0, r.s1, limits))
        .collect::<Result<_, _>>()?;
    let n = a.count;

    let ns_per_1d = median(a.reps, || {
        let start = Stopwatch::start();
        for r in &reqs {
            black_box(Traj1d::new(black_box(r.s0.x), r.v0.x, r.s1.x, limits)).ok();
        }
        ns_per(n, start)
    });
    let ns_per_2d = median(a.reps, || {
        let start = Stopwatch::start();
        for r in &reqs {
            black_box(Traj2d::new(black_box(r.s0), r.v0, r.s1, limits)).ok();
        }
        ns_per(n, start)
    });
    // Batches of a planner's size, in a buffer that stays in cache.
    const BATCH: usize = 64;
    let batch: Vec<Request2d> = reqs.iter().map(Request::request2d).collect();
    let mut batch_out = vec![
        Err(TrajError::NonFinite {
            name: "",
            value: 0.0
        });
        BATCH
    ];
    let ns_per_2d_batched = median(a.reps, || {
        let start = Stopwatch::start();
        for chunk in batch.chunks(BATCH) {
            Traj2d::new_batch(black_box(chunk), &mut batch_out);
            black_box(&batch_out);
        }
        ns_per(n, start)
    });
    // Sampling reads one time fraction per sample from a table that stays in cache (like a
    // planner stepping through trajectories it holds), not from the 56-byte requests, which
    // would make this a memory bandwidth test.
    const FRACS: usize = 1 << 16;
    let fracs: Vec<f64> = reqs
        .iter()
        .cycle()
        .take(FRACS)
        .map(|r| r.frac * 1.1)
        .collect();
    let ns_per_sample = median(a.reps, || {
        let start = Stopwatch::start();
        for i in 0..n {
            let t = &pool[i % POOL];
            black_box(t.state(black_box(fracs[i % FRACS] * t.total_time())));
        }
        ns_per(n, start)
    });
    let ns_per_composition = median(a.reps, || {
        let start = Stopwatch::start();
        for (i, r) in reqs.iter().enumerate() {
            let t = &pool[i % POOL];
            black_box(Composed2d::new(
                *t,
                black_box(r.frac * t.total_time()),
                r.s0,
                limits,
            ))
            .ok();
        }
        ns_per(n, start)
    });
    let ns_per_2d_median_single = median_single_ns(n, |i| {
        let r = &reqs[i];
        black_box(Traj2d::new(black_box(r.s0), r.v0, r.s1, limits)).ok();
    });
    let ns_per_1d_median_single = median_single_ns(n, |i| {
        let r = &reqs[i];
        black_box(Traj1d::new(black_box(r.s0.x), r.v0.x, r.s1.x, limits)).ok();
    });
    let nb = (n / 20).clamp(1, n);
    let ns_per_2d_bisection = median(a.reps, || {
        let start = Stopwatch::start();
        for r in &reqs[..nb] {
            black_box(bisection_2d(black_box(r.s0), r.v0, r.s1, limits));
        }
        ns_per(nb, start)
    });

    let mut max_sync_error_s: f64 = 0.0;
    for r in &reqs {
        let t = Traj2d::new(r.s0, r.v0, r.s1, limits)?;
        let degenerate = |s0: f64, v0: f64, s1: f64| s0 == s1 && v0 == 0.0;
        if !degenerate(r.s0.x, r.v0.x, r.s1.x) && !degenerate(r.s0.y, r.v0.y, r.s1.y) {
            max_sync_error_s =
                max_sync_error_s.max((t.x().total_time() - t.y().total_time()).abs());
        }
    }
    let mut batched_mismatches = 0;
    let mut out = batch_out.clone();
    for chunk in batch.chunks(BATCH) {
        Traj2d::new_batch(chunk, &mut out);
        for (r, o) in chunk.iter().zip(&out) {
            let single = Traj2d::new(r.s0, r.v0, r.s1, r.limits);
            batched_mismatches += usize::from(o.as_ref().ok() != single.as_ref().ok());
        }
    }
    let mut max_excess_over_bisection_s = f64::NEG_INFINITY;
    for r in &reqs[..nb] {
        let t = Traj2d::new(r.s0, r.v0, r.s1, limits)?;
        if let Some((x, y)) = bisection_2d(r.s0, r.v0, r.s1, limits) {
            let excess = t.total_time() - x.total_time().max(y.total_time());
            max_excess_over_bisection_s = max_excess_over_bisection_s.max(excess);
        }
    }

    let report = Report {
        count: n,
        seed: a.seed,
        reps: a.reps,
        clock: Stopwatch::kind(),
        ns_per_1d,
        ns_per_2d,
        ns_per_2d_batched,
        batched_mismatches,
        trajectories_per_second: 1e9 / ns_per_2d,
        ns_per_sample,
        ns_per_composition,
        ns_per_2d_median_single,
        ns_per_1d_median_single,
        ns_per_2d_bisection,
        bisection_requests: nb,
        max_sync_error_s,
        max_excess_over_bisection_s,
    };
    if a.json {
        crate::output::outln!("{}", serde_json::to_string(&report)?);
    } else {
        crate::output::outln!(
            "sslplan bench traj: {} random requests (seed {}), median of {} repetitions, one core ({} time)",
            report.count, report.seed, report.reps, report.clock
        );
        crate::output::outln!("  1D generation            {:8.1} ns", report.ns_per_1d);
        crate::output::outln!(
            "  2D generation            {:8.1} ns   ({:.0} trajectories per second)",
            report.ns_per_2d,
            report.trajectories_per_second
        );
        crate::output::outln!(
            "  2D generation, batched   {:8.1} ns   ({:.2}x the single call's speed; {} differ)",
            report.ns_per_2d_batched,
            report.ns_per_2d / report.ns_per_2d_batched,
            report.batched_mismatches
        );
        crate::output::outln!(
            "  2D by 60-step bisection  {:8.1} ns   (baseline, first {} requests; {:.1}x slower)",
            report.ns_per_2d_bisection,
            report.bisection_requests,
            report.ns_per_2d_bisection / report.ns_per_2d
        );
        if let (Some(m2), Some(m1)) = (
            report.ns_per_2d_median_single,
            report.ns_per_1d_median_single,
        ) {
            crate::output::outln!(
                "  median single call       {m2:8.1} ns 2D, {m1:.1} ns 1D (time-stamp counter)"
            );
        }
        crate::output::outln!("  sample (2D state)        {:8.1} ns", report.ns_per_sample);
        crate::output::outln!(
            "  composition              {:8.1} ns",
            report.ns_per_composition
        );
        crate::output::outln!(
            "  max sync error           {:8.1e} s   (|t_x - t_y|, degenerate axes excluded)",
            report.max_sync_error_s
        );
        crate::output::outln!(
            "  max excess over bisection {:7.1e} s   (total time minus the baseline's)",
            report.max_excess_over_bisection_s
        );
    }
    Ok(())
}
