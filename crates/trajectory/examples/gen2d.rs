//! A small driver for instruction counts and output comparisons of 2D generation.
//!
//! * `gen2d run [N]`: generates `N` (default 20,000) random 2D trajectories from the
//!   `sslplan bench traj` distribution (positions uniform in the 12 x 9 m field, start speed
//!   up to 3 m/s, vmax 3 m/s, amax 3 m/s^2, seed 2019) inside `run_2d`, then `N`
//!   compositions inside `run_compose`. Count instructions with
//!   `valgrind --tool=callgrind --toggle-collect='*run_2d*' target/release/examples/gen2d run`.
//! * `gen2d dump [N] [wide]`: prints one line per request (total time, both axis times and
//!   alpha, round-trip exact, and a hash of every part) to compare two builds; `wide` draws from a wider distribution
//!   (positions in 40 x 40 m, start speed up to 6 m/s, random limits).
//! * `gen2d dump1d [N] [wide]`: the same for 1D trajectories (the x axes, full limits).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan_trajectory::{Composed2d, DVec2, Limits, Traj1d, Traj2d};
use std::hint::black_box;

#[derive(Clone, Copy)]
struct Request {
    s0: DVec2,
    v0: DVec2,
    s1: DVec2,
    limits: Limits,
    frac: f64,
}

fn requests(n: usize, wide: bool) -> Vec<Request> {
    let mut rng = ChaCha8Rng::seed_from_u64(2019);
    (0..n)
        .map(|_| {
            let (w, h, vmax_speed) = if wide {
                (20.0, 20.0, 6.0)
            } else {
                (6.0, 4.5, 3.0)
            };
            let s0 = DVec2::new(rng.random_range(-w..w), rng.random_range(-h..h));
            let s1 = DVec2::new(rng.random_range(-w..w), rng.random_range(-h..h));
            let speed = rng.random_range(0.0..vmax_speed);
            let dir = rng.random_range(0.0..std::f64::consts::TAU);
            let limits = if wide {
                Limits::new(rng.random_range(0.1..8.0), rng.random_range(0.1..10.0)).unwrap()
            } else {
                Limits::new(3.0, 3.0).unwrap()
            };
            Request {
                s0,
                v0: DVec2::from_angle(dir) * speed,
                s1,
                limits,
                frac: rng.random_range(0.0..1.0),
            }
        })
        .collect()
}

#[inline(never)]
fn run_2d(reqs: &[Request], out: &mut Vec<Traj2d>) {
    for r in reqs {
        out.push(black_box(
            Traj2d::new(black_box(r.s0), r.v0, r.s1, r.limits).unwrap(),
        ));
    }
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

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("run", String::as_str);
    let n = args.get(2).map_or(20_000, |s| s.parse().expect("N"));
    let wide = args.get(3).is_some_and(|s| s == "wide");
    let reqs = requests(n, wide);
    let mut out = Vec::with_capacity(n);
    run_2d(&reqs, &mut out);
    match mode {
        "run" => {
            let sum = run_compose(&reqs, &out);
            let total: f64 = out.iter().map(Traj2d::total_time).sum();
            println!("{n} trajectories, total time {total:.6} s, compositions {sum:.6} s");
        }
        "dump" => {
            for t in &out {
                // Every bit of both axes' parts, folded into one number.
                let mut h: u64 = 0;
                for p in t.x().parts().iter().chain(t.y().parts()) {
                    for v in [p.t_start, p.s, p.v, p.a] {
                        h = (h.rotate_left(5) ^ v.to_bits()).wrapping_mul(0x100_0000_01b3);
                    }
                }
                println!(
                    "{:?} {:?} {:?} {:?} {h:016x}",
                    t.total_time(),
                    t.x().total_time(),
                    t.y().total_time(),
                    t.alpha()
                );
            }
        }
        "dump1d" => {
            // The x axis of each request as a 1D trajectory with the full limits.
            for r in &reqs {
                let t = Traj1d::new(r.s0.x, r.v0.x, r.s1.x, r.limits).unwrap();
                let mut h: u64 = 0;
                for p in t.parts() {
                    for v in [p.t_start, p.s, p.v, p.a] {
                        h = (h.rotate_left(5) ^ v.to_bits()).wrapping_mul(0x100_0000_01b3);
                    }
                }
                println!("{:?} {h:016x}", t.total_time());
            }
        }
        _ => panic!("mode: run, dump or dump1d"),
    }
}
