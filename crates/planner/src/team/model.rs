//! The team model: every number that turns a world snapshot into the planner's obstacles
//! and limits (section 2.5), in one struct with one default, shared by the simulator, the
//! live loop, the benchmarks and the bindings.

use crate::obstacle::{
    BallObstacle, BallRestrictionObstacle, DefenseAreaObstacle, OpponentObstacle, OwnRobotObstacle,
};
use crate::{PlanError, PlannerParams};
use glam::DVec2;
use sslplan_trajectory::Limits;
use sslplan_world::{BallModel, ROBOT_RADIUS};

/// The motion model of robots we do not plan for (opponents, and our robots that move
/// without a planner), section 2.5: a circle that moves with the robot's velocity and grows
/// as if it accelerated at `acc` in any direction, up to a horizon.
///
/// The horizon grows with the robot's speed from `horizon` at rest to `moving_horizon` at
/// `full_horizon_speed` and faster (linear in between, so a robot coming to rest does not
/// make its circle jump): a robot crossing at 3 m/s is predicted 1.5 m ahead instead of
/// 0.3 m. The radius grows by `speed_margin` per m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct OpponentModel {
    /// Radius at rest (m): both robots' radii plus a margin. Default
    /// [`OpponentObstacle::DEFAULT_RADIUS`] (0.185).
    pub radius: f64,
    /// Acceleration of the reach circle (m/s^2). Default 1.0 (the planner's).
    pub acc: f64,
    /// Horizon of a robot at rest (s). Default 0.1 (the planner's).
    pub horizon: f64,
    /// Horizon of a robot at `full_horizon_speed` or faster (s). Default 0.5 (`rows` seeds
    /// 0-9: 0.1 s gave 104 bot crashes, 0.4 s 2, 0.5 s 0, 0.6 s 8).
    pub moving_horizon: f64,
    /// Speed from which the full `moving_horizon` applies (m/s). Default 1.0.
    pub full_horizon_speed: f64,
    /// Extra radius per speed (m per m/s). Default 0.
    pub speed_margin: f64,
}

impl Default for OpponentModel {
    fn default() -> Self {
        OpponentModel {
            radius: OpponentObstacle::DEFAULT_RADIUS,
            acc: OpponentObstacle::DEFAULT_ACC,
            horizon: OpponentObstacle::DEFAULT_HORIZON,
            moving_horizon: 0.5,
            full_horizon_speed: 1.0,
            speed_margin: 0.0,
        }
    }
}

impl OpponentModel {
    /// The obstacle of a robot at `pos` (m) moving with `vel` (m/s).
    pub fn obstacle(&self, pos: DVec2, vel: DVec2) -> OpponentObstacle {
        let mut o = OpponentObstacle::new(pos, vel);
        o.radius = self.radius;
        o.acc = self.acc;
        let speed = if vel.is_finite() { vel.length() } else { 0.0 };
        let w = if self.full_horizon_speed > 0.0 {
            (speed / self.full_horizon_speed).clamp(0.0, 1.0)
        } else {
            1.0
        };
        o.horizon = self.horizon + (self.moving_horizon - self.horizon) * w;
        o.radius += self.speed_margin.max(0.0) * speed;
        o
    }
}

