//! The simulated world of velocity-commanded robots (what `sim serve` and the closed-loop
//! evaluation run): robots of both teams driven through [`RobotDynamics`] by velocity
//! commands, or moving with constant velocity and bouncing off the field lines (a
//! scenario's unplanned robots); the ball on the two-phase [`BallModel`], pushed by robots
//! and reflected by the boundary walls; robot-robot contacts on the one contact model
//! ([`crate::contact`]), separated and counted.

use crate::contact::{self, ContactState, CRASH_SPEED};
use crate::dynamics::{DriveState, RobotDynamics, VelCommand};
use glam::DVec2;
use sslplan_world::{BallModel, Field, RobotId, Team, BALL_RADIUS, ROBOT_RADIUS};

/// One simulated robot (SI, field frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimRobot {
    /// Team.
    pub team: Team,
    /// Id.
    pub id: RobotId,
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Orientation (rad).
    pub orientation: f64,
    /// Angular velocity (rad/s).
    pub angular: f64,
    /// The last command and when it arrived (sim time, s).
    pub command: Option<(VelCommand, f64)>,
    /// On the field.
    pub present: bool,
    /// Moves with its velocity, bouncing off the field lines, instead of taking commands.
    pub constant_velocity: bool,
    /// The lagged setpoint of the drive (see [`DriveState::setpoint`]).
    pub setpoint: (DVec2, f64),
}

impl SimRobot {
    /// A robot at rest at `pos` facing `orientation`.
    pub fn new(team: Team, id: RobotId, pos: DVec2, orientation: f64) -> Self {
        SimRobot {
            team,
            id,
            pos,
            vel: DVec2::ZERO,
            orientation,
            angular: 0.0,
            command: None,
            present: true,
            constant_velocity: false,
            setpoint: (DVec2::ZERO, 0.0),
        }
    }
}

/// One robot-robot contact as it began.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactEvent {
    /// Simulated time (s).
    pub time: f64,
    /// The two robots.
    pub robots: [(Team, RobotId); 2],
    /// Closing speed at the start of the contact (m/s).
    pub closing_speed: f64,
}

/// Most contact events kept in [`World::contact_log`].
pub const MAX_CONTACT_LOG: usize = 256;

/// Contact counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ContactStats {
    /// Robot pairs that came into contact (counted once per contact).
    pub contacts: u64,
    /// Of those, with closing speed above [`CRASH_SPEED`].
    pub crashes: u64,
}

/// The kick-off formation: robot `i` of `n` on its own half (blue on negative x), in rows.
pub fn kickoff_position(field: &Field, team: Team, i: u32, n: u32) -> DVec2 {
    let half = field.length / 2.0;
    let rows = n.div_ceil(4).max(1);
    let row = i / 4;
    let col = i % 4;
    let in_row = (n - row * 4).min(4);
    // Rows between 0.8 m from the center line and the defense area.
    let x = -(0.8 + (half - 2.2) * f64::from(row + 1) / f64::from(rows + 1));
    let y = (f64::from(col) - f64::from(in_row - 1) / 2.0) * (field.width / 5.0);
    let p = DVec2::new(x, y);
    match team {
        Team::Blue => p,
        Team::Yellow => -p,
    }
}

/// The simulated world.
#[derive(Debug, Clone)]
pub struct World {
    field: Field,
    /// The robots' dynamics.
    pub dynamics: RobotDynamics,
    ball_model: BallModel,
    /// Robots of both teams.
    pub robots: Vec<SimRobot>,
    /// Ball position (m); change it with [`World::set_ball`].
    pub ball_pos: DVec2,
    /// Ball velocity (m/s).
    pub ball_vel: DVec2,
    /// The ball's last free start (position, velocity, time): it rolls on the two-phase model
    /// from there until something touches it.
    ball_kick: (DVec2, DVec2, f64),
    /// Simulated time since start (s).
    pub time: f64,
    /// Speed factor of simulated time against wall-clock time.
    pub speed: f64,
    contacts: ContactState,
    stats: ContactStats,
    /// The first [`MAX_CONTACT_LOG`] contacts.
    pub contact_log: Vec<ContactEvent>,
}

