//! Shared world types of sslplan: field geometry of both SSL divisions, robot specs, the
//! two-phase ball model. SI units (m, s, rad); the field center is the origin and x points
//! along the field length towards the opponent goal (positive x).

#![warn(missing_docs)]

pub mod ball;
pub mod constellation;
pub mod field;
pub mod robot;

pub use ball::{BallModel, BallTrajectory};
pub use field::{Division, Field, Rect};
pub use glam::DVec2;
pub use robot::{RobotId, RobotSpec, Team, BALL_RADIUS, ROBOT_RADIUS};
pub use sslplan_trajectory::Limits;
