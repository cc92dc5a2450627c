//! Rating the full Division A field at 5 cm (240 x 180 cells) with 11 opponents.
//! `cargo bench -p sslplan-passing --bench rating`

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use sslplan_passing::{Grid, PassMode, Rater, Rating, RatingParams};
use sslplan_world::{DVec2, Field};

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

fn bench(c: &mut Criterion) {
    let grid = Grid::over(&Field::DIVISION_A, 0.05).unwrap();
    let mut out = vec![Rating::default(); grid.len()];
    let corridor = rater(PassMode::Corridor);
    let mut g = c.benchmark_group("rate_grid_240x180_11opp");
    g.sample_size(30);
    g.bench_function("corridor_one_core", |b| {
        b.iter(|| grid.rate_into(&corridor, &mut out))
    });
    g.bench_function("corridor_all_cores", |b| {
        b.iter(|| grid.rate_into_par(&corridor, &mut out))
    });
    let reach = rater(PassMode::ReachTime);
    g.sample_size(10);
    g.bench_function("reach_time_one_core", |b| {
        b.iter(|| grid.rate_into(&reach, &mut out))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
