//! Replays planning frame by frame on the benchmark constellations, robot 0 following its
//! plan exactly at 100 Hz, and prints per-call timing, trajectories per call, reach times
//! and contacts.
//!
//! `cargo run --release -p sslplan-planner --example replay -- random 100 0`
//! `cargo run --release -p sslplan-planner --example replay -- wall 1`

use sslplan_planner::team::{build_obstacles, TeamModel};
use sslplan_planner::{ObstacleSet, PlanRequest, Planner, PlannerParams};
use sslplan_world::constellation::{random, wall, Constellation, Side};
use sslplan_world::{DVec2, Limits, Team, ROBOT_RADIUS};
use std::time::Instant;

/// The obstacles of a constellation for robot 0: the team planner's builder on the
/// constellation's snapshot, with the team model's numbers overridable from the environment.
pub fn obstacles(c: &Constellation, set: &mut ObstacleSet) {
    let mut m = TeamModel::default();
    m.defense_area_margin = env("DEF_MARGIN", m.defense_area_margin);
    m.own_standing_margin = env("OWN_MARGIN", m.own_standing_margin);
    m.opponent.acc = env("OPP_ACC", m.opponent.acc);
    m.opponent.horizon = env("OPP_HORIZON", m.opponent.horizon);
    m.opponent.radius = env("OPP_RADIUS", m.opponent.radius);
    m.defense_areas = c.defense_area.is_some();
    build_obstacles(&m, Team::Blue, &c.snapshot(), &[], set);
}

