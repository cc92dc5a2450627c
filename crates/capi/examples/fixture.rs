//! Writes the fixture the C and C++ tests compare against: inputs, and what the Rust API
//! (not the C ABI) returns for them. Run by `scripts/test-c.sh`:
//!
//! ```sh
//! cargo run -p sslplan-capi --example fixture -- target/capi/fixture.txt
//! ```
//!
//! Format: whitespace-separated tokens, read in order by `crates/capi/tests/c/fixture.h`.
//! Each section starts with its name and its counts; numbers are printed with Rust's
//! shortest round-trip representation, so the C side parses exactly the values written.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan_passing::grid::Grid;
use sslplan_passing::{Opponent, Rater, Rating, RatingParams, Score, Situation};
use sslplan_planner::{MoveRequest, TeamModel, TeamPlanner};
use sslplan_trajectory::{Composed2d, DVec2, Limits, Traj1d, Traj2d, TrajOrientation};
use sslplan_world::{BallSnapshot, Division, Field, RobotSnapshot, Team, WorldSnapshot};
use std::fmt::Write as _;

/// Trajectories per kind.
const CASES: usize = 40;
/// Sample times per trajectory (spread over and beyond its duration).
const SAMPLES: usize = 9;
/// Grid cell of the pass rating grid (m): 48 x 36 cells on Division A.
const GRID_CELL: f64 = 0.25;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: fixture OUTPUT_FILE")?;
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let mut out = String::new();
    traj2d(&mut out, &mut rng)?;
    traj1d(&mut out, &mut rng)?;
    orientation(&mut out, &mut rng)?;
    composed(&mut out, &mut rng)?;
    rating(&mut out, &mut rng)?;
    team(&mut out, &mut rng)?;
    if let Some(dir) = std::path::Path::new(&path).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&path, out)?;
    Ok(())
}

fn point(rng: &mut ChaCha8Rng) -> DVec2 {
    DVec2::new(rng.random_range(-6.0..6.0), rng.random_range(-4.5..4.5))
}

/// A start velocity: mostly within 3 m/s, sometimes above `vmax` (clamped or braked).
fn velocity(rng: &mut ChaCha8Rng) -> DVec2 {
    let speed = if rng.random_bool(0.2) {
        rng.random_range(3.0..5.0)
    } else {
        rng.random_range(0.0..3.0)
    };
    DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU)) * speed
}

fn limits(rng: &mut ChaCha8Rng) -> Result<Limits, Box<dyn std::error::Error>> {
    Ok(Limits::new(
        rng.random_range(1.0..4.0),
        rng.random_range(1.0..5.0),
    )?)
}

/// Sample times: before the start, across the duration, and after the end.
fn times(total: f64) -> [f64; SAMPLES] {
    std::array::from_fn(|k| (k as f64 - 1.0) / (SAMPLES as f64 - 3.0) * total)
}

fn traj2d(out: &mut String, rng: &mut ChaCha8Rng) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(out, "traj2d {CASES} {SAMPLES}")?;
    for i in 0..CASES {
        let (s0, v0, l) = (point(rng), velocity(rng), limits(rng)?);
        // One case already at its target.
        let s1 = if i == 0 { s0 } else { point(rng) };
        let t = Traj2d::new(s0, v0, s1, l)?;
        write_vecs(out, &[s0, v0, s1])?;
        writeln!(out, "{:?} {:?} {:?}", l.vmax, l.amax, t.total_time())?;
        for time in times(t.total_time()) {
            let s = t.state(time);
            write!(out, "{time:?} ")?;
            write_vecs(out, &[s.pos, s.vel, s.acc])?;
            writeln!(out)?;
        }
    }
    Ok(())
}

fn traj1d(out: &mut String, rng: &mut ChaCha8Rng) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(out, "traj1d {CASES} {SAMPLES}")?;
    for _ in 0..CASES {
        let (s0, s1, v0, l) = (
            rng.random_range(-6.0..6.0),
            rng.random_range(-6.0..6.0),
            velocity(rng).x,
            limits(rng)?,
        );
        let t = Traj1d::new(s0, v0, s1, l)?;
        writeln!(
            out,
            "{s0:?} {v0:?} {s1:?} {:?} {:?} {:?}",
            l.vmax,
            l.amax,
            t.total_time()
        )?;
        for time in times(t.total_time()) {
            let s = t.state(time);
            writeln!(out, "{time:?} {:?} {:?} {:?}", s.pos, s.vel, s.acc)?;
        }
    }
    Ok(())
}

