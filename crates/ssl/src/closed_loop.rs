//! The closed-loop evaluation: a scenario of `sslplan evaluate` played through the code
//! that plays, without the network. The one simulator ([`sslplan_sim::World`]) moves the
//! robots by velocity commands; its cameras ([`sslplan_sim::vision`]) capture at the
//! realism profile's rate with its noise, seams and missing balls; the frames, encoded as
//! SSL-Vision packets, reach each team's loop ([`Live`], the logic of `sslplan run`: camera
//! clocks, vision filter, team planner through the [`crate::control::Controller`], the
//! on-robot trajectory follower) after the profile's delay; its velocity commands reach the
//! robots unless lost, and pass the robots' dynamics (limits, response lag, watchdog).
//! Unplanned robots move with constant velocity as in the ideal loop.
//!
//! Time steps: 1 ms dynamics; vision at the profile's rate; a team's control cycle when its
//! loop says (on every new frame, as `run` does).

use crate::control::Target;
use crate::live::Live;
use crate::peer_sim::{frame_packet, geometry_packet, vel_command};
use crate::runner::{Latency, RunConfig, Targets};
use glam::DVec2;
use prost::Message;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sslplan_planner::Safety;
use sslplan_sim::dynamics::RobotDynamics;
use sslplan_sim::realism::Realism;
use sslplan_sim::scenario::{Motion, Scenario, Side};
use sslplan_sim::sim::{
    team_of, CallStats, Events, RunResult, SimConfig, REACH_DISTANCE, REACH_SPEED,
};
use sslplan_sim::vision::{CameraFrame, DelayLine, Vision};
use sslplan_sim::world::{ContactEvent, SimRobot, World};
use sslplan_trajectory::Composed2d;
use sslplan_world::{Team, ROBOT_RADIUS};
use std::collections::BTreeMap;

mod summary;
pub use summary::{summarize_closed, ClosedSummary, Spread};

/// Dynamics time step (s).
pub const DYNAMICS_DT: f64 = 0.001;
/// Steps of [`DYNAMICS_DT`] per sample of paths, reaching and events (10 ms, the ideal
/// loop's tick, so that both loops' summaries mean the same).
const SAMPLE_EVERY: u64 = 10;

/// One closed-loop run: the ideal loop's result and what only the closed loop measures.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedRun {
    /// Reaching, paths, planning calls and events, as the ideal loop reports them.
    pub result: RunResult,
    /// Per control cycle and robot: distance between where the previous cycle's plan put
    /// the robot at this cycle and where it was (m).
    pub tracking_m: Vec<f64>,
    /// Per control cycle and robot: distance between the filtered and the true position (m).
    pub filter_m: Vec<f64>,
    /// Robot commands sent.
    pub commands: u64,
    /// Of those, lost on the way (the profile's `command_loss`).
    pub commands_lost: u64,
    /// The contacts, in order (at most [`sslplan_sim::world::MAX_CONTACT_LOG`]).
    pub contact_log: Vec<ContactEvent>,
}

/// A planned robot of the scenario.
struct Driven {
    body: usize,
    team: Team,
    id: u32,
    dest: DVec2,
    reached_at: Option<f64>,
    /// The last plan, from the time it was made (s).
    plan: Option<(f64, Composed2d)>,
    intermediate: Option<Option<DVec2>>,
    switches: u32,
    inside_s: f64,
    min_gap: f64,
    outside: bool,
    in_defense: bool,
}

/// One team's loop as `sslplan run` would run it for the scenario's robots of `side`.
fn team_loop(
    s: &Scenario,
    config: &SimConfig,
    (realism, latency): (&Realism, Latency),
    side: Side,
) -> Option<Live> {
    let mut targets = BTreeMap::new();
    let mut limits = None;
    for r in s.robots.iter().filter(|r| r.side == side) {
        if let Motion::Planned { dest, limits: l } = r.motion {
            targets.insert(
                r.id,
                Target {
                    x: dest.x,
                    y: dest.y,
                    orientation: 0.0,
                },
            );
            limits.get_or_insert(l);
        }
    }
    let mut cfg = RunConfig::new(team_of(side));
    cfg.referee = None;
    cfg.targets = Targets::Map(targets);
    cfg.period = 1.0 / realism.vision_rate_hz;
    let mut team = config.team;
    team.defense_areas &= s.defense_areas;
    team.limits = limits?;
    cfg.control.team = crate::control::live_team_model(team);
    cfg.control.parallel = false;
    latency.apply(&mut cfg);
    Some(Live::new(&cfg))
}

