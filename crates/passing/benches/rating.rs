//! Rating the full Division A field at 5 cm (240 x 180 cells) with 11 opponents.
//! `cargo bench -p sslplan-passing --bench rating`
//!
//! The one-core figures are measured twice: in wall-clock time and in this thread's CPU time
//! (`CLOCK_THREAD_CPUTIME_ID`), which other processes on a shared machine do not inflate.
//! The all-cores figure is wall-clock time.

use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use sslplan_passing::{Grid, PassMode, Rater, Rating, RatingParams};
use sslplan_world::{DVec2, Field};

/// CPU time consumed by the calling thread.
struct ThreadCpuTime;

fn thread_cpu_now() -> Duration {
    Duration::from_nanos(sslplan_world::cputime::thread_cpu_ns().unwrap_or(0))
}

struct MillisFormatter;

impl ValueFormatter for MillisFormatter {
    fn scale_values(&self, _typical: f64, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v /= 1e6);
        "ms (thread CPU)"
    }
    fn scale_throughputs(&self, _t: f64, _th: &Throughput, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v /= 1e6);
        "ms (thread CPU)"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for ThreadCpuTime {
    type Intermediate = Duration;
    type Value = Duration;
    fn start(&self) -> Duration {
        thread_cpu_now()
    }
    fn end(&self, start: Duration) -> Duration {
        thread_cpu_now().saturating_sub(start)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &MillisFormatter
    }
}

fn rater(mode: PassMode) -> Rater {
    let field = Field::DIVISION_A;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let opponents: Vec<(DVec2, DVec2)> = (0..11)
        .map(|_| {
            let p = DVec2::new(rng.random_range(-5.5..5.5), rng.random_range(-4.0..4.0));
            let v = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            (p, v)
        })
        .collect();
    let params = RatingParams {
        pass_mode: mode,
        ..RatingParams::default()
    };
    Rater::from_parts(field, DVec2::new(-1.0, 0.5), &opponents, params).unwrap()
}

fn one_core<M: Measurement>(g: &mut BenchmarkGroup<'_, M>, name: &str, mode: PassMode) {
    let grid = Grid::over(&Field::DIVISION_A, 0.05).unwrap();
    let mut out = vec![Rating::default(); grid.len()];
    let r = rater(mode);
    g.bench_function(name, |b| b.iter(|| grid.rate_into(&r, &mut out)));
}

fn wall(c: &mut Criterion) {
    let grid = Grid::over(&Field::DIVISION_A, 0.05).unwrap();
    let mut out = vec![Rating::default(); grid.len()];
    let corridor = rater(PassMode::Corridor);
    let mut g = c.benchmark_group("rate_grid_240x180_11opp");
    g.sample_size(30);
    one_core(&mut g, "corridor_one_core_wall", PassMode::Corridor);
    g.bench_function("corridor_all_cores_wall", |b| {
        b.iter(|| grid.rate_into_par(&corridor, &mut out))
    });
    g.sample_size(10);
    one_core(&mut g, "reach_time_one_core_wall", PassMode::ReachTime);
    g.finish();
}

fn cpu(c: &mut Criterion<ThreadCpuTime>) {
    let mut g = c.benchmark_group("rate_grid_240x180_11opp");
    g.sample_size(30);
    one_core(&mut g, "corridor_one_core_cpu", PassMode::Corridor);
    g.sample_size(10);
    one_core(&mut g, "reach_time_one_core_cpu", PassMode::ReachTime);
    g.finish();
}

criterion_group!(wall_benches, wall);
criterion_group! {
    name = cpu_benches;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = cpu
}
criterion_main!(wall_benches, cpu_benches);
