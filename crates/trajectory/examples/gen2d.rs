//! A small driver for instruction counts and output comparisons of 2D generation.
//!
//! * `gen2d run [N]`: generates `N` (default 20,000) random 2D trajectories from the
//!   `sslplan bench traj` workload (`sslplan_traj_testkit::Workload::Field`, seed 2019)
//!   inside `run_2d`, the same again with [`Traj2d::new_batch`] inside `run_2d_batched`,
//!   then `N` compositions inside `run_compose`. Count instructions with
//!   `valgrind --tool=callgrind --toggle-collect='*run_2d*' target/release/examples/gen2d run`
//!   (or `'*run_2d_batched*'` for the batched path alone).
//! * `gen2d dump [N] [wide]`: prints one line per request (total time, both axis times and
//!   alpha, round-trip exact, and a hash of every part) to compare two builds; `wide` draws
//!   from `Workload::Wide`. `gen2d dumpbatch [N] [wide]` prints the same from the batched
//!   path.
//! * `gen2d dump1d [N] [wide]`: the same for 1D trajectories (the x axes, full limits).
//! * `gen2d time [N] [wide]`: a quick comparison while iterating, single calls against the
//!   batched path, alternated, medians of 9, on the thread's CPU time where Linux gives it
//!   (`/proc/thread-self/schedstat`), else wall-clock (the figures to quote come from
//!   `sslplan bench traj`).

use sslplan_traj_testkit::{requests, Request, Workload};
use sslplan_trajectory::{Composed2d, Request2d, Traj1d, Traj2d, TrajError};
use std::hint::black_box;

#[inline(never)]
fn run_2d(reqs: &[Request], out: &mut Vec<Traj2d>) {
    for r in reqs {
        out.push(black_box(
            Traj2d::new(black_box(r.s0), r.v0, r.s1, r.limits).unwrap(),
        ));
    }
}

#[inline(never)]
fn run_2d_batched(reqs: &[Request2d], out: &mut [Result<Traj2d, TrajError>]) {
    black_box(Traj2d::new_batch(black_box(reqs), out));
}

#[inline(never)]
fn run_compose(reqs: &[Request], pool: &[Traj2d]) -> f64 {
    let mut sum = 0.0;
    for (r, t) in reqs.iter().zip(pool) {
        let c = Composed2d::new(*t, black_box(r.frac * t.total_time()), r.s0, r.limits);
        sum += black_box(c.unwrap()).total_time();
    }
    sum
}

/// Every bit of the parts, folded into one number.
fn hash(parts: &[sslplan_trajectory::Part]) -> u64 {
    let mut h: u64 = 0;
    for p in parts {
        for v in [p.t_start, p.s, p.v, p.a] {
            h = (h.rotate_left(5) ^ v.to_bits()).wrapping_mul(0x100_0000_01b3);
        }
    }
    h
}

fn dump(trajs: &[Traj2d]) {
    for t in trajs {
        let parts: Vec<_> = t.x().parts().iter().chain(t.y().parts()).copied().collect();
        println!(
            "{:?} {:?} {:?} {:?} {:016x}",
            t.total_time(),
            t.x().total_time(),
            t.y().total_time(),
            t.alpha(),
            hash(&parts)
        );
    }
}

/// Nanoseconds this thread has run on a core (Linux), else wall-clock nanoseconds since
/// `epoch`: a busy machine's waiting for a core does not count.
fn now_ns(epoch: std::time::Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .unwrap_or_else(|| epoch.elapsed().as_secs_f64() * 1e9)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("run", String::as_str);
    let n = args.get(2).map_or(20_000, |s| s.parse().expect("N"));
    let wide = args.get(3).is_some_and(|s| s == "wide");
    let workload = if wide {
        Workload::Wide
    } else {
        Workload::Field
    };
    let reqs = requests(n, 2019, workload);
    let batch: Vec<Request2d> = reqs.iter().map(Request::request2d).collect();
    let mut out = Vec::with_capacity(n);
    run_2d(&reqs, &mut out);
    let mut batched = vec![
        Err(TrajError::NonFinite {
            name: "",
            value: 0.0
        });
        n
    ];
    run_2d_batched(&batch, &mut batched);
    match mode {
        "run" => {
            let sum = run_compose(&reqs, &out);
            let total: f64 = out.iter().map(Traj2d::total_time).sum();
            println!("{n} trajectories, total time {total:.6} s, compositions {sum:.6} s");
        }
        "dump" => dump(&out),
        "dumpbatch" => {
            let trajs: Vec<Traj2d> = batched.into_iter().map(Result::unwrap).collect();
            dump(&trajs);
        }
        "dump1d" => {
            // The x axis of each request as a 1D trajectory with the full limits.
            for r in &reqs {
                let t = Traj1d::new(r.s0.x, r.v0.x, r.s1.x, r.limits).unwrap();
                println!("{:?} {:016x}", t.total_time(), hash(t.parts()));
            }
        }
        "time" => {
            let (mut single, mut batch_ns) = (Vec::new(), Vec::new());
            let epoch = std::time::Instant::now();
            for _ in 0..9 {
                let t0 = now_ns(epoch);
                for r in &batch {
                    black_box(Traj2d::new(black_box(r.s0), r.v0, r.s1, r.limits)).ok();
                }
                single.push((now_ns(epoch) - t0) / n as f64);
                let t0 = now_ns(epoch);
                for (c, o) in batch.chunks(64).zip(batched.chunks_mut(64)) {
                    run_2d_batched(c, o);
                }
                batch_ns.push((now_ns(epoch) - t0) / n as f64);
            }
            let median = |mut v: Vec<f64>| {
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            println!(
                "single {:.1} ns, batched {:.1} ns per trajectory (median of 9)",
                median(single),
                median(batch_ns)
            );
        }
        _ => panic!("mode: run, dump, dumpbatch, dump1d or time"),
    }
}