/// CPU time of this thread (s): not inflated when other processes preempt us.
fn thread_cpu_time() -> f64 {
    sslplan_world::cputime::thread_cpu_time().unwrap_or(0.0)
}

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scenario = args.get(1).map(String::as_str).unwrap_or("random");
    let runs: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let seed0: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    let limits = Limits::new(3.0, 3.0).unwrap();
    let dt = 0.01;
    let time_limit = 30.0;
    let mut set = ObstacleSet::with_capacity(40);
    // Thread CPU time by default (the machine is shared); WALL=1 for the monotonic clock.
    let use_wall = std::env::var("WALL").is_ok();
    let (mut calls, mut sum_ms, mut sum_run_max, mut worst) = (0u64, 0.0, 0.0, 0.0f64);
    let mut trajs = 0u64;
    let mut max_trajs = 0u32;
    let (mut cands, mut pruned, mut steps, mut checks, mut searches) =
        (0u64, 0u64, 0u64, 0u64, 0u64);
    let (mut reached, mut reach_sum, mut reach_min, mut reach_max) = (0u64, 0.0, f64::MAX, 0.0f64);
    let mut contacts = 0u64;
    let mut defense_entries = 0u64;
    let mut slow = Vec::new();
    for run in 0..runs {
        let c = match scenario {
            "wall" => wall(),
            _ => random(seed0 + run),
        };
        obstacles(&c, &mut set);
        let mut params = PlannerParams::default();
        params.collision_lookahead = env("LOOKAHEAD", params.collision_lookahead);
        params.hysteresis_bonus = env("BONUS", params.hysteresis_bonus);
        params.previous_collision_grace = env("GRACE", params.previous_collision_grace);
        params.collision_penalty = env("COLLISION_PENALTY", params.collision_penalty);
        params.committed_collision_time = env("COMMIT", params.committed_collision_time);
        params.direct_continuation_grace = env(
            "DIRECT_GRACE",
            params.direct_continuation_grace as u8 as f64,
        ) != 0.0;
        let mut planner = Planner::new(params);
        let mut checker = Planner::new(PlannerParams::default());
        let check = std::env::var("CHECK").is_ok();
        let (mut pos, mut vel) = (c.start, DVec2::ZERO);
        let mut t = 0.0;
        let mut run_max = 0.0f64;
        let mut in_contact = false;
        let mut reached_at = None;
        let mut path: Vec<(DVec2, bool)> = Vec::new();
        while t < time_limit {
            let req = PlanRequest::new(0, pos, vel, c.dest, limits).at_time(t);
            let planner_before = Before(planner.clone());
            let t0 = Instant::now();
            let c0 = thread_cpu_time();
            let res = planner.plan(&req, &set).expect("plan");
            let cpu_ms = (thread_cpu_time() - c0) * 1e3;
            let wall_ms = t0.elapsed().as_secs_f64() * 1e3;
            let ms = if use_wall { wall_ms } else { cpu_ms };
            calls += 1;
            sum_ms += ms;
            run_max = run_max.max(ms);
            trajs += res.counters.trajectories_generated as u64;
            max_trajs = max_trajs.max(res.counters.trajectories_generated);
            cands += res.counters.candidates as u64;
            pruned += res.counters.candidates_pruned as u64;
            steps += res.counters.steps as u64;
            checks += res.counters.collision_checks as u64;
            searches += (res.counters.candidates > 1) as u64;
            if std::env::var("TRACE").is_ok() {
                println!(
                    "t {t:.2} pos ({:.2},{:.2}) v {:.2} kind {:?} pen {:.2} tt {:.2} col {:.2} fc {:.2} front {:.2} far {:.2} imd {:?} ts {:.2} cands {}",
                    pos.x, pos.y, vel.length(), res.kind, res.penalty.total, res.penalty.total_time,
                    res.penalty.collision, res.penalty.first_collision, res.penalty.front_collision,
                    res.penalty.far_collision, res.intermediate_destination.map(|p| ((p.x * 100.0).round() / 100.0, (p.y * 100.0).round() / 100.0)),
                    res.t_switch, res.counters.candidates
                );
            }
            if check {
                let full = checker.plan(&req.with_debug(true), &set).expect("plan");
                if full.trajectory != res.trajectory {
                    println!(
                        "MISMATCH run {run} t {t:.2}: pruned {:?} {:.4} / full {:?} {:.4}",
                        res.kind, res.penalty.total, full.kind, full.penalty.total
                    );
                    println!("  {:?}\n  {:?}", res.trajectory, full.trajectory);
                    println!(
                        "  start {:?} {:?} / {:?} {:?} reset {} {}",
                        res.start_pos,
                        res.start_vel,
                        full.start_pos,
                        full.start_vel,
                        res.state_reset,
                        full.state_reset
                    );
                }
            }
            if let Some(at) = std::env::var("DEBUG_AT")
                .ok()
                .and_then(|s| s.parse::<f64>().ok())
            {
                if (t - at).abs() < 0.005 {
                    let mut copy = planner.clone();
                    // Re-plan the same frame from the state before this call.
                    let _ = &mut copy;
                    for c in planner_before.debug_candidates_of(&req, &set) {
                        println!("  {:?} imd ({:.2},{:.2}) ts {:.3} pen {:.3} tt {:.3} col {} fc {:?} front {:.2}",
                            c.kind, c.intermediate_destination.x, c.intermediate_destination.y, c.t_switch,
                            c.penalty.total, c.penalty.total_time, c.penalty.collision, c.collision.first_collision_time, c.collision.front_collision_duration);
                    }
                }
            }
            path.push((pos, res.kind != sslplan_planner::CandidateKind::Direct));
            let s = res.trajectory.state(dt);
            pos = s.pos;
            vel = s.vel;
            t += dt;
            let touching = c.robots[1..]
                .iter()
                .any(|r| r.pos.distance(pos) < 2.0 * ROBOT_RADIUS);
            if touching && !in_contact {
                contacts += 1;
                println!("run {run}: contact at t {t:.2} pos {pos:?}");
            }
            in_contact = touching;
            if let Some(d) = c.defense_area {
                if d.grown(ROBOT_RADIUS).contains(pos) {
                    defense_entries += 1;
                }
            }
            if pos.distance(c.dest) < 0.05 && vel.length() < 0.1 {
                reached_at = Some(t);
                break;
            }
        }
        if let Ok(file) = std::env::var("PNG") {
            write_png(&file, &c, &path);
        }
        sum_run_max += run_max;
        worst = worst.max(run_max);
        if run_max > 2.0 {
            slow.push(run);
        }
        match reached_at {
            Some(rt) => {
                if std::env::var("VERBOSE").is_ok() {
                    println!("run {run}: {rt:.2} s");
                }
                reached += 1;
                reach_sum += rt;
                reach_min = reach_min.min(rt);
                reach_max = reach_max.max(rt);
                if rt > 7.0 {
                    println!("run {run}: slow reach {rt:.2} s");
                }
            }
            None => println!("run {run}: not reached, at {pos:?}"),
        }
    }
    if reached > 0 {
        println!(
            "{scenario}: {runs} runs, reached {reached}, reach min/avg/max {:.2}/{:.2}/{:.2} s, contacts {contacts}, defense entries {defense_entries}",
            reach_min,
            reach_sum / reached as f64,
            reach_max
        );
    } else {
        println!(
            "{scenario}: {runs} runs, reached 0, contacts {contacts}, defense entries {defense_entries}"
        );
    }
    println!(
        "planning per call ({}): avg {:.4} ms, avg of run max {:.3} ms, worst {:.3} ms over {calls} calls; trajectories/call avg {:.1} max {max_trajs}",
        if use_wall { "wall clock" } else { "thread CPU time" },
        sum_ms / calls as f64,
        sum_run_max / runs as f64,
        worst,
        trajs as f64 / calls as f64
    );
    let n = calls as f64;
    println!(
        "per call: candidates {:.1}, pruned {:.1}, steps {:.1}, checks {:.1}; searching calls {:.1} %",
        cands as f64 / n,
        pruned as f64 / n,
        steps as f64 / n,
        checks as f64 / n,
        100.0 * searches as f64 / n
    );
    if !slow.is_empty() {
        println!("runs with a call above 2 ms: {slow:?}");
    }
}