fn orientation(out: &mut String, rng: &mut ChaCha8Rng) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(out, "orientation {CASES} {SAMPLES}")?;
    for _ in 0..CASES {
        // Angles beyond (-pi, pi] too: they are wrapped.
        let (s0, s1, v0) = (
            rng.random_range(-10.0..10.0),
            rng.random_range(-10.0..10.0),
            rng.random_range(-8.0..8.0),
        );
        let l = Limits::new(rng.random_range(5.0..15.0), rng.random_range(10.0..40.0))?;
        let t = TrajOrientation::new(s0, v0, s1, l)?;
        writeln!(
            out,
            "{s0:?} {v0:?} {s1:?} {:?} {:?} {:?}",
            l.vmax,
            l.amax,
            t.total_time()
        )?;
        for time in times(t.total_time()) {
            let s = t.state(time);
            writeln!(out, "{time:?} {:?} {:?} {:?}", s.pos, s.vel, s.acc)?;
        }
    }
    Ok(())
}

fn composed(out: &mut String, rng: &mut ChaCha8Rng) -> Result<(), Box<dyn std::error::Error>> {
    writeln!(out, "composed {CASES} {SAMPLES}")?;
    for _ in 0..CASES {
        let (s0, v0, s1, l) = (point(rng), velocity(rng), point(rng), limits(rng)?);
        let first = Traj2d::new(s0, v0, s1, l)?;
        let t_switch = rng.random_range(-0.2..1.2) * first.total_time();
        let (dest, l2) = (point(rng), limits(rng)?);
        let c = Composed2d::new(first, t_switch, dest, l2)?;
        write_vecs(out, &[s0, v0, s1])?;
        write!(out, "{:?} {:?} {t_switch:?} ", l.vmax, l.amax)?;
        write_vecs(out, &[dest])?;
        writeln!(
            out,
            "{:?} {:?} {:?} {:?}",
            l2.vmax,
            l2.amax,
            c.total_time(),
            c.t_switch()
        )?;
        for time in times(c.total_time()) {
            let s = c.state(time);
            write!(out, "{time:?} ")?;
            write_vecs(out, &[s.pos, s.vel, s.acc])?;
            writeln!(out)?;
        }
    }
    Ok(())
}

/// One situation (default parameters, Division A), rated at targets and on a grid.
fn rating(out: &mut String, rng: &mut ChaCha8Rng) -> Result<(), Box<dyn std::error::Error>> {
    let opponents: Vec<Opponent> = (0..6)
        .map(|_| Opponent {
            pos: point(rng),
            vel: velocity(rng),
        })
        .collect();
    let origin = point(rng);
    let situation = Situation {
        field: Division::DivisionA,
        origin,
        ours: Vec::new(),
        opponents: opponents.clone(),
        params: RatingParams::default(),
    };
    let rater = Rater::new(&situation)?;
    let targets: Vec<DVec2> = (0..CASES).map(|_| point(rng)).collect();
    writeln!(out, "rating {} {}", opponents.len(), targets.len())?;
    write_vecs(out, &[origin])?;
    writeln!(out)?;
    for o in &opponents {
        write_vecs(out, &[o.pos, o.vel])?;
        writeln!(out)?;
    }
    for &t in &targets {
        let r = rater.rate(t);
        write_vecs(out, &[t])?;
        writeln!(out, "{}", rating_values(&r))?;
    }
    let grid = Grid::over(&Field::of(Division::DivisionA), GRID_CELL)?;
    let mut cells = vec![Rating::default(); grid.len()];
    grid.rate_into(&rater, &mut cells);
    for score in [Score::SRgoal, Score::PPass] {
        let code = Score::ALL.iter().position(|&s| s == score).unwrap_or(0);
        writeln!(out, "grid {GRID_CELL:?} {code} {} {}", grid.nx, grid.ny)?;
        for r in &cells {
            writeln!(out, "{:?}", score.of(r))?;
        }
    }
    Ok(())
}

