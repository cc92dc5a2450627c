//! The paper's figures 2 to 5, drawn from our planner on the built-in simulator:
//!
//! * `fig2_intermediate_destinations.png`: the systematic intermediate destinations around
//!   robot 0 in a random constellation, each bordered green when a collision-free candidate
//!   goes through it and red otherwise;
//! * `fig3_planning_call.png`: one planning call up close: intermediate destinations, one
//!   ring per switch time coloured by the candidate's penalty, the best eight trajectories,
//!   the selected intermediate destination, the obstacle zones;
//! * `fig4_random_constellation.png`: a crowded random constellation with the selected
//!   trajectory, its collision-checked part (lookahead) and unchecked part, and the detected
//!   collision marked;
//! * `fig5_wall.png`: the wall with the path robot 0 drove;
//! * `path_<file>.png` for a scenario file: robot 0's executed path in its first run.
//!
//! Everything is to scale; each picture has a title and a legend.

use crate::eval::Evaluation;
use crate::scenario::{self, Side};
use crate::sim::{RunResult, Sim, SimConfig};
use glam::DVec2;
use sslplan_draw::{color_scale, colors, with_alpha, Canvas, Color, DrawError, Legend, Symbol};
use sslplan_planner::{CandidateKind, DebugCandidate, ObstacleSet, PlanResult, Shape};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};
use sslplan_world::{Rect, ROBOT_RADIUS};
use std::path::{Path, PathBuf};

mod path;
#[cfg(test)]
mod tests;
mod wall;

pub use path::path_figure_file;

/// Pixels per metre of the field-half pictures.
const PX_PER_M: f64 = 90.0;

/// The team colours of every sslplan picture: ours blue, opponents yellow.
fn team_color(side: Side) -> Color {
    match side {
        Side::Own => colors::OURS,
        Side::Opponent => colors::OPPONENTS,
    }
}

/// The legend entries of the two teams.
fn team_legend(l: &mut Legend) {
    l.add(Symbol::Robot(colors::OURS), colors::OURS_LABEL)
        .add(Symbol::Robot(colors::OPPONENTS), colors::OPPONENTS_LABEL);
}

/// The legend of a one-robot path figure (path, wall): the path's colours, the robot's
/// final position and destination, and the two teams.
fn path_legend() -> Legend {
    let mut l = Legend::new();
    l.add(Symbol::Line(colors::GREEN), "path, start")
        .add(Symbol::Line(colors::RED), "path, end")
        .add(Symbol::Ring(colors::WHITE), "final position")
        .add(Symbol::Ring(colors::DESTINATION), "destination");
    team_legend(&mut l);
    l
}

/// The half of the field the benchmarks use, with a little run-off around it.
fn half_view() -> Rect {
    Rect::from_corners(DVec2::new(-6.25, -4.75), DVec2::new(0.25, 4.75))
}

/// Points along a trajectory from `t0` to `t1` (s), every `step` s, both ends included.
pub fn sample(traj: &Composed2d, t0: f64, t1: f64, step: f64) -> Vec<DVec2> {
    let mut pts = Vec::new();
    let valid = t1 >= t0 && step > 0.0 && t0.is_finite() && t1.is_finite();
    if !valid {
        return pts;
    }
    let n = ((t1 - t0) / step).ceil() as usize;
    for i in 0..=n.min(100_000) {
        pts.push(traj.position((t0 + i as f64 * step).min(t1)));
    }
    pts
}

/// The candidate's two-part trajectory, rebuilt from the debug record.
fn candidate_trajectory(
    res: &PlanResult,
    c: &DebugCandidate,
    limits: Limits,
) -> Option<Composed2d> {
    match c.kind {
        CandidateKind::Direct => Traj2d::new(res.start_pos, res.start_vel, res.dest, limits)
            .ok()
            .map(Composed2d::single),
        _ => {
            let first = Traj2d::new(
                res.start_pos,
                res.start_vel,
                c.intermediate_destination,
                limits,
            )
            .ok()?;
            Composed2d::new(first, c.t_switch, res.dest, limits).ok()
        }
    }
}