/// Every number that turns a snapshot into obstacles and limits, for one team (SI units).
/// One [`Default`] serves the benchmarks, the simulator and real play; where a default was
/// measured, its doc says on what.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TeamModel {
    /// How far the robot's center keeps inside the field lines (m); negative lets it into
    /// the run-off area (at most the boundary width minus the robot radius makes sense).
    /// Default [`ROBOT_RADIUS`]: the whole robot stays on the field.
    pub border_margin: f64,
    /// Whether both defense areas are obstacles. Default true.
    pub defense_areas: bool,
    /// Margin around a defense area (m, to the robot's center). Default
    /// [`DefenseAreaObstacle::DEFAULT_MARGIN`] (robot radius + 0.05).
    pub defense_area_margin: f64,
    /// Robots we do not plan for: opponents, and our robots that move without a planner.
    pub opponent: OpponentModel,
    /// Constant margin around our planner-controlled robots' trajectories (m). Default
    /// 0.03 (`rows` seeds 0-9: 0.01 gave 3 bot crashes, 0.03 0, 0.05 2).
    pub own_planned_margin: f64,
    /// Constant margin around our robots standing without a planner (m). Default
    /// [`OwnRobotObstacle::DEFAULT_MARGIN_BASE`] (0.01, the benchmark constellations').
    pub own_standing_margin: f64,
    /// Margin per speed of our robots (m per m/s). Default
    /// [`OwnRobotObstacle::DEFAULT_MARGIN_PER_SPEED`] (0.05).
    pub own_margin_per_speed: f64,
    /// The ball's motion model (two-phase, section 2.5).
    pub ball: BallModel,
    /// Radius of the ball obstacle (m, to the robot's center). Default
    /// [`BallObstacle::DEFAULT_RADIUS`].
    pub ball_radius: f64,
    /// Radius kept from the ball during STOP (m, to the robot's center). Default
    /// [`BallRestrictionObstacle::STOP_RADIUS`]: the rules' 0.5 m plus the robot radius.
    pub stop_ball_radius: f64,
    /// During STOP, a destination closer than `stop_ball_radius` plus this (m) to the ball
    /// moves out, away from the ball. Default 0.05.
    pub stop_destination_clearance: f64,
    /// Speed limit during STOP and, for every robot but our placer, ball placement (m/s).
    /// Default 1.4: the rules' 1.5 with a margin.
    pub stop_speed: f64,
    /// Margin added to every distance of a game state's zones ([`crate::team::rule_zones`]:
    /// ball placement, kick-off, free kick, penalty kick), beyond the rules' distance to the
    /// robot's edge (m). Default 0.05.
    pub rule_margin: f64,
    /// A destination inside a game state's zone moves this far beyond the zone's border
    /// (m). Default 0.1: more than a robot braking at 3 m/s^2 covers in its last two
    /// collision steps (0.5 * 3 * 0.2^2 = 0.06 m per axis), so that a trajectory leaving
    /// the zone ends with a free step; closer, the planner rates a way out that stays
    /// inside the zone to its end as "always colliding" and takes a detour (measured: a
    /// robot 0.3 m inside the kick-off half dithered for 2 s with 0.05).
    pub rule_destination_clearance: f64,
    /// Whether robots may move freely during a break ([`sslplan_world::GameState::Stopped`]:
    /// timeout, half time, the game's end); otherwise they stop as in HALT. Default false.
    pub stopped_free_movement: bool,
    /// Priority map (section 2.6): planners neglect our planner-controlled robots of lower
    /// priority in the choice of path while those are on their way (not once they have
    /// arrived) and out of reach within the slow-down time; the safety verdict keeps every
    /// robot. Default off: every robot avoids every other one, the priority map with all
    /// priorities equal (`rows` seeds 0-99 with it: 2 bot crashes, both between the teams,
    /// without: 0; 37 when the verdict neglected the lower robots too).
    pub priority_map: bool,
    /// Our robots plan one after the other in priority order (section 2.6's priority map;
    /// highest first, ties by id), each against the plans made before it in the same call
    /// (with their safety verdicts, as driven), instead of all against the previous call's
    /// plans. Planned side by side, two robots that cross each dodge where the other was
    /// going: each plan is free against the other's old one and the two new ones collide
    /// (`rows` seed 11, found 0.4 m apart at 2 m/s closing). In order, every pair of new
    /// plans has been checked by the later robot, which gives way. `false`: every robot
    /// plans in parallel against the previous plans. Default true (`rows` seeds 0-99: 4 bot
    /// crashes, all between the teams, against 6 side by side).
    pub priority_order: bool,
    /// A slow-down verdict stands only when the plan slowed along its path
    /// ([`crate::slow_along`]) meets an obstacle at rest no sooner than the plan itself;
    /// otherwise it is waived ([`crate::team::RobotPlan::slow_down_waived`]). Since the
    /// slow-down keeps the path, this only guards a plan that already ends in such an
    /// obstacle (when slowing regenerated the path, `random` seed 499 grazed a resting
    /// opponent at 3 m/s). Default true.
    pub check_slow_down: bool,
    /// Translational limits of a request that names none. Default 3 m/s, 3 m/s^2.
    pub limits: Limits,
    /// Rotational limits for the orientation trajectory (rad/s, rad/s^2). Default 6, 15.
    pub rot_limits: Limits,
    /// Parameters of every robot's planner.
    pub planner: PlannerParams,
}

