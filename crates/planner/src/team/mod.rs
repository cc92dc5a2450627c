//! The team planner: a world snapshot in, every requested robot's plan out. It is the one
//! place where the world becomes obstacles ([`build_obstacles`]): the simulator, the live
//! loop, the benchmarks and the bindings all plan through it.
//!
//! ```
//! use sslplan_planner::team::{MoveRequest, TeamModel, TeamPlanner};
//! use sslplan_world::{DVec2, Field, RobotSnapshot, Team, WorldSnapshot};
//!
//! // What blue sees: two of its robots and a yellow robot standing in robot 0's way.
//! let mut world = WorldSnapshot::new(0.0, Field::DIVISION_A);
//! world.robots.push(RobotSnapshot::at_rest(Team::Blue, 0, DVec2::new(-2.0, 0.0)));
//! world.robots.push(RobotSnapshot::at_rest(Team::Blue, 1, DVec2::new(-2.0, 1.0)));
//! world.robots.push(RobotSnapshot::at_rest(Team::Yellow, 4, DVec2::new(0.0, 0.0)));
//!
//! let mut blue = TeamPlanner::new(Team::Blue, TeamModel::default())?;
//! let requests = [
//!     MoveRequest::new(0, DVec2::new(2.0, 0.0)),
//!     MoveRequest::new(1, DVec2::new(-1.0, 2.0)).with_orientation(1.5),
//!     MoveRequest::new(7, DVec2::new(0.0, -2.0)), // not in the snapshot
//! ];
//! let plans = blue.plan(&world, &requests);
//! assert_eq!(plans.len(), 3);
//! // Robot 0 goes round the yellow robot and ends at its destination.
//! let p0 = plans[0].result.as_ref().unwrap();
//! assert!((p0.trajectory.target() - DVec2::new(2.0, 0.0)).length() < 1e-6);
//! assert!(p0.intermediate_destination.is_some());
//! assert!(p0.collision.first_collision_time.is_none());
//! // Robot 7 is not seen: an error for it alone, which means "stop this robot".
//! assert!(plans[2].result.is_err());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod model;
mod obstacles;
mod request;
mod rules;
mod slow_down;
mod validate;

pub use model::{OpponentModel, TeamModel};
pub use obstacles::{build_obstacles, build_obstacles_with_roles, PlannedRobot};
pub use request::{MoveRequest, RobotPlan, Role, TeamPlanError};
pub use rules::{halts, legal_destination, rule_zones, speed_limit, Roles, MAX_RULE_ZONES};
pub use slow_down::{first_contact_at_rest, slow_down_is_safe};
use validate::validate_snapshot;
pub use validate::{MAX_SNAPSHOT_POSITION, MAX_SNAPSHOT_SPEED};

use crate::obstacle::{ObstacleSet, RuleZoneObstacle};
use crate::{default_priority, PlanRequest, Planner};
use glam::DVec2;
use rayon::prelude::*;
use sslplan_trajectory::{Composed2d, TrajOrientation};
use sslplan_world::cputime::thread_cpu_time;
use sslplan_world::{GameState, RobotId, Team, WorldSnapshot};
use std::time::Instant;

/// A robot the team planner has planned for: its planner and what it drives.
#[derive(Debug, Clone)]
struct Slot {
    id: RobotId,
    planner: Planner,
    /// The trajectory the robot drives, and where along it the robot is.
    driving: Option<(Composed2d, Along)>,
    /// The job of the current call, if the robot is requested.
    job: Option<Job>,
}

/// Where a robot is along the trajectory it drives.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Along {
    /// It started at this snapshot time (s).
    StartedAt(f64),
    /// It is this far along (s) at the next call's snapshot time.
    AtNextCall(f64),
}

#[derive(Debug, Clone)]
struct Job {
    /// Index of the request.
    index: usize,
    req: PlanRequest,
    orientation: Option<(f64, f64, f64)>,
    out: Option<RobotPlan>,
}

/// One team's planner: one [`Planner`] per robot id, the obstacle set and buffers. `plan`
/// builds the obstacles once from the snapshot, plans every requested robot in parallel
/// against them and keeps each plan as that robot's obstacle for the next call. Nothing is
/// allocated per call once the buffers have grown.
#[derive(Debug)]
pub struct TeamPlanner {
    team: Team,
    model: TeamModel,
    slots: Vec<Slot>,
    obstacles: ObstacleSet,
    planned: Vec<PlannedRobot>,
    results: Vec<RobotPlan>,
    /// Scratch: the jobs in planning order (priority, id, slot).
    order: Vec<(std::cmp::Reverse<u32>, RobotId, usize)>,
    parallel: bool,
    /// The roles of the current call's requests.
    roles: Roles,
    /// The game state's zones of the current call.
    zones: [Option<RuleZoneObstacle>; MAX_RULE_ZONES],
}