/// Obstacle zones at time `t` (s): circles and rectangles shaded, the outside of the border
/// darkened.
fn draw_obstacles(c: &mut Canvas, set: &ObstacleSet, t: f64) {
    for e in set.entries() {
        match e.shape_at(t) {
            Shape::Circle { center, radius } => c.disc(center, radius, colors::OBSTACLE),
            Shape::Rect { rect, margin } => {
                c.fill_rect(rect, colors::OBSTACLE);
                if margin > 0.0 {
                    // The margin band (rounded corners drawn square).
                    let g = rect.grown(margin);
                    for r in [
                        Rect::from_corners(g.min, DVec2::new(g.max.x, rect.min.y)),
                        Rect::from_corners(DVec2::new(g.min.x, rect.max.y), g.max),
                        Rect::from_corners(
                            DVec2::new(g.min.x, rect.min.y),
                            DVec2::new(rect.min.x, rect.max.y),
                        ),
                        Rect::from_corners(
                            DVec2::new(rect.max.x, rect.min.y),
                            DVec2::new(g.max.x, rect.max.y),
                        ),
                    ] {
                        c.fill_rect(r, with_alpha(colors::OBSTACLE, 0.2));
                    }
                }
            }
            Shape::Outside { rect } => {
                let big = rect.grown(50.0);
                for r in [
                    Rect::from_corners(big.min, DVec2::new(big.max.x, rect.min.y)),
                    Rect::from_corners(DVec2::new(big.min.x, rect.max.y), big.max),
                    Rect::from_corners(
                        DVec2::new(big.min.x, rect.min.y),
                        DVec2::new(rect.min.x, rect.max.y),
                    ),
                    Rect::from_corners(
                        DVec2::new(rect.max.x, rect.min.y),
                        DVec2::new(big.max.x, rect.max.y),
                    ),
                ] {
                    c.fill_rect(r, with_alpha(colors::BLACK, 0.25));
                }
            }
            Shape::Capsule { a, b, radius } => {
                // Discs along the segment, closer than the radius to each other.
                let n = ((b - a).length() / radius.max(0.05))
                    .ceil()
                    .clamp(1.0, 200.0) as usize;
                for i in 0..=n {
                    c.disc(a.lerp(b, i as f64 / n as f64), radius, colors::OBSTACLE);
                }
            }
            Shape::Empty => {}
        }
    }
}

/// The field, the obstacle zones (if given) and on top the robots and the ball.
fn draw_world(c: &mut Canvas, sim: &Sim, obstacles: Option<&ObstacleSet>) {
    c.field(&sim.scenario().field);
    if let Some(set) = obstacles {
        draw_obstacles(c, set, 0.0);
    }
    for b in sim.bodies() {
        c.robot(b.pos, Some(b.id), team_color(b.side));
    }
    if let Some(p) = sim.ball_pos() {
        c.ball(p);
    }
}

fn destination_marker(c: &mut Canvas, p: DVec2) {
    c.ring(p, ROBOT_RADIUS, colors::DESTINATION, 3.0);
    c.cross(p, 5.0, colors::DESTINATION, 2.0);
}

/// What [`find_call`] finds: the simulation at the tick, the debug plan of robot 0, its
/// candidates and the obstacles.
type Call = (Sim, PlanResult, Vec<DebugCandidate>, ObstacleSet);

/// Robot 0's executed path `pts` (m), coloured by time from green at the start to red at
/// the end, with a white ring where it ended.
fn time_coloured_path(c: &mut Canvas, pts: &[DVec2]) {
    let n = pts.len();
    let chunk = 25;
    let mut i = 0;
    while i + 1 < n {
        let j = (i + chunk).min(n - 1);
        c.polyline(
            &pts[i..=j],
            color_scale(i as f64 / (n.max(2) - 1) as f64),
            2.0,
        );
        i = j;
    }
    if let Some(p) = pts.last() {
        c.ring(*p, ROBOT_RADIUS + 0.04, colors::WHITE, 2.0);
    }
}

