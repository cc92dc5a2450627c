//! Scenarios: who is on the field, where they start, where the planner-controlled robots go.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use sslplan_trajectory::{Compact, Limits};
use sslplan_world::constellation::{self, Constellation};
use sslplan_world::{Field, ROBOT_RADIUS};

/// The two teams as the simulator sees them (the constellations' sides): `Own` is the team
/// whose robot 0 the benchmarks follow, `Opponent` the other one. In `rows` both teams are
/// planner-controlled; each plans with its own team as own robots. In world snapshots `Own`
/// plays blue and `Opponent` yellow ([`crate::sim::team_of`]).
pub use sslplan_world::constellation::Side;

/// How a robot moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Planner-controlled: plans every tick towards `dest` (m) under `limits`.
    Planned {
        /// Destination (m).
        dest: DVec2,
        /// Translational limits.
        limits: Limits,
    },
    /// Moves with constant velocity (the robot's `start_vel`, m/s), bouncing off the field
    /// border; at rest when the velocity is zero.
    ConstantVelocity,
}

impl Motion {
    /// The limits of a planner-controlled robot.
    pub fn limits(&self) -> Option<Limits> {
        match self {
            Motion::Planned { limits, .. } => Some(*limits),
            Motion::ConstantVelocity => None,
        }
    }
}

/// One robot of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSetup {
    /// Robot id (unique within its side).
    pub id: u32,
    /// Its team.
    pub side: Side,
    /// Start position (m).
    pub start: DVec2,
    /// Start velocity (m/s).
    pub start_vel: DVec2,
    /// How it moves.
    pub motion: Motion,
}

impl RobotSetup {
    /// Whether a planner controls the robot.
    pub fn is_planned(&self) -> bool {
        matches!(self.motion, Motion::Planned { .. })
    }

    /// The destination of a planner-controlled robot.
    pub fn dest(&self) -> Option<DVec2> {
        match self.motion {
            Motion::Planned { dest, .. } => Some(dest),
            Motion::ConstantVelocity => None,
        }
    }
}

/// The ball at the start of a run (moves on the two-phase ball model).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallSetup {
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
}

/// A complete scenario for one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Field geometry.
    pub field: Field,
    /// Whether the defense areas are obstacles for planner-controlled robots (and entries
    /// into them are counted).
    pub defense_areas: bool,
    /// All robots, planner-controlled or not.
    pub robots: Vec<RobotSetup>,
    /// The ball, if any.
    pub ball: Option<BallSetup>,
    /// A run that has not reached within this time (s) counts as not reached.
    pub time_limit_s: f64,
}

/// Default limits of planner-controlled robots in the benchmarks: 3 m/s, 3 m/s^2.
pub const DEFAULT_LIMITS: Limits = Limits {
    vmax: 3.0,
    amax: 3.0,
};

/// Default time limit of a run (s).
pub const DEFAULT_TIME_LIMIT_S: f64 = 30.0;

/// What makes a scenario impossible to run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{place}: {message}")]
pub struct ScenarioError {
    /// Where, for example `robots[2].dest`.
    pub place: String,
    /// What is wrong.
    pub message: String,
}

impl ScenarioError {
    pub(crate) fn new(place: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError {
            place: place.into(),
            message: message.into(),
        }
    }
}