impl Default for TeamModel {
    fn default() -> Self {
        TeamModel {
            border_margin: ROBOT_RADIUS,
            defense_areas: true,
            defense_area_margin: DefenseAreaObstacle::DEFAULT_MARGIN,
            opponent: OpponentModel::default(),
            own_planned_margin: 0.03,
            own_standing_margin: OwnRobotObstacle::DEFAULT_MARGIN_BASE,
            own_margin_per_speed: OwnRobotObstacle::DEFAULT_MARGIN_PER_SPEED,
            ball: BallModel::default(),
            ball_radius: BallObstacle::DEFAULT_RADIUS,
            stop_ball_radius: BallRestrictionObstacle::STOP_RADIUS,
            stop_destination_clearance: 0.05,
            stop_speed: sslplan_world::rules::STOP_SPEED - 0.1,
            rule_margin: 0.05,
            rule_destination_clearance: 0.1,
            stopped_free_movement: false,
            priority_map: false,
            priority_order: true,
            check_slow_down: true,
            limits: Limits {
                vmax: 3.0,
                amax: 3.0,
            },
            rot_limits: Limits {
                vmax: 6.0,
                amax: 15.0,
            },
            planner: PlannerParams::default(),
        }
    }
}

/// Largest distance or margin the model accepts (m): far beyond any field.
const MAX_DISTANCE: f64 = 100.0;
/// Range of the ball model's decelerations (m/s^2): a ball on carpet slows down by a few
/// tenths to a few m/s^2.
const MIN_BALL_ACC: f64 = 1e-3;
/// See [`MIN_BALL_ACC`].
const MAX_BALL_ACC: f64 = 1e3;

impl TeamModel {
    /// Checks every number is finite and in range; the message names the first bad one.
    pub fn validate(&self) -> Result<(), PlanError> {
        let o = &self.opponent;
        let b = &self.ball;
        let checks: [(&'static str, f64, f64, f64); 19] = [
            (
                "border_margin",
                self.border_margin,
                -MAX_DISTANCE,
                MAX_DISTANCE,
            ),
            (
                "defense_area_margin",
                self.defense_area_margin,
                0.0,
                MAX_DISTANCE,
            ),
            ("opponent.radius", o.radius, 0.0, MAX_DISTANCE),
            ("opponent.acc", o.acc, 0.0, 1e3),
            ("opponent.horizon", o.horizon, 0.0, 60.0),
            ("opponent.moving_horizon", o.moving_horizon, 0.0, 60.0),
            (
                "opponent.full_horizon_speed",
                o.full_horizon_speed,
                0.0,
                100.0,
            ),
            ("opponent.speed_margin", o.speed_margin, 0.0, 10.0),
            (
                "own_planned_margin",
                self.own_planned_margin,
                0.0,
                MAX_DISTANCE,
            ),
            (
                "own_standing_margin",
                self.own_standing_margin,
                0.0,
                MAX_DISTANCE,
            ),
            ("own_margin_per_speed", self.own_margin_per_speed, 0.0, 10.0),
            ("ball.acc_slide", b.acc_slide, MIN_BALL_ACC, MAX_BALL_ACC),
            ("ball.acc_roll", b.acc_roll, MIN_BALL_ACC, MAX_BALL_ACC),
            ("ball.k_switch", b.k_switch, 0.0, 1.0),
            ("ball_radius", self.ball_radius, 0.0, MAX_DISTANCE),
            ("stop_ball_radius", self.stop_ball_radius, 0.0, MAX_DISTANCE),
            ("stop_speed", self.stop_speed, 1e-3, 100.0),
            ("rule_margin", self.rule_margin, 0.0, MAX_DISTANCE),
            (
                "rule_destination_clearance",
                self.rule_destination_clearance,
                0.0,
                MAX_DISTANCE,
            ),
        ];
        for (name, value, lo, hi) in checks {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(PlanError::InvalidParam { name, value });
            }
        }
        let c = self.stop_destination_clearance;
        if !(c.is_finite() && (0.0..=MAX_DISTANCE).contains(&c)) {
            return Err(PlanError::InvalidParam {
                name: "stop_destination_clearance",
                value: c,
            });
        }
        for (name, l) in [("limits", self.limits), ("rot_limits", self.rot_limits)] {
            Limits::new(l.vmax, l.amax).map_err(|_| PlanError::InvalidParam {
                name,
                value: l.vmax.min(l.amax),
            })?;
        }
        self.planner.validate()
    }
}
