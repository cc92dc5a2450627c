//! The two-phase ball model of ER-Force (ETDP 2016, the design paper's reference \[8\]):
//! the ball first slides with a high deceleration until its speed has fallen to a fraction of
//! the initial speed (5/7 for a solid sphere starting to roll), then rolls with a low one.

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Parameters of the two-phase ball model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BallModel {
    /// Deceleration while sliding (m/s^2, positive magnitude). Default 3.6.
    pub acc_slide: f64,
    /// Deceleration while rolling (m/s^2, positive magnitude). Default 0.4.
    pub acc_roll: f64,
    /// Fraction of the initial speed at which sliding turns into rolling. Default 5/7.
    pub k_switch: f64,
}

impl Default for BallModel {
    fn default() -> Self {
        BallModel {
            acc_slide: 3.6,
            acc_roll: 0.4,
            k_switch: 5.0 / 7.0,
        }
    }
}

impl BallModel {
    /// The ball's trajectory from `pos` (m) with velocity `vel` (m/s) under this model.
    ///
    /// Bad input never panics: a non-finite position is the origin, a non-finite velocity
    /// (or one so large that the model's times or distances overflow) leaves the ball at
    /// rest, a NaN `k_switch` is the default 5/7 and decelerations are taken by magnitude,
    /// within 1e-9 to 1e9 m/s^2 (NaN is 1e-9).
    pub fn trajectory(&self, pos: DVec2, vel: DVec2) -> BallTrajectory {
        let pos = if pos.is_finite() { pos } else { DVec2::ZERO };
        let vel = if vel.is_finite() { vel } else { DVec2::ZERO };
        let deceleration = |a: f64| {
            if a.is_nan() {
                1e-9
            } else {
                a.abs().clamp(1e-9, 1e9)
            }
        };
        let a_s = deceleration(self.acc_slide);
        let a_r = deceleration(self.acc_roll);
        let k = if self.k_switch.is_nan() {
            BallModel::default().k_switch
        } else {
            self.k_switch.clamp(0.0, 1.0)
        };
        let at_rest = BallTrajectory {
            pos,
            dir: DVec2::ZERO,
            speed: 0.0,
            a_s,
            a_r,
            v_switch: 0.0,
            t_switch: 0.0,
            d_switch: 0.0,
            t_stop: 0.0,
        };
        let speed = vel.length();
        if !(speed > 0.0 && speed.is_finite()) {
            return at_rest;
        }
        let dir = vel / speed;
        let v_switch = speed * k;
        let t_switch = (speed - v_switch) / a_s;
        let d_switch = (speed * speed - v_switch * v_switch) / (2.0 * a_s);
        let t_stop = t_switch + v_switch / a_r;
        let d_stop = d_switch + v_switch * v_switch / (2.0 * a_r);
        if !(t_stop.is_finite() && d_stop.is_finite() && (pos + dir * d_stop).is_finite()) {
            return at_rest;
        }
        BallTrajectory {
            pos,
            dir,
            speed,
            a_s,
            a_r,
            v_switch,
            t_switch,
            d_switch,
            t_stop,
        }
    }

    /// The initial speed (m/s) with which a ball kicked now covers `distance` (m) and still
    /// has `end_speed` (m/s) when it gets there.
    pub fn kick_speed_for(&self, distance: f64, end_speed: f64) -> f64 {
        let a_s = self.acc_slide.abs().max(1e-9);
        let a_r = self.acc_roll.abs().max(1e-9);
        let k = self.k_switch.clamp(0.0, 1.0);
        let distance = distance.max(0.0);
        let end_speed = end_speed.max(0.0);
        // Distance until the speed equals end_speed, as a function of v0; monotone in v0.
        let dist_to = |v0: f64| -> f64 {
            let vs = v0 * k;
            if end_speed >= vs {
                (v0 * v0 - end_speed * end_speed) / (2.0 * a_s)
            } else {
                (v0 * v0 - vs * vs) / (2.0 * a_s) + (vs * vs - end_speed * end_speed) / (2.0 * a_r)
            }
        };
        let (mut lo, mut hi) = (end_speed, end_speed + 1.0);
        while dist_to(hi) < distance && hi < 1e4 {
            hi *= 2.0;
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if dist_to(mid) < distance {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }
}

/// A ball rolling straight under the two-phase model; all queries are O(1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallTrajectory {
    pos: DVec2,
    dir: DVec2,
    speed: f64,
    a_s: f64,
    a_r: f64,
    v_switch: f64,
    t_switch: f64,
    d_switch: f64,
    t_stop: f64,
}

impl BallTrajectory {
    /// Distance travelled after `t` seconds (m).
    #[inline]
    pub fn distance(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, self.t_stop);
        if t <= self.t_switch {
            self.speed * t - 0.5 * self.a_s * t * t
        } else {
            let tr = t - self.t_switch;
            self.d_switch + self.v_switch * tr - 0.5 * self.a_r * tr * tr
        }
    }

