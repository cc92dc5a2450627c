//! The `--trace` format: JSON lines, one per tick of every run, written by
//! `sslplan evaluate --trace` and replayed by `sslplan view`.
//!
//! Versions:
//! * 1 (no `"v"` key): `run`, `t`, `robots` (`id`, `team`, `pos`, `vel`), `ball`.
//! * 2 (`"v":2`): as 1, plus `field` on the first line of every run, and per tick `plans`
//!   (per planner-controlled robot: destination, intermediate destination, the chosen
//!   trajectory sampled every [`TRAJ_SAMPLE_DT`], safety verdict, planning time) and
//!   `events` (contacts and bot crashes that started in the tick, where they happened).
//! * 3 (`"v":3`): as 2, plus per tick `obstacles`: our team's obstacle set as the team
//!   model built it for the tick's planning call, at that instant ([`TraceObstacle`]).
//!
//! [`TraceLine`] reads every version; keys missing in older versions read as empty.

use crate::scenario::Side;
use crate::sim::TickView;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use sslplan_planner::Safety;
use sslplan_trajectory::Composed2d;
use sslplan_world::Field;
use std::io::BufRead;

mod obstacle;
pub use obstacle::{obstacles_at, TraceObstacle, TraceObstacleKind, TraceShape};

/// The version [`trace_line`] writes.
pub const TRACE_VERSION: u32 = 3;
/// Time between two trajectory samples in a trace (s).
pub const TRAJ_SAMPLE_DT: f64 = 0.1;
/// Most samples of one trajectory (covering its first 4 s; the end point is always added).
pub const TRAJ_MAX_SAMPLES: usize = 40;

/// One line of a trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceLine {
    /// Format version; absent (1) in the oldest traces.
    #[serde(default = "version_one")]
    pub v: u32,
    /// Run number (0-based).
    pub run: usize,
    /// Simulated time (s).
    pub t: f64,
    /// The field, on a run's first line (version 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<Field>,
    /// Every robot.
    pub robots: Vec<TraceRobot>,
    /// The ball, if there is one.
    pub ball: Option<TraceBall>,
    /// Plans made in this tick (version 2).
    #[serde(default)]
    pub plans: Vec<TracePlan>,
    /// Contacts that started in this tick (version 2).
    #[serde(default)]
    pub events: Vec<TraceEvent>,
    /// Our team's obstacles of this tick's planning call, at its time (version 3).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<TraceObstacle>,
}

fn version_one() -> u32 {
    1
}

/// A robot in a trace line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceRobot {
    /// Robot id.
    pub id: u32,
    /// Team.
    pub team: Side,
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
}

/// The ball in a trace line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceBall {
    /// Position (m).
    pub pos: DVec2,
}

/// The safety verdict of a plan, without its details.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Drive the trajectory.
    Free,
    /// Drive with a reduced velocity limit.
    ReduceSpeed,
    /// Stop now.
    EmergencyBrake,
}

impl From<&Safety> for Verdict {
    fn from(s: &Safety) -> Verdict {
        match s {
            Safety::Free => Verdict::Free,
            Safety::ReduceSpeed { .. } => Verdict::ReduceSpeed,
            Safety::EmergencyBrake { .. } => Verdict::EmergencyBrake,
        }
    }
}

/// One robot's plan in a trace line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracePlan {
    /// Robot id.
    pub id: u32,
    /// Team.
    pub team: Side,
    /// Destination (m).
    pub dest: DVec2,
    /// Intermediate destination of the chosen trajectory (m), `null` for the direct one.
    pub idest: Option<DVec2>,
    /// Time between trajectory samples (s).
    pub traj_dt: f64,
    /// The chosen trajectory's positions at `0, traj_dt, 2 traj_dt, ...` and, last, at its
    /// end (m).
    pub traj: Vec<DVec2>,
    /// The chosen trajectory's total time (s): the time of the last sample.
    pub traj_t: f64,
    /// Safety verdict.
    pub safety: Verdict,
    /// Planning time of the call (ms).
    pub ms: f64,
}

/// What kind of contact an event is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Two robots' circles started to overlap.
    Contact,
    /// A contact at a relative speed above [`crate::sim::CRASH_SPEED`].
    BotCrash,
}

/// A contact in a trace line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceEvent {
    /// Contact or bot crash.
    pub kind: EventKind,
    /// Where (m).
    pub pos: DVec2,
    /// The two robots as (team, id).
    pub robots: [(Side, u32); 2],
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// Rounds to 1 mm (or 1 mm/s): traces keep what a person can see, not float noise.
fn mm(v: DVec2) -> DVec2 {
    (v * 1000.0).round() / 1000.0
}

