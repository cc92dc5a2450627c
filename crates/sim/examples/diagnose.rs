//! Prints robot 0's planning calls of one `random` run, tick by tick, for diagnosing the
//! planner: `cargo run --release -p sslplan-sim --example diagnose -- SEED [EVERY_N_TICKS]`.

use sslplan_sim::scenario;
use sslplan_sim::{Sim, SimConfig};

fn main() {
    let mut args = std::env::args().skip(1);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(0);
    let every: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let s = scenario::random(seed);
    let mut sim = Sim::new(&s, SimConfig::default(), seed);
    let mut tick = 0usize;
    while !sim.finished() {
        if tick % every == 0 {
            let b = sim.bodies()[0];
            if let Some((r, cands, _)) = sim.debug_plan(0) {
                println!(
                    "t={:6.2} pos=({:6.2},{:6.2}) v=({:5.2},{:5.2}) kind={:?} idest={:?} t_sw={:.2} T={:.2} P={:.2} coll={:?} {:?} safety={:?} cands={}",
                    sim.time(),
                    b.pos.x,
                    b.pos.y,
                    b.vel.x,
                    b.vel.y,
                    r.kind,
                    r.intermediate_destination.map(|p| (
                        (p.x * 100.0).round() / 100.0,
                        (p.y * 100.0).round() / 100.0
                    )),
                    r.t_switch,
                    r.trajectory.total_time(),
                    r.penalty.total,
                    r.collision.first_collision_time,
                    r.collision.first_collision_kind,
                    r.safety,
                    cands.len()
                );
            }
        }
        sim.step();
        tick += 1;
    }
    let res = sim.result();
    println!(
        "end t={:.2} reached={:?} contacts={} final distance {:.3}",
        res.end_time, res.reach_times[0], res.events.contacts, res.final_distance[0]
    );
}
