//! What a physically plausible scenario is: bounds on speeds, limits, field size and robot
//! count that no SSL game comes near, so that a typo or a unit error (mm for m) is rejected
//! with a clear message instead of running for minutes with planning calls far beyond their
//! usual cost.

use crate::scenario::{Motion, Scenario, ScenarioError};
use glam::DVec2;
use sslplan_trajectory::Compact;

/// Fastest plausible robot speed (m/s), for start velocities, opponents' constant
/// velocities and planner limits: SSL robots drive at most about 5 m/s.
pub const MAX_ROBOT_SPEED: f64 = 10.0;
/// Largest plausible acceleration limit (m/s^2): wheels on carpet transmit at most about
/// 1 g (9.81 m/s^2); twice that is generous.
pub const MAX_ROBOT_ACC: f64 = 20.0;
/// Fastest plausible ball (m/s): the rules cap kicks at 6.5 m/s.
pub const MAX_BALL_SPEED: f64 = 10.0;
/// Largest field side (m): Division A is 12 x 9 m.
pub const MAX_FIELD_SIDE: f64 = 50.0;
/// Most robots in a scenario: twice the paper's 16 vs 16.
pub const MAX_ROBOTS: usize = 64;

fn too_large(place: String, what: &str, value: f64, max: f64, unit: &str) -> ScenarioError {
    ScenarioError::new(
        place,
        format!(
            "{what} {} {unit} is above the plausible {max} {unit} (positions in m, velocities \
             in m/s)",
            Compact(value)
        ),
    )
}

fn speed(place: String, v: DVec2) -> Result<(), ScenarioError> {
    // Finite components may still have an infinite length (1e308 each).
    let s = v.length();
    if v.is_finite() && s > MAX_ROBOT_SPEED {
        return Err(too_large(place, "speed", s, MAX_ROBOT_SPEED, "m/s"));
    }
    Ok(())
}

/// Checks the bounds of this module (non-finite values are left to
/// [`Scenario::validate`], which calls this).
pub(crate) fn check(s: &Scenario) -> Result<(), ScenarioError> {
    for (name, v) in [("length", s.field.length), ("width", s.field.width)] {
        if v.is_finite() && v > MAX_FIELD_SIDE {
            return Err(too_large(
                format!("field.{name}"),
                name,
                v,
                MAX_FIELD_SIDE,
                "m",
            ));
        }
    }
    if s.robots.len() > MAX_ROBOTS {
        return Err(ScenarioError::new(
            "robots",
            format!("{} robots, at most {MAX_ROBOTS}", s.robots.len()),
        ));
    }
    for (i, r) in s.robots.iter().enumerate() {
        let place = format!("robots[{i}]");
        speed(format!("{place}.start_vel"), r.start_vel)?;
        if let Motion::Planned { limits, .. } = r.motion {
            if limits.vmax.is_finite() && limits.vmax > MAX_ROBOT_SPEED {
                let p = format!("{place}.vmax");
                return Err(too_large(p, "vmax", limits.vmax, MAX_ROBOT_SPEED, "m/s"));
            }
            if limits.amax.is_finite() && limits.amax > MAX_ROBOT_ACC {
                let p = format!("{place}.amax");
                return Err(too_large(p, "amax", limits.amax, MAX_ROBOT_ACC, "m/s^2"));
            }
        }
    }
    if let Some(b) = &s.ball {
        let v = b.vel.length();
        if b.vel.is_finite() && v > MAX_BALL_SPEED {
            return Err(too_large(
                "ball.vel".into(),
                "speed",
                v,
                MAX_BALL_SPEED,
                "m/s",
            ));
        }
    }
    Ok(())
}