impl Clone for TeamPlanner {
    /// A copy with the same planners and plans; the obstacle set, a scratch buffer rebuilt
    /// by every call, starts empty.
    fn clone(&self) -> Self {
        TeamPlanner {
            team: self.team,
            model: self.model,
            slots: self.slots.clone(),
            obstacles: ObstacleSet::with_capacity(self.obstacles.len()),
            planned: self.planned.clone(),
            results: self.results.clone(),
            order: Vec::with_capacity(self.order.capacity()),
            parallel: self.parallel,
            roles: self.roles,
            zones: self.zones,
        }
    }
}

impl TeamPlanner {
    /// The planner of `team` with `model` (validated).
    pub fn new(team: Team, model: TeamModel) -> Result<Self, TeamPlanError> {
        model.validate()?;
        Ok(TeamPlanner {
            team,
            model,
            slots: Vec::with_capacity(16),
            obstacles: ObstacleSet::with_capacity(40),
            planned: Vec::with_capacity(16),
            results: Vec::with_capacity(16),
            order: Vec::with_capacity(16),
            parallel: true,
            roles: Roles::default(),
            zones: [None; MAX_RULE_ZONES],
        })
    }

    /// The team.
    pub fn team(&self) -> Team {
        self.team
    }

    /// The team model.
    pub fn model(&self) -> &TeamModel {
        &self.model
    }

    /// Plan robots in parallel (rayon, the default) or one after the other on the calling
    /// thread.
    pub fn set_parallel(&mut self, parallel: bool) {
        self.parallel = parallel;
    }

    /// The obstacles of the last call.
    pub fn obstacles(&self) -> &ObstacleSet {
        &self.obstacles
    }

    /// The plans of the last call, in its request order (empty before the first).
    pub fn plans(&self) -> &[RobotPlan] {
        &self.results
    }

    /// The obstacles of the last call, taking the planner apart.
    pub fn into_obstacles(self) -> ObstacleSet {
        self.obstacles
    }

    /// The plans of the last [`TeamPlanner::plan`] call, in request order.
    pub fn last_plans(&self) -> &[RobotPlan] {
        &self.results
    }

    /// The planner of robot `id`, once it has been requested.
    pub fn planner(&self, id: RobotId) -> Option<&Planner> {
        self.slots.iter().find(|s| s.id == id).map(|s| &s.planner)
    }

    /// Forgets every robot's previous plan and intermediate destination.
    pub fn reset(&mut self) {
        for s in &mut self.slots {
            s.planner.reset();
            s.driving = None;
        }
    }

    /// Tells the planner which trajectory robot `id` really drives: it is `time_offset` s
    /// along `trajectory` at the time of the next snapshot. Without this the robot's last
    /// plan counts (for callers that know what the robot executes, such as a simulator, or
    /// a robot reporting its own trajectory). Creates the robot's planner if needed.
    pub fn set_driving(&mut self, id: RobotId, trajectory: Composed2d, time_offset: f64) {
        let k = self.slot_index(id);
        self.slots[k].driving = Some((trajectory, Along::AtNextCall(time_offset)));
    }

    fn slot_index(&mut self, id: RobotId) -> usize {
        match self.slots.iter().position(|s| s.id == id) {
            Some(k) => k,
            None => {
                self.slots.push(Slot {
                    id,
                    planner: Planner::new(self.model.planner),
                    driving: None,
                    job: None,
                });
                self.slots.len() - 1
            }
        }
    }

    /// Plans every request against `snapshot`: one [`RobotPlan`] per request, in request
    /// order. Our robots that were planned before and are requested again are obstacles
    /// along the trajectory they drive; the others as the snapshot shows them.
    /// HALT (and a break, [`halts`]) stops every robot ([`TeamPlanError::Halted`], and the
    /// previous plans are forgotten); STOP limits the speed, keeps destinations off the ball
    /// and makes the ball a restricted circle; the other states add their zones
    /// ([`rule_zones`]) and limits ([`speed_limit`]) and move destinations out of the zones
    /// ([`legal_destination`]; the moved destination is the plan's `dest`).
    pub fn plan(&mut self, snapshot: &WorldSnapshot, requests: &[MoveRequest]) -> &[RobotPlan] {
        self.results.clear();
        if let Err(e) = validate_snapshot(snapshot) {
            self.results.extend(
                requests
                    .iter()
                    .map(|r| RobotPlan::failed(r.id, TeamPlanError::InvalidSnapshot(e.clone()))),
            );
            return &self.results;
        }
        if halts(&self.model, snapshot.game) {
            self.reset();
            let halted = requests
                .iter()
                .map(|r| RobotPlan::failed(r.id, TeamPlanError::Halted));
            self.results.extend(halted);
            return &self.results;
        }
        self.roles = roles_of(requests, snapshot.goalkeeper(self.team));
        self.zones = rule_zones(&self.model, self.team, snapshot, &self.roles);
        self.assign_jobs(snapshot, requests);
        self.collect_planned(snapshot);
        build_obstacles_with_roles(
            &self.model,
            self.team,
            snapshot,
            &self.planned,
            &self.roles,
            &mut self.obstacles,
        );
        let shared_cpu_ms = self.sample_shared();
        self.run_jobs();
        self.collect_results(snapshot, requests, shared_cpu_ms);
        &self.results
    }

