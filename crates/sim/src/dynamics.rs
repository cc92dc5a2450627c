//! Robot dynamics for robots that execute velocity commands (the way grSim, the ER-Force
//! simulator and real robots are driven): the commanded velocity, in the robot's frame or
//! the field's, passes a first-order response lag and is then tracked under acceleration
//! and speed limits; a watchdog stops a robot whose commands stop arriving.

use glam::DVec2;

/// A velocity command (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelCommand {
    /// In the robot's frame: forward (m/s), left (m/s), angular (rad/s, counter-clockwise).
    Local {
        /// Forward speed (m/s).
        forward: f64,
        /// Speed to the left (m/s).
        left: f64,
        /// Angular velocity (rad/s).
        angular: f64,
    },
    /// In the field frame (m/s, rad/s).
    Global {
        /// Velocity (m/s).
        vel: DVec2,
        /// Angular velocity (rad/s).
        angular: f64,
    },
}

impl VelCommand {
    /// Standing still.
    pub const STOP: VelCommand = VelCommand::Global {
        vel: DVec2::ZERO,
        angular: 0.0,
    };

    /// The field-frame velocity and angular velocity for a robot facing `orientation`
    /// (rad); a non-finite command is a stop.
    pub fn to_global(&self, orientation: f64) -> (DVec2, f64) {
        let (v, w) = match *self {
            VelCommand::Local {
                forward,
                left,
                angular,
            } => (
                DVec2::from_angle(orientation).rotate(DVec2::new(forward, left)),
                angular,
            ),
            VelCommand::Global { vel, angular } => (vel, angular),
        };
        if v.is_finite() && w.is_finite() {
            (v, w)
        } else {
            (DVec2::ZERO, 0.0)
        }
    }
}

/// Limits and response of a velocity-commanded robot (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotDynamics {
    /// Acceleration limit (m/s^2).
    pub acc_max: f64,
    /// Speed limit (m/s).
    pub vel_max: f64,
    /// Angular acceleration limit (rad/s^2).
    pub angular_acc_max: f64,
    /// Angular speed limit (rad/s).
    pub angular_vel_max: f64,
    /// A robot without a command for this long brakes to a stop (s).
    pub watchdog: f64,
    /// Time constant of the first-order lag between the command and the velocity the drive
    /// aims at (s); 0: none.
    pub response_lag: f64,
}

impl Default for RobotDynamics {
    /// 6 m/s^2, 4 m/s, 60 rad/s^2, 15 rad/s, 0.1 s watchdog, no lag.
    fn default() -> Self {
        RobotDynamics {
            acc_max: 6.0,
            vel_max: 4.0,
            angular_acc_max: 60.0,
            angular_vel_max: 15.0,
            watchdog: 0.1,
            response_lag: 0.0,
        }
    }
}

/// The motion state of a velocity-commanded robot (SI, field frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveState {
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Orientation (rad).
    pub orientation: f64,
    /// Angular velocity (rad/s).
    pub angular: f64,
    /// The lagged setpoint (velocity, angular velocity) the drive tracks.
    pub setpoint: (DVec2, f64),
}

impl RobotDynamics {
    /// Advances `s` by `dt` (s) under `command` (`None`: the watchdog has fired, stop).
    pub fn step(&self, s: &mut DriveState, command: Option<VelCommand>, dt: f64) {
        let (target_vel, target_w) =
            command.map_or((DVec2::ZERO, 0.0), |c| c.to_global(s.orientation));
        let target_vel = target_vel.clamp_length_max(self.vel_max);
        let target_w = target_w.clamp(-self.angular_vel_max, self.angular_vel_max);
        // First-order lag: the setpoint moves towards the target by 1 - exp(-dt / tau).
        let k = if self.response_lag > 0.0 {
            1.0 - (-dt / self.response_lag).exp()
        } else {
            1.0
        };
        let (sv, sw) = s.setpoint;
        s.setpoint = (sv + k * (target_vel - sv), sw + k * (target_w - sw));
        // Bounded acceleration towards the setpoint; position by the trapezoid rule.
        let dv = (s.setpoint.0 - s.vel).clamp_length_max(self.acc_max * dt);
        let v_new = s.vel + dv;
        s.pos += 0.5 * (s.vel + v_new) * dt;
        s.vel = v_new;
        let a = self.angular_acc_max * dt;
        let w_new = s.angular + (s.setpoint.1 - s.angular).clamp(-a, a);
        s.orientation =
            sslplan_trajectory::wrap_angle(s.orientation + 0.5 * (s.angular + w_new) * dt);
        s.angular = w_new;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_acceleration_then_speed_limit() {
        let d = RobotDynamics::default();
        let mut s = DriveState::default();
        let cmd = VelCommand::Global {
            vel: DVec2::new(10.0, 0.0),
            angular: 0.0,
        };
        // 0.5 s at 6 m/s^2: 3 m/s, 0.75 m; capped at 4 m/s after 2/3 s.
        for _ in 0..500 {
            d.step(&mut s, Some(cmd), 0.001);
        }
        assert!((s.vel.x - 3.0).abs() < 1e-9 && (s.pos.x - 0.75).abs() < 1e-9);
        for _ in 0..500 {
            d.step(&mut s, Some(cmd), 0.001);
        }
        assert!((s.vel.x - 4.0).abs() < 1e-9);
        // No command: brakes at 6 m/s^2.
        for _ in 0..1000 {
            d.step(&mut s, None, 0.001);
        }
        assert_eq!(s.vel, DVec2::ZERO);
    }

    #[test]
    fn response_lag_is_first_order() {
        let d = RobotDynamics {
            acc_max: 1000.0,
            response_lag: 0.05,
            ..RobotDynamics::default()
        };
        let mut s = DriveState::default();
        let cmd = VelCommand::Global {
            vel: DVec2::new(1.0, 0.0),
            angular: 0.0,
        };
        for _ in 0..50 {
            d.step(&mut s, Some(cmd), 0.001);
        }
        // After one time constant the setpoint is at 1 - 1/e of the step.
        let expect = 1.0 - (-1.0f64).exp();
        assert!((s.setpoint.0.x - expect).abs() < 1e-9, "{:?}", s.setpoint);
        assert!((s.vel.x - expect).abs() < 1e-9);
    }

    #[test]
    fn local_commands_turn_with_the_robot() {
        let d = RobotDynamics::default();
        let mut s = DriveState {
            orientation: std::f64::consts::FRAC_PI_2,
            ..DriveState::default()
        };
        let cmd = VelCommand::Local {
            forward: 1.0,
            left: 0.0,
            angular: 0.0,
        };
        for _ in 0..1000 {
            d.step(&mut s, Some(cmd), 0.001);
        }
        assert!((s.vel - DVec2::new(0.0, 1.0)).length() < 1e-9);
        let nan = VelCommand::Global {
            vel: DVec2::new(f64::NAN, 0.0),
            angular: 0.0,
        };
        d.step(&mut s, Some(nan), 0.001);
        assert!(s.vel.is_finite() && s.pos.is_finite());
    }
}