/// Robot 0's outcome of `run` on `s` for a caption: its reach time, or how far short it
/// ended when it did not reach within the time limit.
fn reach_outcome(s: &scenario::Scenario, run: &RunResult) -> String {
    match run.reach_time() {
        Some(t) => format!("reached the destination after {t:.2} s"),
        None => format!(
            "did not reach it within {:.0} s ({:.2} m short at the end)",
            s.time_limit_s,
            run.final_distance.first().copied().unwrap_or(f64::NAN)
        ),
    }
}

/// Steps a simulation of `scenario` until robot 0's plan searches intermediate destinations
/// and `wanted` holds for the simulation and the plan; returns the simulation at that tick
/// and the debug plan. Falls back to the first searching call (or the last call) when none
/// qualifies within `max_ticks`.
fn find_call(
    scenario: &crate::Scenario,
    config: SimConfig,
    max_ticks: usize,
    wanted: impl Fn(&Sim, &PlanResult) -> bool,
) -> Option<Call> {
    let mut sim = Sim::new(scenario, config, 0);
    let mut fallback: Option<Call> = None;
    for _ in 0..max_ticks {
        if let Some((res, cands, set)) = sim.debug_plan(0) {
            let searched = res.kind != CandidateKind::Direct;
            if searched && wanted(&sim, &res) {
                return Some((sim, res, cands, set));
            }
            let keep = match &fallback {
                None => true,
                Some((_, r, _, _)) => r.kind == CandidateKind::Direct,
            };
            if keep {
                fallback = Some((clone_sim(&sim), res, cands, set));
            }
        }
        if sim.finished() {
            break;
        }
        sim.step();
    }
    fallback
}

fn clone_sim(sim: &Sim) -> Sim {
    sim.clone()
}

/// Intermediate destinations of the record with their best candidate's penalty and whether
/// a collision-free candidate goes through them.
fn destinations(cands: &[DebugCandidate]) -> Vec<(DVec2, f64, bool)> {
    let mut out: Vec<(DVec2, f64, bool)> = Vec::new();
    for c in cands.iter().filter(|c| c.kind == CandidateKind::Sampled) {
        let free = c.penalty.collision == 0.0;
        match out
            .iter_mut()
            .find(|(p, _, _)| (*p - c.intermediate_destination).length() < 1e-9)
        {
            Some(e) => {
                e.1 = e.1.min(c.penalty.total);
                e.2 |= free;
            }
            None => out.push((c.intermediate_destination, c.penalty.total, free)),
        }
    }
    out
}

fn figure2(
    path: &Path,
    sim: &Sim,
    res: &PlanResult,
    cands: &[DebugCandidate],
) -> Result<(), DrawError> {
    let start = res.start_pos;
    let view = Rect::from_corners(start - DVec2::splat(3.8), start + DVec2::splat(3.8));
    let mut c = Canvas::new(view, 80.0, 170)?;
    draw_world(&mut c, sim, None);
    c.line(start, res.dest, with_alpha(colors::WHITE, 0.6), 1.5);
    destination_marker(&mut c, res.dest);
    let dests = destinations(cands);
    for (p, _, free) in &dests {
        c.dot(*p, 7.0, if *free { colors::GREEN } else { colors::RED });
        c.dot(*p, 4.5, colors::LIGHT_BLUE);
    }
    c.robot(start, Some(0), colors::OURS);
    c.ring(start, ROBOT_RADIUS + 0.04, colors::WHITE, 2.0);
    c.title("Fig. 2: systematic intermediate destinations");
    let n_free = dests.iter().filter(|d| d.2).count();
    c.band_text(&format!(
        "{} intermediate destinations around robot 0 (blue 0, t = {:.2} s), oriented towards \
         the destination (line):",
        dests.len(),
        sim.time()
    ));
    c.band_text("angles 0, +-0.4, +-0.8 ... rad, distances 0.1, 1.1, 2.1, 3.1 m (to scale).");
    c.band_text(&format!(
        "{n_free} of them lead to a collision-free candidate (green border), the others do not (red)."
    ));
    let mut l = Legend::new();
    l.add(Symbol::Dot(colors::LIGHT_BLUE), "intermediate destination")
        .add(Symbol::Ring(colors::GREEN), "collision-free via it")
        .add(Symbol::Ring(colors::RED), "only colliding via it")
        .add(Symbol::Ring(colors::DESTINATION), "destination");
    team_legend(&mut l);
    l.add(Symbol::Dot(colors::BALL), "ball");
    c.legend(&l);
    c.save_png(path)
}

