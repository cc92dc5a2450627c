//! Composition: follow one trajectory until a switch time, then a second one.

use crate::two_d::clamp_overspeed_2d;
use crate::warp::TimeWarp;
use crate::{check_finite, check_finite_any, DVec2, Limits, State2d, Traj2d, TrajError};

/// Follows `first` until `t_switch`, then `second`, which starts from `first`'s state at
/// `t_switch`. Without a second part it is just `first`. Optionally driven slower along the
/// same path ([`Composed2d::slowed`]); times are then the warped ones. `Copy`, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Composed2d {
    first: Traj2d,
    second: Option<Traj2d>,
    t_switch: f64,
    warp: Option<TimeWarp>,
}

impl Composed2d {
    /// A composition of a single trajectory (no switch).
    #[inline]
    pub fn single(first: Traj2d) -> Self {
        Composed2d {
            first,
            second: None,
            t_switch: first.total_time(),
            warp: None,
        }
    }

    /// Follows `first` until `t_switch` (s, clamped to `[0, first.total_time()]`), then the
    /// trajectory from `first`'s state at that time to rest at `dest` (m) under `limits`.
    /// Like [`Traj2d::new`], a speed above `limits.vmax` by less than
    /// [`crate::OVERSPEED_CLAMP`] is scaled down to `vmax` (then the velocity jumps by that
    /// much at `t_switch`; the position is always continuous).
    ///
    /// Errors: `t_switch` or `dest` NaN or infinite, `dest` beyond
    /// [`crate::MAX_MAGNITUDE`], or invalid limits.
    ///
    /// ```
    /// use sslplan_trajectory::{Composed2d, DVec2, Limits, Traj2d};
    /// let l = Limits::new(3.0, 3.0)?;
    /// let a = Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::new(4.0, 0.0), l)?;
    /// // Follow A for 0.8 s, then head for (2, 2) from A's state at that time.
    /// let c = Composed2d::new(a, 0.8, DVec2::new(2.0, 2.0), l)?;
    /// assert_eq!(c.position(0.8), a.position(0.8));
    /// assert_eq!(c.position(c.total_time()), DVec2::new(2.0, 2.0));
    /// # Ok::<(), sslplan_trajectory::TrajError>(())
    /// ```
    pub fn new(
        first: Traj2d,
        t_switch: f64,
        dest: DVec2,
        limits: Limits,
    ) -> Result<Self, TrajError> {
        check_finite_any("t_switch", t_switch)?;
        check_finite("dest.x", dest.x)?;
        check_finite("dest.y", dest.y)?;
        limits.validate()?;
        let t_switch = t_switch.clamp(0.0, first.total_time());
        let s = first.state(t_switch);
        // Replanning from a state slightly above the new vmax clamps, like Traj2d::new.
        let v = clamp_overspeed_2d(s.vel, limits.vmax);
        // Built in place in the result (no copy of the trajectories).
        let mut out = Ok(Composed2d {
            first,
            second: Some(Traj2d::EMPTY),
            t_switch,
            warp: None,
        });
        if let Ok(Composed2d {
            second: Some(second),
            ..
        }) = &mut out
        {
            second.generate_into(s.pos, v, dest, limits.vmax, limits.amax);
            if let Err(e) = second.check() {
                out = Err(e);
            }
        }
        out
    }

    /// The first trajectory (unwarped).
    #[inline]
    pub fn first(&self) -> &Traj2d {
        &self.first
    }

    /// The second trajectory, if any (its time 0 is `t_switch`; unwarped).
    #[inline]
    pub fn second(&self) -> Option<&Traj2d> {
        self.second.as_ref()
    }

    /// When the second trajectory takes over (s, on the unwarped path's clock).
    #[inline]
    pub fn t_switch(&self) -> f64 {
        self.t_switch
    }

    /// The time warp, if the path is driven slower ([`Composed2d::slowed`]).
    #[inline]
    pub fn warp(&self) -> Option<&TimeWarp> {
        self.warp.as_ref()
    }

