//! The planner's parameters ([`PlannerParams`]) with the paper's defaults, and the bounds
//! that keep every buffer and loop of a call finite.

use crate::PlanError;

/// How intermediate destinations are generated (section 2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// On rings around the robot, relative to the direction to the destination: angles
    /// `0, ±angle_step, ±2 angle_step, ...` (`num_angles` of them) times distances
    /// `distance_offset + k * distance_step`, `k < num_distances` (figure 2).
    Systematic,
    /// The same number of points, uniformly distributed in area over the annulus between
    /// `distance_offset` and the largest ring's distance `distance_offset + (num_distances -
    /// 1) * distance_step` around the robot (angle uniform, radius the square root of a
    /// uniform draw between the squared radii), from a ChaCha8 generator seeded with
    /// `random_seed` plus the planner's call count (deterministic).
    Random,
}

/// Planner parameters; every default is the paper's where the paper gives a number, and
/// marked "ours" otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlannerParams {
    /// Collision lookahead t_cl (s), eq. (3) and (4). Default 3.0.
    pub collision_lookahead: f64,
    /// Step of the collision check along a candidate (s). Default 0.1.
    pub collision_step: f64,
    /// Test at each collision step the motion since the previous step (the segment, relative
    /// to each moving circle) instead of the point alone, so that nothing slips between two
    /// steps (0.3 m apart at 3 m/s). Ours; `false` gives the paper's point check. Default
    /// true.
    pub swept_collision_check: bool,
    /// Step of the switch time along the first trajectory (s). Default 0.2.
    pub switch_step: f64,
    /// Finer switch step for re-evaluating the previous intermediate destination
    /// (hysteresis, s). Default 0.0625.
    pub hysteresis_step: f64,
    /// The previous intermediate destination is kept unless the new best penalty is lower by
    /// more than this (s). Default 0.15.
    pub hysteresis_bonus: f64,
    /// Hysteresis (ours): a candidate through the previous intermediate destination whose
    /// only collision lies in the last this many seconds of the lookahead is compared
    /// without eq. (2) and (4) (its reported penalty stays eq. (6)). As the lookahead moves
    /// on with time it uncovers obstacles just behind the end of the previous plan's checked
    /// part; without this grace the continuation of the previous plan then loses 5 s at once
    /// and the robot keeps choosing plans that end their checked part just short of the
    /// obstacle, and stalls in crowds. After the paper's remark (section 2.3) that a
    /// collision far ahead is acceptable. 0 turns it off. Default 0.2.
    pub previous_collision_grace: f64,
    /// Hysteresis (ours): the direct trajectory, when it continues the previous plan (that
    /// plan was direct, or its switch time has passed and the state was not reset), is
    /// compared with the same grace as the previous intermediate destination's candidates
    /// ([`Self::previous_collision_grace`]). Without it, once the switch time of the kept
    /// plan has passed its continuation loses 5 s for a collision just uncovered at the end
    /// of the lookahead while the previous destination's candidates, which now have to turn
    /// back to a point beside the robot, keep the grace: the robot then brakes towards
    /// intermediate destinations right next to it frame after frame and crawls. `false` (or
    /// a grace of 0) gives the paper's comparison. Default true.
    pub direct_continuation_grace: bool,
    /// Hysteresis (ours): once a call has chosen a continuation of the previous plan whose
    /// collision was graced, the continuation keeps being compared without eq. (2) while its
    /// collision is at least this far ahead (s; eq. (4) then counts, so that the collision
    /// coming closer hands over smoothly to a collision-free alternative). Without it the
    /// grace only covers the last [`Self::previous_collision_grace`] seconds of the
    /// lookahead, and the robot delays its plan frame after frame to keep the collision
    /// there: it crawls towards a gap it could pass at speed. After the paper's remark that
    /// a collision far ahead is fine (section 2.3). A value at least
    /// `collision_lookahead - previous_collision_grace` turns it off. Default 2.5 (measured:
    /// 1.0 or 2.0 let one of the 1000 random runs commit to a plan grazing an obstacle at
    /// speed, which the next frame's direct trajectory, generated anew, no longer cleared).
    pub committed_collision_time: f64,
    /// Whether [`Self::committed_collision_time`] also covers collisions with obstacles
    /// that move (ours). A collision 2.5 s ahead with a robot at rest stays where it is,
    /// but one with a robot coming the other way closes in at both speeds, and by
    /// the time the grace ends there is no room left to avoid it (crossing teams in
    /// `rows`). `false`: only collisions with obstacles at rest are committed to, and a
    /// collision with a moving obstacle keeps the grace of the last
    /// [`Self::previous_collision_grace`] seconds only. Default false.
    pub committed_moving_obstacles: bool,
    /// Penalty of a present collision, eq. (2) (s). Default 5.0.
    pub collision_penalty: f64,
    /// Factor of the front collision duration, eq. (5). Default 3.0.
    pub front_collision_factor: f64,
    /// Penalty of a trajectory that leaves the area the field border obstacles allow
    /// further than its start does (s, ours; [`crate::Penalty::border`]), plus as much
    /// again per metre beyond. It is added on top of eq. (2) to (5), checked over the whole
    /// trajectory, not only the lookahead, and is larger than the penalty of any path that
    /// stays in the area (eq. (1) to (5) add up to less than 100 s on any SSL field), so
    /// the border is hard: the robot leaves the area only when every candidate does.
    /// Default 1000.
    pub border_penalty: f64,
    /// Systematic or random intermediate destinations. Default systematic (RoboCup 2018).
    pub sampling: Sampling,
    /// Angle step of the systematic destinations (rad). Default 0.4.
    pub angle_step: f64,
    /// Number of angles (0, ±1, ±2 ... steps). Default 15 (up to ±2.8 rad, below pi).
    pub num_angles: u32,
    /// Distance of the first ring from the robot center (m). Default 0.1.
    pub distance_offset: f64,
    /// Distance between rings (m). Default 1.0.
    pub distance_step: f64,
    /// Number of rings. Default 4 (0.1, 1.1, 2.1, 3.1 m).
    pub num_distances: u32,
    /// Once the robot has followed the global path for 10 calls in a row on candidates
    /// that drive freely to their first waypoint, the systematic search rates only the angles
    /// below this index (0, ±1, ... steps from the direction to the destination) on every
    /// ring: it only has to notice when the way has cleared (ours). 0 or at least
    /// `num_angles`: all. Default 5 (20 of the 60 destinations).
    pub global_follow_angles: u32,
    /// Seed of [`Sampling::Random`]. Default 0.
    pub random_seed: u64,
    /// Reset the assumed state from the measurement when the position differs by more than
    /// this (m). Default 0.1.
    pub reset_position_threshold: f64,
    /// ... or the velocity by more than this (m/s). Default 0.3.
    pub reset_velocity_threshold: f64,
    /// Safety (ours, section 2.6 gives no numbers): a collision on the chosen trajectory
    /// sooner than this (s) with a robot or the ball reduces the velocity limit. Default 0.6.
    pub slow_down_time: f64,
    /// ... and with a static obstacle, border or defense area (s). Default 0.3.
    pub slow_down_time_static: f64,
    /// Velocity limit factor while slowing down (of `limits.vmax`). Default 0.5.
    pub slow_down_factor: f64,
    /// A collision sooner than this (s) at a speed above [`Self::emergency_brake_speed`]
    /// triggers the emergency brake (ours). Default 0.2.
    pub emergency_brake_time: f64,
    /// Minimum speed for the emergency brake (m/s, ours). Default 1.0.
    pub emergency_brake_speed: f64,
    /// Ours: a first collision with a moving opponent whose closing speed (along the line of
    /// centres, from our plan and its prediction) exceeds this (m/s) brakes once the
    /// collision is no further than the time to shed the excess at `amax` plus
    /// [`Self::moving_brake_margin`]. Default 1.5, the rules' crash speed.
    pub moving_brake_closing_speed: f64,
    /// ... the margin (s). Default 0.25.
    pub moving_brake_margin: f64,
    /// Ours: a moving opponent that the chosen trajectory passes closer than this (m, beyond
    /// the obstacle's radius) counts for that brake as a collision at the closest approach:
    /// a near miss at a closing speed above [`Self::moving_brake_closing_speed`] has no room
    /// for the opponent's prediction error (a braking opponent is predicted on at its
    /// filtered velocity for the latency and the lookahead). 0 turns it off. Default 0 (the
    /// simulator's planners see every robot where it is); the live loop's model
    /// ([`MOVING_BRAKE_CLEARANCE_LIVE`]) uses 0.15, as it plans on a world predicted over
    /// its latency.
    pub moving_brake_clearance: f64,
    /// Most trajectories one call generates (and steps), the direct one, first parts and
    /// two-part candidates counted as in [`crate::PlanCounters::trajectories_generated`]
    /// (ours). When the search reaches it, it stops and the call returns the best candidate
    /// rated so far (at least the direct trajectory) with its safety verdict, and sets
    /// [`crate::PlanCounters::work_cap_hit`]. It bounds a call's work whatever the input:
    /// with `n` obstacles and `s` collision steps a call makes at most about
    /// `max_trajectories_per_call * s * n` collision checks. Default 3000: the benchmarks
    /// need at most 794 (`random` 535, `wall` 589, `rows` 794), absurd inputs (a start
    /// velocity of 1e6 m/s) over 60,000. Must be at least 1.
    pub max_trajectories_per_call: u32,
    /// Most cells of the global path's clearance grid one call's searches close (A*,
    /// ours). A search that reaches it is kept and continued in the next call from where
    /// it stopped, while the grid, the destination cell and (within 0.3 m) the start are
    /// the same; meanwhile the call uses the route found before for the same destination,
    /// or, without one, the search's own choice, and sets
    /// [`crate::PlanCounters::grid_cap_hit`]. With it and
    /// [`Self::max_trajectories_per_call`] no input makes one call's work unbounded: the
    /// grid has at most 20,000 cells, each closed cell relaxes 8 neighbours. Default
    /// 4000 (about 0.3 ms): the trap library's largest search closes about 14,000 cells
    /// (the lattice without a way), `random` at most 3,000. Must be at least 1.
    pub max_grid_cells_per_call: u32,
    /// Destinations inside a defense area or outside the field border obstacle are moved
    /// this far beyond the border of the obstacle (m, ours). Default 0.01.
    pub destination_clearance: f64,
    /// Collision stepping tests the circle obstacles several at a time, from samples
    /// shared by the team's robots (ours; the same verdicts as one at a time). `false`: the
    /// scalar loop, kept as the baseline of `sslplan bench plan`. Default true.
    pub batched_stepping: bool,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            collision_lookahead: 3.0,
            collision_step: 0.1,
            swept_collision_check: true,
            switch_step: 0.2,
            hysteresis_step: 0.0625,
            hysteresis_bonus: 0.15,
            previous_collision_grace: 0.2,
            direct_continuation_grace: true,
            committed_collision_time: 2.5,
            committed_moving_obstacles: false,
            collision_penalty: 5.0,
            front_collision_factor: 3.0,
            border_penalty: 1000.0,
            sampling: Sampling::Systematic,
            angle_step: 0.4,
            num_angles: 15,
            distance_offset: 0.1,
            distance_step: 1.0,
            num_distances: 4,
            global_follow_angles: 5,
            random_seed: 0,
            reset_position_threshold: 0.1,
            reset_velocity_threshold: 0.3,
            slow_down_time: 0.6,
            slow_down_time_static: 0.3,
            slow_down_factor: 0.5,
            emergency_brake_time: 0.2,
            emergency_brake_speed: 1.0,
            moving_brake_closing_speed: sslplan_world::rules::BOT_CRASH_SPEED,
            moving_brake_margin: 0.25,
            moving_brake_clearance: 0.0,
            max_trajectories_per_call: 3000,
            max_grid_cells_per_call: 4000,
            destination_clearance: 0.01,
            batched_stepping: true,
        }
    }
}

