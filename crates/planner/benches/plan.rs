//! Planning calls on fixed crowded constellations (32 robots, ball, defense area, robot 0
//! from one corner of the half to the opposite one) and on the wall.
//!
//! `cargo bench -p sslplan-planner --bench plan`

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use sslplan_planner::{ObstacleSet, PlanRequest, Planner};
use sslplan_trajectory::Limits;
use sslplan_world::constellation::{random, wall, Constellation};
use sslplan_world::DVec2;
use std::hint::black_box;

const SEEDS: [u64; 8] = [0, 1, 2, 3, 4, 5, 6, 7];

fn limits() -> Limits {
    Limits::new(3.0, 3.0).expect("valid limits")
}

/// A warmed-up planner and the first request of a constellation.
fn first_frame(c: &Constellation) -> (Planner, ObstacleSet, PlanRequest) {
    let mut set = ObstacleSet::with_capacity(40);
    constellation_obstacles(c, &mut set);
    let req = PlanRequest::new(0, c.start, DVec2::ZERO, c.dest, limits()).at_time(0.0);
    let mut planner = Planner::default();
    planner.plan(&req, &set).expect("plan");
    planner.reset();
    (planner, set, req)
}

/// Robot 0 follows its plan for `frames` frames at 100 Hz.
fn replay(c: &Constellation, set: &ObstacleSet, planner: &mut Planner, frames: usize) -> f64 {
    planner.reset();
    let (mut pos, mut vel) = (c.start, DVec2::ZERO);
    let mut sum = 0.0;
    for k in 0..frames {
        let req = PlanRequest::new(0, pos, vel, c.dest, limits()).at_time(k as f64 * 0.01);
        let r = planner.plan(&req, set).expect("plan");
        sum += r.penalty.total;
        let s = r.trajectory.state(0.01);
        pos = s.pos;
        vel = s.vel;
    }
    sum
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    g.warm_up_time(std::time::Duration::from_millis(500));
    g.measurement_time(std::time::Duration::from_secs(2));

    // The first call of a run: robot 0 at rest in the corner, no previous plan (a search).
    let frames: Vec<_> = SEEDS.iter().map(|&s| first_frame(&random(s))).collect();
    g.bench_function("random_first_call_8_constellations", |b| {
        b.iter_batched_ref(
            || frames.iter().map(|(p, _, _)| p.clone()).collect::<Vec<_>>(),
            |planners| {
                for (p, (_, set, req)) in planners.iter_mut().zip(&frames) {
                    black_box(p.plan(req, set).expect("plan"));
                }
            },
            BatchSize::SmallInput,
        )
    });

    // A whole run, 500 frames (5 s), per iteration: time / 500 is the mean per call.
    let c0 = random(0);
    let (mut planner, set, _) = first_frame(&c0);
    g.bench_function("random_seed0_replay_500_frames", |b| {
        b.iter(|| black_box(replay(&c0, &set, &mut planner, 500)))
    });

    let w = wall();
    let (wp, wset, wreq) = first_frame(&w);
    g.bench_function("wall_first_call", |b| {
        b.iter_batched_ref(
            || wp.clone(),
            |p| black_box(p.plan(&wreq, &wset).expect("plan")),
            BatchSize::SmallInput,
        )
    });
    let (mut wp2, _, _) = first_frame(&w);
    g.bench_function("wall_replay_500_frames", |b| {
        b.iter(|| black_box(replay(&w, &wset, &mut wp2, 500)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

/// The obstacles robot 0 plans against in `c`: the team planner's builder on the
/// constellation's snapshot.
fn constellation_obstacles(c: &sslplan_world::constellation::Constellation, set: &mut ObstacleSet) {
    let model = sslplan_planner::TeamModel::default();
    let mut w = c.snapshot();
    w.robots.remove(0); // robot 0 plans; independent checks need no obstacle of its own
    sslplan_planner::team::build_obstacles(&model, sslplan_world::Team::Blue, &w, &[], set);
}