/// The view of figure 3: the intermediate destinations around the start, and the
/// destination, with a margin.
fn figure3_view(start: DVec2, dest: DVec2, params: &sslplan_planner::PlannerParams) -> Rect {
    let reach = params.distance_offset
        + params.distance_step * (params.num_distances.max(1) - 1) as f64
        + 0.6;
    let around = Rect::from_corners(start - DVec2::splat(reach), start + DVec2::splat(reach));
    let at_dest = Rect::from_corners(dest - DVec2::splat(0.4), dest + DVec2::splat(0.4));
    Rect::from_corners(around.min.min(at_dest.min), around.max.max(at_dest.max))
}

/// The selected plan as figure 3 draws it: the trajectory robot 0 follows (`driven`), and
/// its first part continued to the end (`towards`), which ends at the selected
/// intermediate destination; both sampled every 2 cm of time (points in m).
fn selected_paths(res: &PlanResult) -> (Vec<DVec2>, Vec<DVec2>) {
    let traj = res.trajectory;
    let driven = sample(&traj, 0.0, traj.total_time(), 0.02);
    let first = Composed2d::single(*traj.first());
    let towards = sample(&first, 0.0, first.total_time(), 0.02);
    (driven, towards)
}

fn figure3(
    path: &Path,
    sim: &Sim,
    res: &PlanResult,
    cands: &[DebugCandidate],
    set: &ObstacleSet,
    limits: Limits,
    params: &sslplan_planner::PlannerParams,
) -> Result<(), DrawError> {
    let start = res.start_pos;
    let view = figure3_view(start, res.dest, params);
    // At most about 1000 px on the longer side.
    let px_per_m = (1000.0 / view.size().max_element()).min(110.0);
    let mut c = Canvas::new(view, px_per_m, 240)?;
    c.fill_view(colors::DARK);
    draw_world(&mut c, sim, Some(set));
    destination_marker(&mut c, res.dest);
    let sampled: Vec<&DebugCandidate> = cands
        .iter()
        .filter(|c| c.kind != CandidateKind::Direct)
        .collect();
    let best = sampled
        .iter()
        .map(|c| c.penalty.total)
        .fold(f64::INFINITY, f64::min);
    let worst = sampled
        .iter()
        .map(|c| c.penalty.total)
        .fold(f64::NEG_INFINITY, f64::max);
    let span = (worst - best).max(1e-6);
    // Rings: one per switch time around the intermediate destination, radius growing with
    // the switch time, coloured by penalty (green best, red worst of this call).
    for cand in &sampled {
        let r = 0.025 + 0.015 * (cand.t_switch / params.switch_step.max(1e-3));
        let col = color_scale((cand.penalty.total - best) / span);
        c.ring(cand.intermediate_destination, r.min(0.45), col, 1.5);
    }
    for (p, _, _) in destinations(cands) {
        c.dot(p, 4.0, colors::LIGHT_BLUE);
    }
    // The best eight candidates of this call, best drawn last (on top).
    let mut ranked: Vec<&DebugCandidate> = cands.iter().collect();
    ranked.sort_by(|a, b| a.penalty.total.total_cmp(&b.penalty.total));
    ranked.truncate(8);
    for (i, cand) in ranked.iter().enumerate().rev() {
        if let Some(traj) = candidate_trajectory(res, cand, limits) {
            let pts = sample(&traj, 0.0, traj.total_time(), 0.02);
            c.polyline(&pts, color_scale(i as f64 / 7.0), 2.5);
        }
    }
    // The selected plan (it may be the previous call's, kept by hysteresis) on top: the
    // driven trajectory and its first part continued to the intermediate destination.
    let (driven, towards) = selected_paths(res);
    if let Some(p) = res.intermediate_destination {
        c.dashed_polyline(&towards, colors::MAGENTA, 1.5, 6.0);
        c.ring(p, 0.12, colors::MAGENTA, 3.0);
        c.dot(p, 5.0, colors::MAGENTA);
    }
    c.polyline(&driven, colors::MAGENTA, 3.0);
    c.robot(start, Some(0), colors::OURS);
    c.ring(start, ROBOT_RADIUS + 0.04, colors::WHITE, 2.0);
    c.title("Fig. 3: one planning call");
    c.band_text(&format!(
        "Robot 0 at ({:.2}, {:.2}) m, t = {:.2} s; {} candidates rated, {} trajectories generated.",
        start.x,
        start.y,
        sim.time(),
        cands.len(),
        res.counters.trajectories_generated
    ));
    c.band_text(&format!(
        "Rings: one per switch time ({} s steps) around each intermediate destination, larger = later;",
        params.switch_step
    ));
    c.band_text("fewer rings where stepping stopped at the first collision-free candidate.");
    c.band_text(
        "Magenta: the selected trajectory (solid) and its first part continued to the selected \
         intermediate destination (dashed).",
    );
    c.color_bar(
        &format!("{best:.2} s"),
        &format!("{worst:.2} s"),
        "candidate penalty (rings); best 8 trajectories likewise",
    );
    let mut l = Legend::new();
    l.add(Symbol::Ring(colors::WHITE), "robot 0 now")
        .add(Symbol::Line(colors::MAGENTA), "selected trajectory")
        .add(Symbol::Ring(colors::MAGENTA), "selected intermediate dest.")
        .add(Symbol::Dot(colors::LIGHT_BLUE), "intermediate destination")
        .add(Symbol::Ring(colors::DESTINATION), "destination")
        .add(Symbol::Box(colors::OBSTACLE), "obstacle zones at t = 0");
    team_legend(&mut l);
    c.legend(&l);
    c.save_png(path)
}