impl PlannerParams {
    /// Checks every parameter is finite and in range; the message names the first bad one.
    pub fn validate(&self) -> Result<(), PlanError> {
        let positive = [
            ("collision_lookahead", self.collision_lookahead),
            ("collision_step", self.collision_step),
            ("switch_step", self.switch_step),
            ("hysteresis_step", self.hysteresis_step),
            ("distance_step", self.distance_step),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlanError::InvalidParam { name, value });
            }
        }
        if self.previous_collision_grace.is_nan() || self.previous_collision_grace < 0.0 {
            return Err(PlanError::InvalidParam {
                name: "previous_collision_grace",
                value: self.previous_collision_grace,
            });
        }
        let non_negative = [
            ("hysteresis_bonus", self.hysteresis_bonus),
            ("committed_collision_time", self.committed_collision_time),
            ("collision_penalty", self.collision_penalty),
            ("front_collision_factor", self.front_collision_factor),
            ("border_penalty", self.border_penalty),
            ("angle_step", self.angle_step),
            ("distance_offset", self.distance_offset),
            ("reset_position_threshold", self.reset_position_threshold),
            ("reset_velocity_threshold", self.reset_velocity_threshold),
            ("slow_down_time", self.slow_down_time),
            ("slow_down_time_static", self.slow_down_time_static),
            ("slow_down_factor", self.slow_down_factor),
            ("emergency_brake_time", self.emergency_brake_time),
            ("emergency_brake_speed", self.emergency_brake_speed),
            (
                "moving_brake_closing_speed",
                self.moving_brake_closing_speed,
            ),
            ("moving_brake_margin", self.moving_brake_margin),
            ("moving_brake_clearance", self.moving_brake_clearance),
            ("destination_clearance", self.destination_clearance),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PlanError::InvalidParam { name, value });
            }
        }
        if self.max_trajectories_per_call == 0 {
            return Err(PlanError::InvalidParam {
                name: "max_trajectories_per_call",
                value: 0.0,
            });
        }
        if self.max_grid_cells_per_call == 0 {
            return Err(PlanError::InvalidParam {
                name: "max_grid_cells_per_call",
                value: 0.0,
            });
        }
        if self.collision_lookahead / self.collision_step > MAX_STEPS as f64 {
            return Err(PlanError::InvalidParam {
                name: "collision_lookahead / collision_step",
                value: self.collision_lookahead / self.collision_step,
            });
        }
        let r_max =
            self.distance_offset + self.num_distances.saturating_sub(1) as f64 * self.distance_step;
        if r_max.is_nan() || r_max > sslplan_trajectory::MAX_MAGNITUDE {
            return Err(PlanError::InvalidParam {
                name: "distance_offset + (num_distances - 1) * distance_step",
                value: r_max,
            });
        }
        if self.num_angles as usize * self.num_distances as usize > MAX_INTERMEDIATES {
            return Err(PlanError::InvalidParam {
                name: "num_angles * num_distances",
                value: self.num_angles as f64 * self.num_distances as f64,
            });
        }
        Ok(())
    }

    /// These parameters with the fast paths off ([`Self::batched_stepping`]): the baseline
    /// that `sslplan bench plan` measures in the same run, planning the same trajectories.
    pub fn baseline(self) -> PlannerParams {
        PlannerParams {
            batched_stepping: false,
            ..self
        }
    }

    /// Number of intermediate destinations per call (default 60).
    pub fn num_intermediate_destinations(&self) -> usize {
        self.num_angles as usize * self.num_distances as usize
    }
}

