//! Shared world types of sslplan: field geometry of both SSL divisions, robot specs, the
//! two-phase ball model. SI units (m, s, rad); the field center is the origin and x points
//! along the field length towards the opponent goal (positive x).

#![warn(missing_docs)]

pub mod ball;
pub mod constellation;
pub mod cputime;
pub mod field;
pub mod noise;
pub mod robot;
pub mod rules;
pub mod snapshot;

pub use ball::{BallModel, BallTrajectory};
pub use field::{Division, Field, Rect};
pub use glam::DVec2;
pub use robot::{RobotId, RobotSpec, Team, BALL_RADIUS, ROBOT_RADIUS};
pub use snapshot::{BallSnapshot, GameState, RobotSnapshot, WorldSnapshot};
pub use sslplan_trajectory::Limits;