/// The world of the scenario: planned robots take commands, the others keep their velocity.
fn world_of(s: &Scenario, config: &SimConfig, realism: &Realism) -> World {
    let mut acc = RobotDynamics::default().acc_max;
    for r in &s.robots {
        if let Motion::Planned { limits, .. } = r.motion {
            // The drive can do at least what the plans ask.
            acc = acc.max(limits.amax);
        }
    }
    let dynamics = RobotDynamics {
        acc_max: acc,
        response_lag: realism.response_lag_s,
        ..RobotDynamics::default()
    };
    let mut w = World::new(s.field, dynamics, config.ball_model);
    for r in &s.robots {
        let mut b = SimRobot::new(team_of(r.side), r.id, r.start, 0.0);
        b.vel = r.start_vel;
        b.constant_velocity = !r.is_planned();
        w.add_robot(b);
    }
    match s.ball {
        Some(b) => w.set_ball(b.pos, b.vel),
        // No ball in the scenario: one far outside, where no one meets it.
        None => w.set_ball(DVec2::new(0.0, s.field.boundary().max.y), DVec2::ZERO),
    }
    w
}

/// Runs `scenario` in the closed loop under `realism`, each team's loop calibrated for
/// `latency` (as `run` is; the loop is not told the profile's delays); noise and losses from
/// `seed`.
pub fn run_closed(
    scenario: &Scenario,
    config: &SimConfig,
    (realism, latency): (Realism, Latency),
    seed: u64,
) -> ClosedRun {
    let mut world = world_of(scenario, config, &realism);
    let mut vision = Vision::new(realism, seed);
    let mut loss = ChaCha8Rng::seed_from_u64(seed ^ 0x10_55);
    let mut lives: Vec<Live> = [Side::Own, Side::Opponent]
        .into_iter()
        .filter_map(|side| team_loop(scenario, config, (&realism, latency), side))
        .collect();
    let mut driven: Vec<Driven> = scenario
        .robots
        .iter()
        .enumerate()
        .filter_map(|(body, r)| {
            Some(Driven {
                body,
                team: team_of(r.side),
                id: r.id,
                dest: r.dest()?,
                reached_at: None,
                plan: None,
                intermediate: None,
                switches: 0,
                inside_s: 0.0,
                min_gap: f64::INFINITY,
                outside: false,
                in_defense: false,
            })
        })
        .collect();
    let geometry = geometry_packet(&scenario.field, &config.ball_model).encode_to_vec();
    for l in &mut lives {
        l.on_vision(&geometry, 0.0);
    }
    let mut out = ClosedRun {
        result: RunResult {
            reach_times: Vec::new(),
            final_distance: Vec::new(),
            paths: driven
                .iter()
                .map(|d| vec![world.robots[d.body].pos])
                .collect(),
            dests: driven.iter().map(|d| d.dest).collect(),
            time_inside: Vec::new(),
            intermediate_switches: Vec::new(),
            min_clearance: Vec::new(),
            end_time: 0.0,
            calls: CallStats::default(),
            events: Events::default(),
        },
        tracking_m: Vec::new(),
        filter_m: Vec::new(),
        commands: 0,
        commands_lost: 0,
        contact_log: Vec::new(),
    };
    let delay = realism.total_delay_s();
    let frame_period = 1.0 / realism.vision_rate_hz;
    let mut next_capture = 0.0;
    let mut frames: Vec<CameraFrame> = Vec::new();
    let mut in_flight: DelayLine<Vec<u8>> = DelayLine::default();
    let mut step: u64 = 0;
    loop {
        let now = step as f64 * DYNAMICS_DT;
        world.time = now;
        if now + 1e-9 >= next_capture {
            vision.capture(&world, &mut frames);
            for f in &frames {
                in_flight.push(now + delay, frame_packet(f).encode_to_vec());
            }
            next_capture += frame_period;
        }
        while let Some(bytes) = in_flight.pop_due(now + 1e-9) {
            for l in &mut lives {
                l.on_vision(&bytes, now);
            }
        }
        for l in &mut lives {
            if l.due(now) {
                control_cycle(
                    l,
                    now,
                    &mut world,
                    &mut driven,
                    &mut out,
                    (&realism, &mut loss),
                );
            }
        }
        world.step(DYNAMICS_DT);
        step += 1;
        if step % SAMPLE_EVERY == 0 {
            let t = ((step / SAMPLE_EVERY) as f64 * 0.01 * 1e9).round() / 1e9;
            sample(scenario, &world, &mut driven, &mut out, t);
            let all = driven.iter().all(|d| d.reached_at.is_some());
            if all || t >= scenario.time_limit_s - 1e-9 {
                out.result.end_time = t;
                break;
            }
        }
    }
    let r = &mut out.result;
    r.events.contacts = world.contact_stats().contacts as u32;
    r.events.bot_crashes = world.contact_stats().crashes as u32;
    r.reach_times = driven.iter().map(|d| d.reached_at).collect();
    r.final_distance = driven
        .iter()
        .map(|d| (world.robots[d.body].pos - d.dest).length())
        .collect();
    r.time_inside = driven.iter().map(|d| d.inside_s).collect();
    r.intermediate_switches = driven.iter().map(|d| d.switches).collect();
    r.min_clearance = driven.iter().map(|d| d.min_gap).collect();
    out.contact_log = world.contact_log.clone();
    out
}

