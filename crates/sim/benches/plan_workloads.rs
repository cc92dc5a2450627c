//! The workloads of `sslplan bench plan` under criterion (wall-clock per whole run, so
//! the simulator's own work counts too): the first random constellations, `rows` cut to
//! its first second, and the scenario files, each with the baseline and the default
//! planner.
//!
//! `cargo bench -p sslplan-sim --bench plan_workloads`

use criterion::{criterion_group, criterion_main, Criterion};
use sslplan_sim::bench::{random, rows, run_with, variants};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_workloads");
    g.sample_size(10);
    g.warm_up_time(std::time::Duration::from_millis(500));
    g.measurement_time(std::time::Duration::from_secs(3));
    let random4 = random(4);
    let mut rows1 = rows(1);
    rows1[0].time_limit_s = 1.0;
    let mut workloads = vec![
        ("random_4_runs".to_string(), random4),
        ("rows_1s".into(), rows1),
    ];
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let files =
        sslplan_sim::bench::scenario_files(std::path::Path::new(dir)).expect("the scenario files");
    workloads.extend(files.into_iter().map(|(n, s)| (n, vec![s])));
    for (name, scenarios) in &workloads {
        for (variant, team) in variants() {
            g.bench_function(format!("{name}/{variant}"), |b| {
                b.iter(|| {
                    for s in scenarios {
                        black_box(run_with(s, team));
                    }
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