fn figure4(
    path: &Path,
    sim: &Sim,
    res: &PlanResult,
    set: &ObstacleSet,
    lookahead: f64,
    executed: &[DVec2],
) -> Result<(), DrawError> {
    let mut c = Canvas::new(half_view(), PX_PER_M, 150)?;
    draw_world(&mut c, sim, Some(set));
    c.polyline(executed, with_alpha(colors::WHITE, 0.8), 1.5);
    let traj = res.trajectory;
    let t_end = traj.total_time();
    let t_checked = lookahead.min(t_end);
    c.polyline(&sample(&traj, 0.0, t_checked, 0.02), colors::GREEN, 3.5);
    if t_end > t_checked {
        c.polyline(&sample(&traj, t_checked, t_end, 0.02), colors::ORANGE, 3.5);
    }
    destination_marker(&mut c, res.dest);
    if let Some(p) = res.intermediate_destination {
        c.ring(p, 0.1, colors::MAGENTA, 3.0);
        c.dot(p, 4.0, colors::MAGENTA);
    }
    let collision = res.collision.first_collision_time;
    if let Some(tc) = collision {
        let p = traj.position(tc);
        c.cross(p, 9.0, colors::RED, 3.5);
        c.ring(p, 0.2, colors::RED, 2.5);
    }
    c.ring(res.start_pos, ROBOT_RADIUS + 0.05, colors::WHITE, 2.0);
    c.title("Fig. 4: random crowded constellation");
    c.band_text(&format!(
        "t = {:.2} s into the run; selected trajectory {:.2} s long, penalty {:.2} s; {}.",
        sim.time(),
        t_end,
        res.penalty.total,
        match collision {
            Some(tc) => format!("collision detected {tc:.1} s ahead"),
            None => "no collision within the lookahead".into(),
        }
    ));
    c.band_text(&format!(
        "Green: the first {lookahead} s, checked for collisions; orange: not checked (beyond the lookahead)."
    ));
    let mut l = Legend::new();
    l.add(Symbol::Line(colors::GREEN), "checked part")
        .add(Symbol::Line(colors::ORANGE), "unchecked part")
        .add(Symbol::Cross(colors::RED), "detected collision")
        .add(Symbol::Ring(colors::MAGENTA), "intermediate dest.")
        .add(Symbol::Line(colors::WHITE), "driven so far")
        .add(Symbol::Ring(colors::DESTINATION), "destination")
        .add(Symbol::Box(colors::OBSTACLE), "obstacle zones");
    team_legend(&mut l);
    c.legend(&l);
    c.save_png(path)
}