/// One control cycle of a team at `now`: tracking and filter errors of the cycle's start,
/// the planning statistics, the commands (each lost at the profile's rate) to the robots.
fn control_cycle(
    live: &mut Live,
    now: f64,
    world: &mut World,
    driven: &mut [Driven],
    out: &mut ClosedRun,
    (realism, loss): (&Realism, &mut ChaCha8Rng),
) {
    let team = live.controller().team();
    let cmds = live.cycle(now).to_vec();
    live.after_send(now, true);
    for c in &cmds {
        let Some(m) = c.motion else { continue };
        out.commands += 1;
        if realism.command_lost(loss) {
            out.commands_lost += 1;
            continue;
        }
        world.command(team, c.id, vel_command(&m));
    }
    let filtered = live.filtered();
    // The plans start when the cycle's commands take effect.
    let t_plan = live.world().time;
    let calls = &mut out.result.calls;
    for plan in live.controller().team_planner().last_plans() {
        let Some(d) = driven
            .iter_mut()
            .find(|d| d.team == team && d.id == plan.id)
        else {
            continue;
        };
        let truth = world.robots[d.body].pos;
        if let Some((t0, traj)) = &d.plan {
            out.tracking_m
                .push((traj.position((now - t0).max(0.0)) - truth).length());
        }
        if let Some(f) = filtered.robot(team, d.id) {
            out.filter_m.push((f.pos - truth).length());
        }
        calls.planning_ms.push(plan.clock_ms);
        calls.planning_cpu_ms.push(plan.cpu_ms);
        match &plan.result {
            Ok(r) => {
                calls.trajectories.push(r.counters.trajectories_generated);
                match r.safety {
                    _ if plan.slow_down_waived => calls.reduce_speed += 1,
                    Safety::ReduceSpeed { .. } => calls.reduce_speed += 1,
                    Safety::EmergencyBrake { .. } => calls.emergency_brakes += 1,
                    _ => {}
                }
                calls.state_resets += u32::from(r.state_reset);
                if d.intermediate
                    .is_some_and(|i| i != r.intermediate_destination)
                {
                    d.switches += 1;
                }
                d.intermediate = Some(r.intermediate_destination);
                d.plan = Some((t_plan, r.trajectory));
            }
            Err(_) => {
                calls.trajectories.push(0);
                calls.errors += 1;
                d.plan = None;
            }
        }
    }
}

/// Paths, reaching, overlaps, field exits and defense area entries at sample time `t`.
fn sample(s: &Scenario, world: &World, driven: &mut [Driven], out: &mut ClosedRun, t: f64) {
    let play = s.field.playing_area();
    let das = [s.field.own_defense_area(), s.field.opponent_defense_area()];
    for (k, d) in driven.iter_mut().enumerate() {
        let b = world.robots[d.body];
        out.result.paths[k].push(b.pos);
        if d.reached_at.is_none()
            && (b.pos - d.dest).length() < REACH_DISTANCE
            && b.vel.length() < REACH_SPEED
        {
            d.reached_at = Some(t);
        }
        let gap = world
            .robots
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != d.body)
            .map(|(_, o)| (o.pos - b.pos).length() - 2.0 * ROBOT_RADIUS)
            .fold(f64::INFINITY, f64::min);
        d.min_gap = d.min_gap.min(gap);
        if gap < 0.0 {
            d.inside_s += 0.01;
        }
        let outside = !play.contains(b.pos);
        out.result.events.field_exits += u32::from(outside && !d.outside);
        d.outside = outside;
        if s.defense_areas {
            let inside = das.iter().any(|a| a.signed_distance(b.pos) < ROBOT_RADIUS);
            out.result.events.defense_area_entries += u32::from(inside && !d.in_defense);
            d.in_defense = inside;
        }
    }
}

#[cfg(test)]
mod tests;