impl World {
    /// An empty world on `field` with the ball at rest at the center.
    pub fn new(field: Field, dynamics: RobotDynamics, ball_model: BallModel) -> Self {
        World {
            field,
            dynamics,
            ball_model,
            robots: Vec::new(),
            ball_pos: DVec2::ZERO,
            ball_vel: DVec2::ZERO,
            ball_kick: (DVec2::ZERO, DVec2::ZERO, 0.0),
            time: 0.0,
            speed: 1.0,
            contacts: ContactState::default(),
            stats: ContactStats::default(),
            contact_log: Vec::new(),
        }
    }

    /// `n` robots per team (at most 16) in kick-off formation, facing the opponent goal.
    pub fn with_kickoff(mut self, n: u32) -> Self {
        let n = n.min(16);
        for team in [Team::Blue, Team::Yellow] {
            let facing = match team {
                Team::Blue => 0.0,
                Team::Yellow => std::f64::consts::PI,
            };
            for i in 0..n {
                let p = kickoff_position(&self.field, team, i, n);
                self.add_robot(SimRobot::new(team, i, p, facing));
            }
        }
        self
    }

    /// Adds a robot (an overlap with robots already there is not a contact).
    pub fn add_robot(&mut self, r: SimRobot) -> usize {
        self.robots.push(r);
        let touching = ContactState::new(self.robots.iter().map(|r| r.pos));
        self.contacts = touching;
        self.robots.len() - 1
    }

    /// The field.
    pub fn field(&self) -> &Field {
        &self.field
    }

    /// The ball model.
    pub fn ball_model(&self) -> &BallModel {
        &self.ball_model
    }

    /// Contact counters so far.
    pub fn contact_stats(&self) -> ContactStats {
        self.stats
    }

    /// The index of robot `id` of `team`.
    pub fn robot_index(&self, team: Team, id: RobotId) -> Option<usize> {
        self.robots
            .iter()
            .position(|r| r.team == team && r.id == id)
    }

    /// Gives robot `id` of `team` a command now; `false` when there is no such robot.
    pub fn command(&mut self, team: Team, id: RobotId, c: VelCommand) -> bool {
        let t = self.time;
        match self.robot_index(team, id) {
            Some(k) => {
                self.robots[k].command = Some((c, t));
                true
            }
            None => false,
        }
    }

    /// Puts the ball at `pos` with velocity `vel` (m, m/s), starting a new free roll.
    pub fn set_ball(&mut self, pos: DVec2, vel: DVec2) {
        self.ball_pos = pos;
        self.ball_vel = vel;
        self.ball_kick = (pos, vel, self.time);
    }

