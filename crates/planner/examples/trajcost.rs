//! Micro timing of trajectory generation (development aid).
use sslplan_trajectory::{Composed2d, Limits, Traj1d, Traj2d};
use sslplan_world::DVec2;
use std::time::Instant;
fn main() {
    let l = Limits::new(3.0, 3.0).unwrap();
    let n = 200_000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let f = i as f64 * 1e-5;
        let t = Traj2d::new(
            DVec2::new(f, 0.3),
            DVec2::new(1.0, -0.5 + f),
            DVec2::new(3.0, 2.0 - f),
            l,
        )
        .unwrap();
        acc += t.total_time();
    }
    println!(
        "Traj2d::new {:.1} ns",
        t0.elapsed().as_secs_f64() * 1e9 / n as f64
    );
    let t0 = Instant::now();
    for i in 0..n {
        let f = i as f64 * 1e-5;
        let t = Traj1d::new(f, 1.0, 3.0, l).unwrap();
        acc += t.total_time();
    }
    println!(
        "Traj1d::new {:.1} ns",
        t0.elapsed().as_secs_f64() * 1e9 / n as f64
    );
    let tr = Traj2d::new(
        DVec2::new(0.0, 0.3),
        DVec2::new(1.0, -0.5),
        DVec2::new(3.0, 2.0),
        l,
    )
    .unwrap();
    let c = Composed2d::new(tr, 0.4, DVec2::new(-1.0, 1.0), l).unwrap();
    let t0 = Instant::now();
    for i in 0..n {
        acc += c.position(i as f64 * 1e-5).x;
    }
    println!(
        "Composed2d::position {:.1} ns",
        t0.elapsed().as_secs_f64() * 1e9 / n as f64
    );
    println!("{acc}");
}