/// The positions of `traj` every [`TRAJ_SAMPLE_DT`] over its first
/// [`TRAJ_MAX_SAMPLES`] samples, and its end point (m, rounded to 1 mm).
pub fn sample_trajectory(traj: &Composed2d) -> Vec<DVec2> {
    let total = traj.total_time();
    let total = if total.is_finite() {
        total.max(0.0)
    } else {
        0.0
    };
    let n = ((total / TRAJ_SAMPLE_DT).floor() as usize).min(TRAJ_MAX_SAMPLES - 1);
    let mut out: Vec<DVec2> = (0..=n)
        .map(|i| mm(traj.state(i as f64 * TRAJ_SAMPLE_DT).pos))
        .collect();
    let end = mm(traj.state(total).pos);
    if out.last() != Some(&end) {
        out.push(end);
    }
    out
}

impl TraceLine {
    /// The line of a tick of run `run`; `field` is given on the run's first line.
    pub fn of(run: usize, view: &TickView<'_>, field: Option<Field>) -> TraceLine {
        let who = |i: usize| (view.robots[i].side, view.robots[i].id);
        TraceLine {
            v: TRACE_VERSION,
            run,
            t: (view.t * 1e9).round() / 1e9,
            field,
            robots: view
                .robots
                .iter()
                .map(|r| TraceRobot {
                    id: r.id,
                    team: r.side,
                    pos: r.pos,
                    vel: r.vel,
                })
                .collect(),
            ball: view.ball.map(|pos| TraceBall { pos }),
            plans: view
                .plans
                .iter()
                .map(|p| TracePlan {
                    id: view.robots[p.body].id,
                    team: view.robots[p.body].side,
                    dest: p.dest,
                    idest: p.intermediate_destination.map(mm),
                    traj_dt: TRAJ_SAMPLE_DT,
                    traj: sample_trajectory(&p.trajectory),
                    traj_t: finite_or_zero((p.trajectory.total_time() * 1e4).round() / 1e4),
                    safety: Verdict::from(&p.safety),
                    ms: finite_or_zero((p.planning_ms * 1e4).round() / 1e4),
                })
                .collect(),
            events: view
                .events
                .iter()
                .map(|e| TraceEvent {
                    kind: if e.crash {
                        EventKind::BotCrash
                    } else {
                        EventKind::Contact
                    },
                    pos: mm(e.pos),
                    robots: [who(e.bodies.0), who(e.bodies.1)],
                })
                .collect(),
            obstacles: {
                let mut o = Vec::new();
                if let Some(set) = view.obstacles {
                    obstacles_at(set, 0.0, &mut o);
                }
                o
            },
        }
    }
}

/// Writes one trace line (the `--trace` format, version [`TRACE_VERSION`]) for a tick of
/// run `run`, with `field` on the run's first line.
pub fn trace_line(out: &mut String, run: usize, view: &TickView<'_>, field: Option<Field>) {
    // Serializing plain numbers, strings and arrays into a String cannot fail.
    if let Ok(text) = serde_json::to_string(&TraceLine::of(run, view, field)) {
        out.push_str(&text);
        out.push('\n');
    }
}

/// Why a trace cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum TraceError {
    /// Reading failed.
    #[error("cannot read the trace: {0}")]
    Io(#[from] std::io::Error),
    /// A line is not a trace line.
    #[error("trace line {line}: {why}")]
    Line {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        why: String,
    },
    /// More lines than the reader takes.
    #[error("the trace has more than {0} lines")]
    TooLong(usize),
}

/// Reads a trace of any version, at most `max_lines` lines; empty lines are skipped. A line
/// with non-finite numbers or the wrong keys is an error naming the line.
pub fn read_trace(input: impl BufRead, max_lines: usize) -> Result<Vec<TraceLine>, TraceError> {
    let mut out = Vec::new();
    for (i, line) in input.lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        if out.len() >= max_lines {
            return Err(TraceError::TooLong(max_lines));
        }
        let bad = |why: String| TraceError::Line { line: i + 1, why };
        let l: TraceLine = serde_json::from_str(&line).map_err(|e| bad(e.to_string()))?;
        if l.v == 0 || l.v > TRACE_VERSION {
            return Err(bad(format!(
                "version {} (this program reads 1 to {TRACE_VERSION})",
                l.v
            )));
        }
        if !l.finite() {
            return Err(bad("a number is not finite".into()));
        }
        out.push(l);
    }
    Ok(out)
}

impl TraceLine {
    fn finite(&self) -> bool {
        let field_ok = self.field.is_none_or(|f| f.validate().is_ok());
        self.t.is_finite()
            && field_ok
            && self
                .robots
                .iter()
                .all(|r| r.pos.is_finite() && r.vel.is_finite())
            && self.ball.is_none_or(|b| b.pos.is_finite())
            && self.plans.iter().all(|p| {
                p.dest.is_finite()
                    && p.idest.is_none_or(|d| d.is_finite())
                    && p.traj_dt.is_finite()
                    && p.traj_t.is_finite()
                    && p.ms.is_finite()
                    && p.traj.iter().all(|q| q.is_finite())
            })
            && self.events.iter().all(|e| e.pos.is_finite())
            && self
                .obstacles
                .iter()
                .all(|o| o.shape.numbers().iter().all(|v| v.is_finite()))
    }
}