fn rating_values(r: &Rating) -> String {
    Score::ALL
        .iter()
        .map(|s| format!("{:?}", s.of(r)))
        .collect::<Vec<_>>()
        .join(" ")
}

fn write_vecs(out: &mut String, vs: &[DVec2]) -> std::fmt::Result {
    for v in vs {
        write!(out, "{:?} {:?} ", v.x, v.y)?;
    }
    Ok(())
}

/// Frames of the team planner section.
const FRAMES: usize = 3;

/// Blue plans four robots (one with an orientation and its own limits, one with a
/// priority) and one it does not see, among four yellow robots and the ball, for three
/// frames 0.05 s apart (the planner keeps its state between them). Sequential planning,
/// like the C and C++ tests.
fn team(out: &mut String, rng: &mut ChaCha8Rng) -> Result<(), Box<dyn std::error::Error>> {
    let mut world = WorldSnapshot::new(0.0, Field::of(Division::DivisionA));
    for id in 0..4 {
        world
            .robots
            .push(RobotSnapshot::at_rest(Team::Blue, id, point(rng)).with_vel(velocity(rng) / 3.0));
        world.robots.push(
            RobotSnapshot::at_rest(Team::Yellow, id, point(rng)).with_vel(velocity(rng) / 3.0),
        );
    }
    world.ball = Some(BallSnapshot {
        pos: point(rng),
        vel: velocity(rng),
    });
    let mut requests: Vec<MoveRequest> =
        (0..4).map(|id| MoveRequest::new(id, point(rng))).collect();
    requests[1] = requests[1]
        .with_orientation(2.5)
        .with_limits(Limits::new(2.0, 2.5)?);
    requests[2] = requests[2].with_priority(7);
    requests.push(MoveRequest::new(9, point(rng)));
    let mut planner = TeamPlanner::new(Team::Blue, TeamModel::default())?;
    planner.set_parallel(false);
    writeln!(out, "team {FRAMES} {} {SAMPLES}", requests.len())?;
    for frame in 0..FRAMES {
        world.time = frame as f64 * 0.05;
        let ball = world.ball.ok_or("ball")?;
        writeln!(out, "frame {:?} {}", world.time, world.robots.len())?;
        write_vecs(out, &[ball.pos, ball.vel])?;
        writeln!(out)?;
        for r in &world.robots {
            write!(out, "{} {} ", (r.team == Team::Yellow) as u32, r.id)?;
            write_vecs(out, &[r.pos, r.vel])?;
            writeln!(out, "{:?} {:?}", r.orientation, r.angular_vel)?;
        }
        for q in &requests {
            // id, dest, orientation (or "-"), limits (or "-"), priority (or "-")
            write!(out, "{} ", q.id)?;
            write_vecs(out, &[q.dest])?;
            match q.orientation {
                Some(o) => write!(out, "{o:?} ")?,
                None => write!(out, "- ")?,
            }
            match q.limits {
                Some(l) => write!(out, "{:?} {:?} ", l.vmax, l.amax)?,
                None => write!(out, "- - ")?,
            }
            match q.priority {
                Some(p) => writeln!(out, "{p}")?,
                None => writeln!(out, "-")?,
            }
        }
        for p in planner.plan(&world, &requests) {
            let Ok(r) = &p.result else {
                writeln!(out, "{} err", p.id)?;
                continue;
            };
            let c = &r.trajectory;
            writeln!(out, "{} ok {:?} {:?}", p.id, c.total_time(), c.t_switch())?;
            for time in times(c.total_time()) {
                let s = c.state(time);
                write!(out, "{time:?} ")?;
                write_vecs(out, &[s.pos, s.vel, s.acc])?;
                writeln!(out)?;
            }
            match p.orientation {
                Some(o) => {
                    let s = o.state(0.5 * o.total_time());
                    writeln!(
                        out,
                        "orientation {:?} {:?} {:?}",
                        o.total_time(),
                        s.pos,
                        s.vel
                    )?
                }
                None => writeln!(out, "orientation -")?,
            }
        }
    }
    Ok(())
}