    /// Advances the simulation by `dt` simulated seconds (ignored unless finite and > 0).
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let (d, now) = (self.dynamics, self.time);
        let wall = self.field.boundary().grown(-ROBOT_RADIUS);
        let play = self.field.playing_area().grown(-ROBOT_RADIUS);
        for r in self.robots.iter_mut().filter(|r| r.present) {
            if r.constant_velocity {
                bounce(r, play, dt);
                continue;
            }
            let cmd = r
                .command
                .and_then(|(c, t)| (now - t <= d.watchdog).then_some(c));
            let mut s = DriveState {
                pos: r.pos,
                vel: r.vel,
                orientation: r.orientation,
                angular: r.angular,
                setpoint: r.setpoint,
            };
            d.step(&mut s, cmd, dt);
            (r.pos, r.vel, r.orientation, r.angular, r.setpoint) =
                (s.pos, s.vel, s.orientation, s.angular, s.setpoint);
            // Boundary walls.
            if !wall.contains(r.pos) {
                r.pos = wall.clamp(r.pos);
                r.vel = DVec2::ZERO;
            }
        }
        self.robot_contacts();
        self.step_ball(dt);
        self.time += dt;
    }

    fn robot_contacts(&mut self) {
        let n = self.robots.len();
        self.contacts.resize(n);
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (self.robots[i], self.robots[j]);
                // Two constant-velocity robots pass through each other unobserved.
                if !(a.present && b.present) || (a.constant_velocity && b.constant_velocity) {
                    continue;
                }
                let start = self.contacts.update((i, a.pos, a.vel), (j, b.pos, b.vel));
                if let Some(c) = start {
                    self.stats.contacts += 1;
                    self.stats.crashes += u64::from(c.closing_speed > CRASH_SPEED);
                    if self.contact_log.len() < MAX_CONTACT_LOG {
                        self.contact_log.push(ContactEvent {
                            time: self.time,
                            robots: [(a.team, a.id), (b.team, b.id)],
                            closing_speed: c.closing_speed,
                        });
                    }
                }
                if !self.contacts.touching(i, j) {
                    continue;
                }
                // A constant-velocity robot is not pushed; two of them pass through.
                let share_a = match (a.constant_velocity, b.constant_velocity) {
                    (true, _) => 0.0,
                    (false, true) => 1.0,
                    (false, false) => 0.5,
                };
                let (lo, hi) = self.robots.split_at_mut(j);
                let (ra, rb) = (&mut lo[i], &mut hi[0]);
                contact::separate(
                    (&mut ra.pos, &mut ra.vel),
                    (&mut rb.pos, &mut rb.vel),
                    share_a,
                );
            }
        }
    }

    fn step_ball(&mut self, dt: f64) {
        let t_end = self.time + dt;
        let (p0, v0, t0) = self.ball_kick;
        let traj = self.ball_model.trajectory(p0, v0);
        self.ball_pos = traj.position(t_end - t0);
        self.ball_vel = traj.velocity(t_end - t0);
        let free = (self.ball_pos, self.ball_vel);
        // Robots push the ball (robots are heavy: the ball takes their normal velocity).
        for r in self.robots.iter().filter(|r| r.present) {
            let d = self.ball_pos - r.pos;
            let dist = d.length();
            let min = ROBOT_RADIUS + BALL_RADIUS;
            if dist < min {
                let n = if dist > 1e-9 { d / dist } else { DVec2::X };
                self.ball_pos = r.pos + n * min;
                let rel = (self.ball_vel - r.vel).dot(n);
                if rel < 0.0 {
                    self.ball_vel -= 1.5 * rel * n;
                }
            }
        }
        // Walls reflect.
        let wall = self.field.boundary().grown(-BALL_RADIUS);
        if self.ball_pos.x < wall.min.x || self.ball_pos.x > wall.max.x {
            self.ball_vel.x *= -0.5;
        }
        if self.ball_pos.y < wall.min.y || self.ball_pos.y > wall.max.y {
            self.ball_vel.y *= -0.5;
        }
        self.ball_pos = wall.clamp(self.ball_pos);
        if (self.ball_pos, self.ball_vel) != free {
            // Touched: a new free roll from here.
            self.ball_kick = (self.ball_pos, self.ball_vel, t_end);
        }
    }
}

/// Constant velocity, reflected at the field lines (position and velocity).
fn bounce(r: &mut SimRobot, play: sslplan_world::Rect, dt: f64) {
    (r.pos, r.vel) = bounce_step(r.pos, r.vel, play, dt);
}

/// One step `dt` (s) of a robot at constant velocity `vel` (m/s) from `pos` (m), reflected
/// at the edges of `play` (position and velocity mirrored), then kept inside it. The one
/// motion of robots without a planner, for both ways robots execute.
pub(crate) fn bounce_step(
    pos: DVec2,
    vel: DVec2,
    play: sslplan_world::Rect,
    dt: f64,
) -> (DVec2, DVec2) {
    if vel == DVec2::ZERO {
        return (pos, vel);
    }
    let (x, vx) = reflect(pos.x + vel.x * dt, vel.x, play.min.x, play.max.x);
    let (y, vy) = reflect(pos.y + vel.y * dt, vel.y, play.min.y, play.max.y);
    (
        DVec2::new(x, y).clamp(play.min, play.max),
        DVec2::new(vx, vy),
    )
}

/// One coordinate `p` moving at `v` mirrored at the edge of `[lo, hi]` it crossed, its
/// velocity turned back inside.
fn reflect(p: f64, v: f64, lo: f64, hi: f64) -> (f64, f64) {
    if p < lo {
        (2.0 * lo - p, v.abs())
    } else if p > hi {
        (2.0 * hi - p, -v.abs())
    } else {
        (p, v)
    }
}

#[cfg(test)]
mod tests;
