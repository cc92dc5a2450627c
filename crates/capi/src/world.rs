//! The world snapshot as C structs: field geometry, robots (a caller-provided array), the
//! ball, the game state; and its conversion into the Rust `WorldSnapshot`, reusing the
//! snapshot's buffers (no allocation once they are large enough).

use ::sslplan_world::{BallSnapshot, Field, GameState, RobotSnapshot, Team, WorldSnapshot};

use crate::geom::sslplan_vec2;
use crate::status::{fail, invalid, slice, Failure, SSLPLAN_ERROR_SIZE};

/// The blue team.
pub const SSLPLAN_TEAM_BLUE: u32 = 0;
/// The yellow team.
pub const SSLPLAN_TEAM_YELLOW: u32 = 1;

/// Game state HALT: every robot stops.
pub const SSLPLAN_GAME_HALT: u32 = 0;
/// Game state STOP.
pub const SSLPLAN_GAME_STOP: u32 = 1;
/// Normal play.
pub const SSLPLAN_GAME_PLAY: u32 = 2;

/// Most robots (both teams) a world may hold.
pub const SSLPLAN_MAX_ROBOTS: usize = 64;

/// Field geometry (m). The playing area is [-length/2, length/2] x [-width/2, width/2];
/// our goal is at negative x. Fill with `sslplan_field_default`, or from SSL-Vision's
/// geometry packet (converted to metres).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_field {
    /// Length of the playing area along x (m).
    pub length: f64,
    /// Width of the playing area along y (m).
    pub width: f64,
    /// Depth of a defense area along x (m).
    pub defense_area_depth: f64,
    /// Width of a defense area along y (m).
    pub defense_area_width: f64,
    /// Width of a goal between the inner sides of the posts (m).
    pub goal_width: f64,
    /// Depth of a goal (m).
    pub goal_depth: f64,
    /// Width of the run-off area between field lines and boundary walls (m).
    pub boundary_width: f64,
    /// Radius of the center circle (m).
    pub center_circle_radius: f64,
}

impl From<Field> for sslplan_field {
    fn from(f: Field) -> Self {
        sslplan_field {
            length: f.length,
            width: f.width,
            defense_area_depth: f.defense_area_depth,
            defense_area_width: f.defense_area_width,
            goal_width: f.goal_width,
            goal_depth: f.goal_depth,
            boundary_width: f.boundary_width,
            center_circle_radius: f.center_circle_radius,
        }
    }
}

impl From<sslplan_field> for Field {
    fn from(f: sslplan_field) -> Field {
        Field {
            length: f.length,
            width: f.width,
            defense_area_depth: f.defense_area_depth,
            defense_area_width: f.defense_area_width,
            goal_width: f.goal_width,
            goal_depth: f.goal_depth,
            boundary_width: f.boundary_width,
            center_circle_radius: f.center_circle_radius,
        }
    }
}

/// One robot as seen: team, id, position (m), velocity (m/s), orientation (rad) and
/// angular velocity (rad/s).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_robot {
    /// `SSLPLAN_TEAM_BLUE` or `SSLPLAN_TEAM_YELLOW`.
    pub team: u32,
    /// Robot id as SSL-Vision reports it.
    pub id: u32,
    /// Position (m).
    pub pos: sslplan_vec2,
    /// Velocity (m/s).
    pub vel: sslplan_vec2,
    /// Orientation (rad).
    pub orientation: f64,
    /// Angular velocity (rad/s).
    pub angular_vel: f64,
}

/// The ball: position (m) and velocity (m/s).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_ball {
    /// Position (m).
    pub pos: sslplan_vec2,
    /// Velocity (m/s).
    pub vel: sslplan_vec2,
}

/// One frame of the world. The robots array stays the caller's; it is read during the
/// call only.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct sslplan_world {
    /// Time of the snapshot (s, any monotonic clock; successive frames of one planner
    /// must not go back).
    pub time: f64,
    /// The field geometry.
    pub field: sslplan_field,
    /// `num_robots` robots of both teams (may be NULL when 0).
    pub robots: *const sslplan_robot,
    /// Number of robots, at most `SSLPLAN_MAX_ROBOTS`.
    pub num_robots: usize,
    /// Non-zero when the ball is seen (then `ball` holds it).
    pub has_ball: u32,
    /// The ball, when `has_ball`.
    pub ball: sslplan_ball,
    /// `SSLPLAN_GAME_HALT`, `SSLPLAN_GAME_STOP` or `SSLPLAN_GAME_PLAY`.
    pub game: u32,
}

/// The team of a code, or the message `team N is unknown`.
pub(crate) fn team(code: u32) -> Result<Team, UnknownTeam> {
    match code {
        SSLPLAN_TEAM_BLUE => Ok(Team::Blue),
        SSLPLAN_TEAM_YELLOW => Ok(Team::Yellow),
        other => Err(UnknownTeam(other)),
    }
}

/// A team code that is neither blue nor yellow.
pub(crate) struct UnknownTeam(u32);

impl core::fmt::Display for UnknownTeam {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "team {} is unknown", self.0)
    }
}

/// Writes the C world into `snapshot`, reusing its robot buffer. Only the codes and sizes
/// are checked here; the team planner checks the numbers (a bad one fails every plan).
///
/// # Safety
/// `w.robots` is NULL or valid for `w.num_robots` reads.
pub(crate) unsafe fn fill_snapshot(
    w: &sslplan_world,
    snapshot: &mut WorldSnapshot,
) -> Result<(), Failure> {
    if w.num_robots > SSLPLAN_MAX_ROBOTS {
        return Err(fail(
            SSLPLAN_ERROR_SIZE,
            format_args!("{} robots, at most {SSLPLAN_MAX_ROBOTS}", w.num_robots),
        ));
    }
    let robots = unsafe { slice(w.robots, w.num_robots, "world->robots") }?;
    snapshot.clear(w.time);
    snapshot.field = w.field.into();
    snapshot.game = match w.game {
        SSLPLAN_GAME_HALT => GameState::Halt,
        SSLPLAN_GAME_STOP => GameState::Stop,
        SSLPLAN_GAME_PLAY => GameState::Play,
        other => return Err(invalid(format_args!("world->game {other} is unknown"))),
    };
    snapshot.ball = if w.has_ball != 0 {
        Some(BallSnapshot {
            pos: w.ball.pos.into(),
            vel: w.ball.vel.into(),
        })
    } else {
        None
    };
    for (i, r) in robots.iter().enumerate() {
        let team = team(r.team).map_err(|e| invalid(format_args!("world->robots[{i}].{e}")))?;
        snapshot.robots.push(RobotSnapshot {
            team,
            id: r.id,
            pos: r.pos.into(),
            vel: r.vel.into(),
            orientation: r.orientation,
            angular_vel: r.angular_vel,
        });
    }
    Ok(())
}