/// The planner as it was before a call, to replay that call with the debug record.
struct Before(Planner);

impl Before {
    fn debug_candidates_of(
        &self,
        req: &PlanRequest,
        set: &ObstacleSet,
    ) -> Vec<sslplan_planner::DebugCandidate> {
        let mut p = self.0.clone();
        p.plan(&req.with_debug(true), set).expect("plan");
        p.debug_candidates().to_vec()
    }
}

/// Draws the constellation and the executed path as PNG (1 m = 80 px): own robots yellow,
/// opponents blue, obstacle radius grey, path green where direct and red while searching.
fn write_png(file: &str, c: &Constellation, path: &[(DVec2, bool)]) {
    use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};
    let scale = 80.0f32;
    let (w, h) = (6.4f32 * scale, 9.4f32 * scale);
    let Some(mut pm) = Pixmap::new(w as u32, h as u32) else {
        return;
    };
    pm.fill(Color::WHITE);
    let tx = |p: DVec2| (((p.x + 6.2) as f32) * scale, ((4.7 - p.y) as f32) * scale);
    let mut paint = Paint::default();
    let mut circle = |pm: &mut Pixmap, p: DVec2, r: f32, rgb: (u8, u8, u8), fill: bool| {
        let (x, y) = tx(p);
        if let Some(path) = PathBuilder::from_circle(x, y, r * scale) {
            paint.set_color_rgba8(rgb.0, rgb.1, rgb.2, 255);
            if fill {
                pm.fill_path(
                    &path,
                    &paint,
                    FillRule::Winding,
                    Transform::identity(),
                    None,
                );
            } else {
                pm.stroke_path(
                    &path,
                    &paint,
                    &Stroke::default(),
                    Transform::identity(),
                    None,
                );
            }
        }
    };
    if let Some(d) = c.defense_area {
        let (x0, y0) = tx(DVec2::new(d.min.x, d.max.y));
        if let Some(r) = tiny_skia::Rect::from_xywh(
            x0,
            y0,
            (d.max.x - d.min.x) as f32 * scale,
            (d.max.y - d.min.y) as f32 * scale,
        ) {
            let mut p = Paint::default();
            p.set_color_rgba8(220, 220, 220, 255);
            pm.fill_rect(r, &p, Transform::identity(), None);
        }
    }
    for r in &c.robots[1..] {
        let col = if r.side == Side::Own {
            (230, 200, 0)
        } else {
            (40, 60, 230)
        };
        circle(&mut pm, r.pos, 0.09, col, true);
        circle(&mut pm, r.pos, 0.2, (150, 150, 150), false);
    }
    circle(&mut pm, c.ball, 0.0215, (255, 140, 0), true);
    circle(&mut pm, c.dest, 0.06, (0, 0, 0), false);
    for seg in path.windows(2) {
        let (a, b) = (tx(seg[0].0), tx(seg[1].0));
        let mut pb = PathBuilder::new();
        pb.move_to(a.0, a.1);
        pb.line_to(b.0, b.1);
        if let Some(line) = pb.finish() {
            let mut p = Paint::default();
            if seg[1].1 {
                p.set_color_rgba8(220, 0, 0, 255);
            } else {
                p.set_color_rgba8(0, 160, 0, 255);
            }
            let st = Stroke {
                width: 2.0,
                ..Stroke::default()
            };
            pm.stroke_path(&line, &p, &st, Transform::identity(), None);
        }
    }
    let _ = pm.save_png(file);
}