    /// The same path driven under `warp` (on top of a warp it already has:
    /// [`TimeWarp::then`]): every position it passes is one of this trajectory's, in the
    /// same order; a warp to rate 0 stops on the path.
    pub fn slowed(mut self, warp: TimeWarp) -> Self {
        self.warp = Some(match self.warp {
            Some(w) => w.then(&warp),
            None => warp,
        });
        self
    }

    /// The duration of the unwarped path (s).
    #[inline]
    fn path_time(&self) -> f64 {
        match &self.second {
            Some(s) => self.t_switch + s.total_time(),
            None => self.first.total_time(),
        }
    }

    /// A time (s) from which [`Composed2d::state`] gives the same state, bit for bit, at
    /// every later time; `None` for a warped path. Unwarped, every part clamps its time
    /// to its end, and the 1 us beyond the path's end covers the rounding of the time
    /// after the switch (about 1e-16 s per second of path).
    #[inline]
    pub fn constant_from(&self) -> Option<f64> {
        match self.warp {
            Some(_) => None,
            None => Some(self.path_time() + 1e-6),
        }
    }

    /// Total duration (s): until it rests at [`Composed2d::target`].
    #[inline]
    pub fn total_time(&self) -> f64 {
        let t = self.path_time();
        match &self.warp {
            Some(w) => w.time_of(t.min(w.sigma_max())),
            None => t,
        }
    }

    /// Final position (m): where it comes to rest.
    #[inline]
    pub fn target(&self) -> DVec2 {
        match &self.warp {
            Some(w) if w.sigma_max() < self.path_time() => self.path_position(w.sigma_max()),
            _ => match &self.second {
                Some(s) => s.target(),
                None => self.first.target(),
            },
        }
    }

    #[inline]
    fn path_state(&self, t: f64) -> State2d {
        match &self.second {
            Some(s) if t >= self.t_switch => s.state(t - self.t_switch),
            _ => self.first.state(t),
        }
    }

    #[inline]
    fn path_position(&self, t: f64) -> DVec2 {
        match &self.second {
            Some(s) if t >= self.t_switch => s.position(t - self.t_switch),
            _ => self.first.position(t),
        }
    }

    /// State at `t` (s). Warped: `p'(sigma) sigma'` and `p''(sigma) sigma'^2 + p'(sigma)
    /// sigma''` (chain rule), at rest once the path ends.
    #[inline]
    pub fn state(&self, t: f64) -> State2d {
        let Some(w) = &self.warp else {
            return self.path_state(t);
        };
        let (sigma, rate, rate_dot) = w.at(t);
        let end = self.path_time();
        if sigma >= end {
            return self.path_state(end);
        }
        let s = self.path_state(sigma);
        State2d {
            pos: s.pos,
            vel: s.vel * rate,
            acc: s.acc * (rate * rate) + s.vel * rate_dot,
        }
    }

    /// Position at `t` (m).
    #[inline]
    pub fn position(&self, t: f64) -> DVec2 {
        match &self.warp {
            None => self.path_position(t),
            Some(w) => self.path_position(w.at(t).0.min(self.path_time())),
        }
    }

    /// Velocity at `t` (m/s).
    #[inline]
    pub fn velocity(&self, t: f64) -> DVec2 {
        if self.warp.is_some() {
            return self.state(t).vel;
        }
        match &self.second {
            Some(s) if t >= self.t_switch => s.velocity(t - self.t_switch),
            _ => self.first.velocity(t),
        }
    }

    /// Acceleration at `t` (m/s^2).
    #[inline]
    pub fn acceleration(&self, t: f64) -> DVec2 {
        if self.warp.is_some() {
            return self.state(t).acc;
        }
        match &self.second {
            Some(s) if t >= self.t_switch => s.acceleration(t - self.t_switch),
            _ => self.first.acceleration(t),
        }
    }
}