impl Scenario {
    /// The planner-controlled robots' indices into `robots`.
    pub fn planned_indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.robots
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_planned())
            .map(|(i, _)| i)
    }

    /// Checks the scenario can be run: finite numbers, a valid field, every robot and
    /// destination inside the field, no two robots overlapping at the start, no robot
    /// starting inside a defense area that is an obstacle, unique ids per side, valid limits
    /// and time limit. `place` of the error names the robot by its index in `robots`.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.field
            .validate()
            .map_err(|m| ScenarioError::new("field", m))?;
        crate::bounds::check(self)?;
        if !(self.time_limit_s.is_finite() && self.time_limit_s > 0.0) {
            return Err(ScenarioError::new(
                "time_limit_s",
                format!("must be finite and > 0, got {}", Compact(self.time_limit_s)),
            ));
        }
        if self.time_limit_s > 3600.0 {
            return Err(ScenarioError::new(
                "time_limit_s",
                format!("at most 3600 s, got {}", Compact(self.time_limit_s)),
            ));
        }
        if self.robots.iter().filter(|r| r.is_planned()).count() == 0 {
            return Err(ScenarioError::new(
                "robots",
                "no planner-controlled robot: nothing to evaluate",
            ));
        }
        let inside = self.field.boundary().grown(-ROBOT_RADIUS);
        let das = [
            self.field.own_defense_area(),
            self.field.opponent_defense_area(),
        ];
        for (i, r) in self.robots.iter().enumerate() {
            let place = format!("robots[{i}]");
            let finite = |name: &str, v: DVec2| {
                if v.is_finite() {
                    Ok(())
                } else {
                    Err(ScenarioError::new(
                        format!("{place}.{name}"),
                        format!("must be finite, got [{}, {}]", Compact(v.x), Compact(v.y)),
                    ))
                }
            };
            finite("start", r.start)?;
            finite("start_vel", r.start_vel)?;
            if !inside.contains(r.start) {
                return Err(ScenarioError::new(
                    format!("{place}.start"),
                    format!(
                        "[{}, {}] is outside the field (the robot must fit inside the \
                         boundary walls)",
                        Compact(r.start.x),
                        Compact(r.start.y)
                    ),
                ));
            }
            if let Motion::Planned { dest, limits } = r.motion {
                finite("dest", dest)?;
                if !inside.contains(dest) {
                    return Err(ScenarioError::new(
                        format!("{place}.dest"),
                        format!(
                            "[{}, {}] is outside the field",
                            Compact(dest.x),
                            Compact(dest.y)
                        ),
                    ));
                }
                limits
                    .validate()
                    .map_err(|e| ScenarioError::new(format!("{place}.limits"), e.to_string()))?;
                if self.defense_areas {
                    for da in das {
                        if da.contains(dest) {
                            return Err(ScenarioError::new(
                                format!("{place}.dest"),
                                format!(
                                    "[{}, {}] is inside a defense area, which is an obstacle",
                                    dest.x, dest.y
                                ),
                            ));
                        }
                        if da.contains(r.start) {
                            return Err(ScenarioError::new(
                                format!("{place}.start"),
                                format!(
                                    "[{}, {}] is inside a defense area, which is an obstacle",
                                    Compact(r.start.x),
                                    Compact(r.start.y)
                                ),
                            ));
                        }
                    }
                }
            }
            for (j, o) in self.robots.iter().enumerate().take(i) {
                if o.side == r.side && o.id == r.id {
                    return Err(ScenarioError::new(
                        format!("{place}.id"),
                        format!(
                            "id {} is used twice in team {} (also robots[{j}])",
                            r.id,
                            r.side.as_str()
                        ),
                    ));
                }
                if (o.start - r.start).length() < 2.0 * ROBOT_RADIUS {
                    return Err(ScenarioError::new(
                        format!("{place}.start"),
                        format!(
                            "overlaps robots[{j}] at the start (centers {:.3} m apart, \
                             less than two robot radii)",
                            (o.start - r.start).length()
                        ),
                    ));
                }
            }
        }
        if let Some(b) = &self.ball {
            if !(b.pos.is_finite() && b.vel.is_finite()) {
                return Err(ScenarioError::new(
                    "ball",
                    "position and velocity must be finite",
                ));
            }
            if !self.field.boundary().contains(b.pos) {
                return Err(ScenarioError::new(
                    "ball.pos",
                    format!(
                        "[{}, {}] is outside the field",
                        Compact(b.pos.x),
                        Compact(b.pos.y)
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// A benchmark constellation as a scenario: robot 0 planner-controlled from `start` to
/// `dest` with [`DEFAULT_LIMITS`], every other robot standing still, the ball at rest, the
/// defense areas as obstacles when the constellation has one.
pub fn from_constellation(c: &Constellation) -> Scenario {
    let robots = c
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let side = r.side;
            let motion = if i == 0 {
                Motion::Planned {
                    dest: c.dest,
                    limits: DEFAULT_LIMITS,
                }
            } else {
                Motion::ConstantVelocity
            };
            RobotSetup {
                id: r.id,
                side,
                start: r.pos,
                start_vel: DVec2::ZERO,
                motion,
            }
        })
        .collect();
    Scenario {
        field: c.field,
        defense_areas: c.defense_area.is_some(),
        robots,
        ball: Some(BallSetup {
            pos: c.ball,
            vel: DVec2::ZERO,
        }),
        time_limit_s: DEFAULT_TIME_LIMIT_S,
    }
}

/// The paper's random crowded constellation number `seed` (section 2.7, figure 4; see
/// [`sslplan_world::constellation::random`]).
pub fn random(seed: u64) -> Scenario {
    from_constellation(&constellation::random(seed))
}

/// The wall of figure 5 (see [`sslplan_world::constellation::wall`]).
pub fn wall() -> Scenario {
    from_constellation(&constellation::wall())
}

/// The `rows` scenario (the paper's 16 vs 16 video): two teams of `per_team` (at most 16)
/// planner-controlled robots on a Division A field. Each team starts spread over its own
/// half on a jittered 4 x 4 grid drawn from `seed`, and every robot is sent to a slot of a row on
/// the other side of the half-way line (own team to x = +1.0 m, opponents to x = -1.0 m,
/// slots 0.5 m apart, dealt in a random order per team), so all robots cross each other. The
/// ball lies at the center.
pub fn rows(seed: u64, per_team: usize) -> Scenario {
    use rand::seq::SliceRandom;
    use rand::{Rng, SeedableRng};
    let per_team = per_team.clamp(1, 16);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let field = Field::DIVISION_A;
    let mut robots = Vec::with_capacity(2 * per_team);
    for side in [Side::Own, Side::Opponent] {
        let sign = if side == Side::Own { -1.0 } else { 1.0 };
        // A 4 x 4 grid over x in [0.5, 3.8] m from the half-way line (clear of the defense
        // area), y in [-3.6, 3.6] m; each cell's robot jittered by up to 0.2 m. Slots are
        // dealt in a random order per team, so that no robot meets its mirror image head-on.
        let mut slots: Vec<usize> = (0..per_team).collect();
        slots.shuffle(&mut rng);
        for (k, slot) in slots.iter().enumerate() {
            let (gx, gy) = ((k / 4) as f64, (k % 4) as f64);
            let jitter = DVec2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
            let start = DVec2::new(sign * (0.5 + 1.1 * gx), -3.6 + 2.4 * gy) + jitter;
            // Row slots: 0.5 m apart along y, centered, on the other side.
            let slot_y = (*slot as f64 - (per_team as f64 - 1.0) / 2.0) * 0.5;
            let dest = DVec2::new(-sign * 1.0, slot_y);
            robots.push(RobotSetup {
                id: k as u32,
                side,
                start,
                start_vel: DVec2::ZERO,
                motion: Motion::Planned {
                    dest,
                    limits: DEFAULT_LIMITS,
                },
            });
        }
    }
    Scenario {
        field,
        defense_areas: true,
        robots,
        ball: Some(BallSetup {
            pos: DVec2::ZERO,
            vel: DVec2::ZERO,
        }),
        time_limit_s: DEFAULT_TIME_LIMIT_S,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_is_valid_and_every_robot_crosses_the_half_way_line() {
        for seed in 0..20 {
            let s = rows(seed, 16);
            assert_eq!(s.robots.len(), 32);
            s.validate().unwrap();
            for r in &s.robots {
                let d = r.dest().unwrap();
                assert!(r.start.x * d.x < 0.0, "{r:?} does not cross");
            }
            // destinations pairwise at least 0.5 m apart within a team
            for a in &s.robots {
                for b in &s.robots {
                    if a.side == b.side && a.id != b.id {
                        assert!((a.dest().unwrap() - b.dest().unwrap()).length() >= 0.5 - 1e-9);
                    }
                }
            }
        }
        assert_eq!(rows(7, 16), rows(7, 16));
        assert_ne!(rows(7, 16), rows(8, 16));
    }

    #[test]
    fn benchmark_scenarios_are_valid_and_deterministic() {
        for seed in 0..50 {
            let s = random(seed);
            s.validate().unwrap();
            assert_eq!(s, random(seed));
            assert_eq!(s.planned_indices().collect::<Vec<_>>(), vec![0]);
            assert_eq!(s.robots[0].start, DVec2::new(-5.75, -4.25));
            assert_eq!(s.robots[0].dest(), Some(DVec2::new(-0.25, 4.25)));
            let own = s.robots.iter().filter(|r| r.side == Side::Own).count();
            assert_eq!((own, s.robots.len()), (16, 32));
            assert!(s.robots.iter().all(|r| r.start_vel == DVec2::ZERO));
            assert!(s.defense_areas);
        }
        assert_ne!(random(1), random(2));
        // The spacing rules, checked on the scenario the simulator runs.
        for seed in 100..140 {
            let s = random(seed);
            let (start, dest) = (DVec2::new(-5.75, -4.25), DVec2::new(-0.25, 4.25));
            let ball = s.ball.unwrap().pos;
            assert!(ball.distance(start) >= 0.5 && ball.distance(dest) >= 0.5);
            assert!(!(ball.x <= -4.2 && ball.y.abs() <= 1.8));
            for (i, r) in s.robots.iter().enumerate().skip(1) {
                let p = r.start;
                assert!((-6.0..=0.0).contains(&p.x) && (-4.5..=4.5).contains(&p.y));
                assert!(p.distance(start) >= 0.5 && p.distance(dest) >= 0.5);
                assert!(p.distance(ball) >= 0.112);
                assert!(
                    !(p.x <= -4.2 + 0.1 && p.y.abs() <= 1.8 + 0.1),
                    "seed {seed}: {p}"
                );
                for o in &s.robots[1..i] {
                    assert!(o.start.distance(p) >= 0.2, "seed {seed}");
                }
            }
        }
        let w = wall();
        w.validate().unwrap();
        assert_eq!(w.robots.len(), 32);
        for k in 0..31 {
            let p = w.robots[k + 1].start;
            assert!((p.x + 3.0).abs() < 1e-12);
            assert!((p.y - (-4.41 + 0.25 * k as f64)).abs() < 1e-9);
        }
    }

    #[test]
    fn impossible_scenarios_are_reported_with_place() {
        let mut s = rows(1, 2);
        s.robots[1].start = DVec2::new(20.0, 0.0);
        let e = s.validate().unwrap_err();
        assert_eq!(e.place, "robots[1].start");
        let mut s = rows(1, 2);
        s.robots[0].motion = Motion::Planned {
            dest: DVec2::new(-5.9, 0.0),
            limits: DEFAULT_LIMITS,
        };
        assert_eq!(s.validate().unwrap_err().place, "robots[0].dest");
        let mut s = rows(1, 2);
        s.robots[1].start = s.robots[0].start + DVec2::new(0.1, 0.0);
        assert_eq!(s.validate().unwrap_err().place, "robots[1].start");
        let mut s = rows(1, 2);
        s.time_limit_s = f64::NAN;
        assert!(s.validate().is_err());
    }
}
