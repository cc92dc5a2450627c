//! Criterion benches: 1D and 2D generation, sampling, composition, and the plain 60-step
//! bisection over alpha as a baseline in the same run. Each iteration handles a batch of
//! random requests (positions uniform in the 12 x 9 m field, start speed up to 3 m/s,
//! vmax 3 m/s, amax 3 m/s^2, fixed seed); the throughput is in trajectories (or samples).
//!
//! Short run: `cargo bench -p sslplan-trajectory -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan_trajectory::{Composed2d, DVec2, Limits, Traj1d, Traj2d};
use std::hint::black_box;

const BATCH: usize = 1024;

struct Request {
    s0: DVec2,
    v0: DVec2,
    s1: DVec2,
    frac: f64,
}

fn requests() -> Vec<Request> {
    let mut rng = ChaCha8Rng::seed_from_u64(2019);
    let field =
        |rng: &mut ChaCha8Rng| DVec2::new(rng.random_range(-6.0..6.0), rng.random_range(-4.5..4.5));
    (0..BATCH)
        .map(|_| {
            let s0 = field(&mut rng);
            let s1 = field(&mut rng);
            let speed = rng.random_range(0.0..3.0);
            let dir = rng.random_range(0.0..std::f64::consts::TAU);
            Request {
                s0,
                v0: DVec2::from_angle(dir) * speed,
                s1,
                frac: rng.random_range(0.0..1.0),
            }
        })
        .collect()
}

/// The baseline: alpha by plain 60-step bisection on the time difference.
fn bisection_2d(r: &Request, l: Limits) -> f64 {
    let axis = |s0: f64, v0: f64, s1: f64, share: f64| {
        let share = share.max(1e-12);
        let l = Limits::new(l.vmax * share, l.amax * share).unwrap();
        Traj1d::new_unclamped(s0, v0, s1, l).unwrap().total_time()
    };
    let diff = |alpha: f64| {
        let (sin, cos) = alpha.sin_cos();
        axis(r.s0.x, r.v0.x, r.s1.x, cos) - axis(r.s0.y, r.v0.y, r.s1.y, sin)
    };
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if diff(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

fn benches(c: &mut Criterion) {
    let l = Limits::new(3.0, 3.0).unwrap();
    let reqs = requests();
    let trajs: Vec<Traj2d> = reqs
        .iter()
        .map(|r| Traj2d::new(r.s0, r.v0, r.s1, l).unwrap())
        .collect();
    let mut g = c.benchmark_group("trajectory");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("1d_generation", |b| {
        b.iter(|| {
            for r in &reqs {
                black_box(Traj1d::new(black_box(r.s0.x), r.v0.x, r.s1.x, l).ok());
            }
        })
    });
    g.bench_function("2d_generation", |b| {
        b.iter(|| {
            for r in &reqs {
                black_box(Traj2d::new(black_box(r.s0), r.v0, r.s1, l).ok());
            }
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
                black_box(Composed2d::new(*t, black_box(r.frac * t.total_time()), r.s0, l).ok());
            }
        })
    });
    g.bench_function("2d_bisection_baseline", |b| {
        b.iter(|| {
            for r in &reqs {
                black_box(bisection_2d(black_box(r), l));
            }
        })
    });
    g.finish();
}

criterion_group!(trajectory, benches);
criterion_main!(trajectory);