    /// Speed after `t` seconds (m/s).
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, self.t_stop);
        if t <= self.t_switch {
            self.speed - self.a_s * t
        } else {
            (self.v_switch - self.a_r * (t - self.t_switch)).max(0.0)
        }
    }

    /// Position at time `t` (s) (m).
    #[inline]
    pub fn position(&self, t: f64) -> DVec2 {
        self.pos + self.dir * self.distance(t)
    }

    /// Velocity at time `t` (s) (m/s).
    #[inline]
    pub fn velocity(&self, t: f64) -> DVec2 {
        self.dir * self.speed(t)
    }

    /// When the ball comes to rest (s).
    #[inline]
    pub fn stop_time(&self) -> f64 {
        self.t_stop
    }

    /// Where the ball comes to rest (m).
    #[inline]
    pub fn stop_position(&self) -> DVec2 {
        self.position(self.t_stop)
    }

    /// When the slide phase ends (s).
    #[inline]
    pub fn switch_time(&self) -> f64 {
        self.t_switch
    }

    /// Time (s) at which the ball has travelled `distance` (m), or `None` if it stops before.
    pub fn time_for_distance(&self, distance: f64) -> Option<f64> {
        if distance <= 0.0 {
            return Some(0.0);
        }
        if distance > self.distance(self.t_stop) + 1e-12 {
            return None;
        }
        if distance <= self.d_switch {
            // speed t - a/2 t^2 = d  ->  t = (v - sqrt(v^2 - 2 a d)) / a
            let disc = (self.speed * self.speed - 2.0 * self.a_s * distance).max(0.0);
            Some((self.speed - disc.sqrt()) / self.a_s)
        } else {
            let dr = distance - self.d_switch;
            let disc = (self.v_switch * self.v_switch - 2.0 * self.a_r * dr).max(0.0);
            Some(self.t_switch + (self.v_switch - disc.sqrt()) / self.a_r)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_gives_a_finite_ball_and_never_panics() {
        let bad = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            0.0,
        ];
        for &a in &bad {
            for &k in &bad {
                let m = BallModel {
                    acc_slide: a,
                    acc_roll: a,
                    k_switch: k,
                };
                for &v in &bad {
                    for &p in &bad {
                        let b = m.trajectory(DVec2::new(p, 1.0), DVec2::new(v, -v));
                        for t in [f64::NAN, -1.0, 0.0, 0.5, 1e300, f64::INFINITY] {
                            // NaN time is the caller's NaN; every other time is finite.
                            let q = b.position(t);
                            assert!(t.is_nan() || q.is_finite(), "{m:?} {v} {p} {t}: {q:?}");
                            assert!(t.is_nan() || b.velocity(t).is_finite());
                        }
                        assert!(b.stop_time().is_finite() && b.stop_time() >= 0.0);
                        assert!(b.stop_position().is_finite());
                        let _ = b.time_for_distance(f64::NAN);
                        let _ = b.time_for_distance(1e300);
                        let _ = m.kick_speed_for(v, p);
                    }
                }
            }
        }
        // A model with a NaN switch fraction behaves as the default one.
        let m = BallModel {
            k_switch: f64::NAN,
            ..BallModel::default()
        };
        let v = DVec2::new(4.0, 0.0);
        assert_eq!(
            m.trajectory(DVec2::ZERO, v).stop_position(),
            BallModel::default()
                .trajectory(DVec2::ZERO, v)
                .stop_position()
        );
    }

    #[test]
    fn phases_match_kinematics_by_hand() {
        let m = BallModel::default();
        let b = m.trajectory(DVec2::ZERO, DVec2::new(7.0, 0.0));
        // slide from 7 to 5 m/s at 3.6 m/s^2: t = 2/3.6, d = (49-25)/7.2
        assert!((b.switch_time() - 2.0 / 3.6).abs() < 1e-12);
        assert!((b.distance(b.switch_time()) - 24.0 / 7.2).abs() < 1e-12);
        // roll from 5 m/s at 0.4: 12.5 s, 31.25 m more
        assert!((b.stop_time() - (2.0 / 3.6 + 12.5)).abs() < 1e-9);
        assert!((b.stop_position().x - (24.0 / 7.2 + 31.25)).abs() < 1e-9);
        let t = b.time_for_distance(10.0).unwrap();
        assert!((b.distance(t) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn kick_speed_reaches_distance_with_end_speed() {
        let m = BallModel::default();
        let v0 = m.kick_speed_for(4.0, 1.0);
        let b = m.trajectory(DVec2::ZERO, DVec2::new(v0, 0.0));
        let t = b.time_for_distance(4.0).unwrap();
        assert!((b.speed(t) - 1.0).abs() < 1e-6);
    }
}