/// Most collision steps per candidate (lookahead / step), so buffers are bounded.
pub const MAX_STEPS: usize = 1000;
/// Most circle obstacles (circles, our robots, opponents, the ball and its restricted
/// circle) that may count for one planning robot; a call with more fails with
/// [`PlanError::TooManyObstacles`] instead of ignoring some.
pub const MAX_CIRCLE_OBSTACLES: usize = u16::MAX as usize;
/// Most intermediate destinations per call.
pub const MAX_INTERMEDIATES: usize = 4096;
/// Most switch times rated along one intermediate destination: later ones are not
/// considered. Only reached with absurd limits or steps (a first trajectory of more than
/// 200 s at the default 0.2 s step, 64 s at the hysteresis step), where it keeps a call
/// bounded instead of looping for ages.
pub const MAX_SWITCH_TIMES: usize = 1024;

/// [`PlannerParams::moving_brake_clearance`] of the live loop's team model (m): closed loop,
/// `realistic` profile, `rows` seeds 0-29 and the touch-line crossing seeds 0-23 without bot
/// crashes (0.05 and 0.1 left one in `rows`). The ideal evaluation keeps 0: with it `rows`
/// seed 46 crashes (a brake in front of a crossing robot).
pub const MOVING_BRAKE_CLEARANCE_LIVE: f64 = 0.15;
