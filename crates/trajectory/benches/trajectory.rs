//! Criterion benches: 1D and 2D generation (single calls and batched), sampling,
//! composition, and the plain 60-step bisection over alpha as a baseline in the same run.
//! Each iteration handles a batch of requests from `sslplan_traj_testkit` (the `Field`
//! workload: positions uniform in the 12 x 9 m field, start speed up to 3 m/s, vmax 3 m/s,
//! amax 3 m/s^2, seed 2019); the throughput is in trajectories (or samples).
//!
//! Short run: `cargo bench -p sslplan-trajectory -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sslplan_traj_testkit::{bisection_2d, requests, Request, Workload};
use sslplan_trajectory::{Composed2d, Request2d, Traj1d, Traj2d, TrajError};
use std::hint::black_box;

const BATCH: usize = 1024;

fn benches(c: &mut Criterion) {
    let reqs = requests(BATCH, 2019, Workload::Field);
    let batch: Vec<Request2d> = reqs.iter().map(Request::request2d).collect();
    let mut out = vec![
        Err(TrajError::NonFinite {
            name: "",
            value: 0.0
        });
        BATCH
    ];
    let trajs: Vec<Traj2d> = reqs
        .iter()
        .map(|r| Traj2d::new(r.s0, r.v0, r.s1, r.limits).unwrap())
        .collect();
    let mut g = c.benchmark_group("trajectory");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("1d_generation", |b| {
        b.iter(|| {
            for r in &reqs {
                black_box(Traj1d::new(black_box(r.s0.x), r.v0.x, r.s1.x, r.limits).ok());
            }
        })
    });
    g.bench_function("2d_generation", |b| {
        b.iter(|| {
            for r in &reqs {
                black_box(Traj2d::new(black_box(r.s0), r.v0, r.s1, r.limits).ok());
            }
        })
    });
    g.bench_function("2d_generation_batched", |b| {
        b.iter(|| {
            Traj2d::new_batch(black_box(&batch), &mut out);
            black_box(&out);
        })
    });
    g.bench_function("2d_sample", |b| {
        b.iter(|| {
            for (t, r) in trajs.iter().zip(&reqs) {
                black_box(t.state(black_box(r.frac * 1.1 * t.total_time())));
            }
        })
    });
    g.bench_function("composition", |b| {
        b.iter(|| {
            for (t, r) in trajs.iter().zip(&reqs) {
                let ts = black_box(r.frac * t.total_time());
                black_box(Composed2d::new(*t, ts, r.s0, r.limits).ok());
            }
        })
    });
    g.bench_function("2d_bisection_baseline", |b| {
        b.iter(|| {
            for r in &reqs {
                black_box(bisection_2d(black_box(r.s0), r.v0, r.s1, r.limits));
            }
        })
    });
    g.finish();
}

criterion_group!(trajectory, benches);
criterion_main!(trajectory);
