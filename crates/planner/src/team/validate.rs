//! The checks a world snapshot passes before it is planned on.

use glam::DVec2;
use sslplan_world::WorldSnapshot;

/// Largest coordinate of a snapshot position (m) and speed (m/s) the planner accepts.
pub const MAX_SNAPSHOT_POSITION: f64 = 1e3;
/// See [`MAX_SNAPSHOT_POSITION`].
pub const MAX_SNAPSHOT_SPEED: f64 = 100.0;

/// Checks that every value of the snapshot is finite and within reach of a real field.
pub(crate) fn validate_snapshot(s: &WorldSnapshot) -> Result<(), String> {
    if !s.time.is_finite() {
        return Err(format!("time must be finite, got {}", s.time));
    }
    let pos_ok = |p: DVec2| p.is_finite() && p.abs().max_element() <= MAX_SNAPSHOT_POSITION;
    let vel_ok = |v: DVec2| v.is_finite() && v.length() <= MAX_SNAPSHOT_SPEED;
    for r in &s.robots {
        if !(pos_ok(r.pos)
            && vel_ok(r.vel)
            && r.orientation.is_finite()
            && r.angular_vel.is_finite())
        {
            return Err(format!(
                "robot {:?} {}: position, velocity and orientation must be finite, within \
                 {MAX_SNAPSHOT_POSITION} m and {MAX_SNAPSHOT_SPEED} m/s",
                r.team, r.id
            ));
        }
    }
    if let Some(b) = s.ball {
        if !(pos_ok(b.pos) && vel_ok(b.vel)) {
            return Err(format!(
                "ball: position and velocity must be finite, within {MAX_SNAPSHOT_POSITION} m \
                 and {MAX_SNAPSHOT_SPEED} m/s"
            ));
        }
    }
    let f = &s.field;
    let dims = [
        f.length,
        f.width,
        f.boundary_width,
        f.defense_area_depth,
        f.defense_area_width,
    ];
    if dims
        .iter()
        .any(|d| !(d.is_finite() && (0.0..=MAX_SNAPSHOT_POSITION).contains(d)))
    {
        return Err("field dimensions must be finite and non-negative".into());
    }
    Ok(())
}