    /// Step 1: one job per request whose robot is seen, in the robot's slot.
    fn assign_jobs(&mut self, snapshot: &WorldSnapshot, requests: &[MoveRequest]) {
        for s in &mut self.slots {
            s.job = None;
        }
        for (index, r) in requests.iter().enumerate() {
            let Some(seen) = snapshot.robot(self.team, r.id) else {
                continue;
            };
            let k = self.slot_index(r.id);
            if self.slots[k].job.is_some() {
                continue; // a duplicate: reported in collect_results
            }
            let mut limits = r.limits.unwrap_or(self.model.limits);
            let mut dest = r.dest;
            let game = snapshot.game;
            if let Some(v) = speed_limit(&self.model, self.team, game, &self.roles, r.id) {
                limits.vmax = limits.vmax.min(v);
            }
            if game == GameState::Stop {
                dest = self.keep_off_ball(dest, seen.pos, snapshot);
            }
            let (model, zones) = (&self.model, &self.zones);
            dest = legal_destination(model, self.team, snapshot, &self.roles, zones, r.id, dest);
            let priority = r.priority.unwrap_or_else(|| default_priority(r.id));
            let req = PlanRequest::new(r.id, seen.pos, seen.vel, dest, limits)
                .at_time(snapshot.time)
                .with_priority(priority)
                .with_debug(r.debug);
            let orientation = r
                .orientation
                .map(|o| (seen.orientation, seen.angular_vel, o));
            self.slots[k].job = Some(Job {
                index,
                req,
                orientation,
                out: None,
            });
        }
    }

    /// During STOP, a destination too close to the ball moves out of the restricted
    /// circle, away from the ball.
    fn keep_off_ball(&self, dest: DVec2, robot: DVec2, snapshot: &WorldSnapshot) -> DVec2 {
        let Some(b) = snapshot.ball else {
            return dest;
        };
        let keep = self.model.stop_ball_radius + self.model.stop_destination_clearance;
        let d = dest - b.pos;
        if d.length() >= keep {
            return dest;
        }
        let dir = d
            .try_normalize()
            .or((robot - b.pos).try_normalize())
            .unwrap_or(DVec2::NEG_X);
        b.pos + dir * keep
    }

    /// Step 2: the requested robots that drive a trajectory, as obstacles for the others.
    fn collect_planned(&mut self, snapshot: &WorldSnapshot) {
        self.planned.clear();
        for s in &self.slots {
            let (Some(job), Some((trajectory, along))) = (&s.job, s.driving) else {
                continue;
            };
            let time_offset = match along {
                Along::StartedAt(t0) => (snapshot.time - t0).max(0.0),
                Along::AtNextCall(offset) => offset,
            };
            self.planned.push(PlannedRobot {
                id: s.id,
                trajectory,
                time_offset,
                priority: job.req.priority,
            });
        }
    }

    /// Step 2b: with several jobs, the obstacles sampled once at the collision steps for all
    /// of them ([`ObstacleSet::sample_steps`]); returns each job's share of the thread CPU
    /// time it took (ms), counted in every plan's `cpu_ms`.
    fn sample_shared(&mut self) -> f64 {
        let jobs = self.slots.iter().filter(|s| s.job.is_some()).count();
        if jobs < 2 || !self.model.planner.batched_stepping {
            return 0.0;
        }
        let cpu = thread_cpu_time();
        self.obstacles.sample_steps(&self.model.planner);
        match (cpu, thread_cpu_time()) {
            (Some(a), Some(b)) => (b - a) * 1e3 / jobs as f64,
            _ => 0.0,
        }
    }

    /// Step 3: every job planned against the shared obstacles: in priority order, each
    /// against the plans made before it ([`TeamModel::priority_order`]), or in parallel.
    fn run_jobs(&mut self) {
        let jobs = self.slots.iter().filter(|s| s.job.is_some()).count();
        if self.model.priority_order && jobs > 1 {
            return self.run_jobs_in_order();
        }
        let obstacles = &self.obstacles;
        let model = &self.model;
        let run = |s: &mut Slot| {
            if let Some(job) = &mut s.job {
                job.out = Some(plan_one(model, &mut s.planner, obstacles, job));
            }
        };
        if self.parallel && jobs > 1 {
            self.slots.par_iter_mut().for_each(run);
        } else {
            self.slots.iter_mut().for_each(run);
        }
    }