/// The planning call of figures 2 and 3: a call that searches intermediate destinations in
/// open field (so the destinations around the robot show), in the random constellation of
/// `seed` or the following ones; else the first searching call of `seed`'s constellation.
fn open_field_call(seed: u64, config: SimConfig) -> Option<Call> {
    let open_field = |_: &Sim, res: &PlanResult| half_view().grown(-2.0).contains(res.start_pos);
    for k in 0..40u64 {
        let sk = scenario::random(seed.wrapping_add(k));
        if let Some(c) = find_call(&sk, config, 1500, open_field) {
            if open_field(&c.0, &c.1) && c.1.kind != CandidateKind::Direct {
                return Some(c);
            }
        }
    }
    find_call(&scenario::random(seed), config, 1500, open_field)
}

/// The figure files, in order.
pub const FIGURE_FILES: [&str; 4] = [
    "fig2_intermediate_destinations.png",
    "fig3_planning_call.png",
    "fig4_random_constellation.png",
    "fig5_wall.png",
];

/// Writes figures 2 to 5 into `dir`; returns the files written. Figures 2 to 4 come from
/// the random constellation of the evaluation's seed (seed 0 for other scenarios); figure 5
/// from the evaluated wall run, or a fresh wall run otherwise.
pub fn write_figures(
    dir: &Path,
    name: &str,
    ev: &Evaluation<'_>,
    results: &[RunResult],
) -> Result<Vec<PathBuf>, DrawError> {
    let config = ev.config;
    let seed = if name == "random" { ev.seed } else { 0 };
    let s = scenario::random(seed);
    let limits = s.robots[0]
        .motion
        .limits()
        .unwrap_or(scenario::DEFAULT_LIMITS);
    let mut files = Vec::new();
    let out = |f: &str| dir.join(f);
    let call = open_field_call(seed, config);
    if let Some((sim, res, cands, set)) = call {
        figure2(&out(FIGURE_FILES[0]), &sim, &res, &cands)?;
        files.push(out(FIGURE_FILES[0]));
        figure3(
            &out(FIGURE_FILES[1]),
            &sim,
            &res,
            &cands,
            &set,
            limits,
            &config.team.planner,
        )?;
        files.push(out(FIGURE_FILES[1]));
    }
    // Figure 4: a call whose chosen trajectory has a detected collision.
    let collides = |_: &Sim, res: &PlanResult| res.collision.first_collision_time.is_some();
    if let Some((sim, res, _, set)) = find_call(&s, config, 1500, collides) {
        let executed = sim.result().paths.first().cloned().unwrap_or_default();
        figure4(
            &out(FIGURE_FILES[2]),
            &sim,
            &res,
            &set,
            config.team.planner.collision_lookahead,
            &executed,
        )?;
        files.push(out(FIGURE_FILES[2]));
    }
    let wall_run = if name == "wall" && !results.is_empty() {
        results[0].clone()
    } else {
        Sim::new(&scenario::wall(), config, 0).run(|_| {})
    };
    wall::figure5(&out(FIGURE_FILES[3]), &wall_run, config)?;
    files.push(out(FIGURE_FILES[3]));
    let built_in = matches!(name, "random" | "wall" | "rows");
    if let (false, Some(run)) = (built_in, results.first()) {
        let f = out(&path_figure_file(name));
        path::figure_path(&f, name, &(ev.scenario)(ev.seed), run, config)?;
        files.push(f);
    }
    Ok(files)
}