    /// Step 3 in priority order (section 2.6): highest priority first, ties by id; each
    /// plan, as its robot drives it (the safety verdict applied along its path), becomes
    /// that robot's obstacle for the robots after it.
    fn run_jobs_in_order(&mut self) {
        self.order.clear();
        let with_job = self.slots.iter().enumerate().filter_map(|(k, s)| {
            s.job
                .as_ref()
                .map(|j| (std::cmp::Reverse(j.req.priority), s.id, k))
        });
        self.order.extend(with_job);
        self.order.sort_unstable();
        for &(_, id, k) in &self.order {
            let s = &mut self.slots[k];
            let Some(job) = &mut s.job else { continue };
            let out = plan_one(&self.model, &mut s.planner, &self.obstacles, job);
            if let Ok(p) = &out.result {
                let planned = PlannedRobot {
                    id,
                    trajectory: p.with_verdict(p.trajectory, job.req.limits),
                    time_offset: 0.0,
                    priority: job.req.priority,
                };
                let o = obstacles::planned_obstacle(&self.model, &planned);
                self.obstacles.replace_own_robot(o);
            }
            job.out = Some(out);
        }
    }

    /// Step 4: the results in request order; each plan, its safety verdict applied along
    /// its path ([`crate::PlanResult::with_verdict`]), becomes what its robot drives.
    fn collect_results(
        &mut self,
        snapshot: &WorldSnapshot,
        requests: &[MoveRequest],
        shared_cpu_ms: f64,
    ) {
        for (index, r) in requests.iter().enumerate() {
            let slot = self.slots.iter_mut().find(|s| s.id == r.id);
            let out = match slot {
                None => RobotPlan::failed(r.id, TeamPlanError::NotSeen { id: r.id }),
                Some(s) => match &mut s.job {
                    Some(job) if job.index == index => {
                        let mut out = job.out.take().expect("every job was planned");
                        out.cpu_ms += shared_cpu_ms;
                        if let Ok(p) = &out.result {
                            // What the robot drives: the plan with its verdict, along its path.
                            let driven = p.with_verdict(p.trajectory, job.req.limits);
                            s.driving = Some((driven, Along::StartedAt(snapshot.time)));
                        }
                        out
                    }
                    Some(_) => {
                        RobotPlan::failed(r.id, TeamPlanError::DuplicateRequest { id: r.id })
                    }
                    None => RobotPlan::failed(r.id, TeamPlanError::NotSeen { id: r.id }),
                },
            };
            self.results.push(out);
        }
    }
}

/// The roles the requests name (the first of each counts); the goalkeeper falls back to
/// `keeper`, the snapshot's.
fn roles_of(requests: &[MoveRequest], keeper: Option<RobotId>) -> Roles {
    let named = |role: Role| requests.iter().find(|r| r.role == Some(role)).map(|r| r.id);
    Roles {
        placer: named(Role::Placer),
        kicker: named(Role::Kicker),
        keeper: named(Role::Goalkeeper).or(keeper),
    }
}

/// Plans one job and times it; the slow-down check and the orientation follow.
fn plan_one(
    model: &TeamModel,
    planner: &mut Planner,
    obstacles: &ObstacleSet,
    job: &Job,
) -> RobotPlan {
    let cpu = thread_cpu_time();
    let start = Instant::now();
    let res = planner.plan(&job.req, obstacles);
    let clock_ms = start.elapsed().as_secs_f64() * 1e3;
    let cpu_ms = match (cpu, thread_cpu_time()) {
        (Some(a), Some(b)) => (b - a) * 1e3,
        _ => 0.0,
    };
    let mut slow_down_waived = false;
    let result = res.map(|mut p| {
        if model.check_slow_down
            && matches!(p.safety, crate::Safety::ReduceSpeed { .. })
            && !slow_down_is_safe(obstacles, job.req.id, job.req.limits, &p)
        {
            p.safety = crate::Safety::Free;
            slow_down_waived = true;
        }
        p
    });
    let orientation = match (&result, job.orientation) {
        (Ok(_), Some((o0, w0, o1))) => TrajOrientation::new(o0, w0, o1, model.rot_limits).ok(),
        _ => None,
    };
    RobotPlan {
        id: job.req.id,
        result: result.map_err(TeamPlanError::from),
        orientation,
        slow_down_waived,
        clock_ms,
        cpu_ms,
    }
}
