//! The one contact model of the simulator: two robots touch when their circles overlap; a
//! contact is counted when it starts, and it is a bot crash when the robots closed in on
//! each other faster than the SSL rules allow ([`CRASH_SPEED`]), measured along the line
//! between their centers. Robots that execute velocity commands are also separated
//! (inelastic: the closing velocity is removed); robots that follow their plan exactly are
//! only observed.

use glam::DVec2;
use sslplan_world::ROBOT_RADIUS;

/// A contact with a closing speed above this (m/s) is a bot crash (SSL rules, automatic
/// referee), from [`sslplan_world::rules::BOT_CRASH_SPEED`].
pub const CRASH_SPEED: f64 = sslplan_world::rules::BOT_CRASH_SPEED;

/// The unit vector from `a` to `b` (x when they coincide).
pub fn normal(a: DVec2, b: DVec2) -> DVec2 {
    let d = b - a;
    let l = d.length();
    if l > 1e-9 {
        d / l
    } else {
        DVec2::X
    }
}

/// Speed (m/s) at which robot `a` (at `pa` with `va`) and robot `b` approach each other
/// along the line between their centers; negative when they move apart.
pub fn closing_speed(pa: DVec2, va: DVec2, pb: DVec2, vb: DVec2) -> f64 {
    (va - vb).dot(normal(pa, pb))
}

/// The gap between the bodies of two robots at `pa` and `pb` (m; negative: they overlap).
pub fn gap(pa: DVec2, pb: DVec2) -> f64 {
    (pa - pb).length() - 2.0 * ROBOT_RADIUS
}

/// A contact that started.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactStart {
    /// Closing speed at the start (m/s).
    pub closing_speed: f64,
    /// Whether it is a bot crash.
    pub crash: bool,
}

/// Which robot pairs touch, so that a contact counts once when it starts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactState {
    n: usize,
    touching: Vec<bool>,
}

impl ContactState {
    /// The state of `positions` (m): pairs that overlap already are not new contacts.
    pub fn new(positions: impl Iterator<Item = DVec2>) -> Self {
        let ps: Vec<DVec2> = positions.collect();
        let mut s = ContactState::default();
        s.resize(ps.len());
        for i in 0..ps.len() {
            for j in (i + 1)..ps.len() {
                s.touching[i * s.n + j] = gap(ps[i], ps[j]) < 0.0;
            }
        }
        s
    }

    /// Makes room for `n` robots (new pairs are apart).
    pub fn resize(&mut self, n: usize) {
        if n == self.n {
            return;
        }
        let mut t = vec![false; n * n];
        for i in 0..self.n.min(n) {
            for j in (i + 1)..self.n.min(n) {
                t[i * n + j] = self.touching[i * self.n + j];
            }
        }
        self.n = n;
        self.touching = t;
    }

    /// Updates pair `(i, j)` (`i < j`) with the robots' states; `Some` when a contact starts.
    pub fn update(
        &mut self,
        (i, pa, va): (usize, DVec2, DVec2),
        (j, pb, vb): (usize, DVec2, DVec2),
    ) -> Option<ContactStart> {
        let k = i * self.n + j;
        let overlap = gap(pa, pb) < 0.0;
        let was = std::mem::replace(&mut self.touching[k], overlap);
        (overlap && !was).then(|| {
            let closing_speed = closing_speed(pa, va, pb, vb);
            ContactStart {
                closing_speed,
                crash: closing_speed > CRASH_SPEED,
            }
        })
    }

    /// Whether pair `(i, j)` (`i < j`) touched at the last update.
    pub fn touching(&self, i: usize, j: usize) -> bool {
        self.touching[i * self.n + j]
    }
}

/// Pushes two overlapping robots apart and removes their closing velocity (inelastic);
/// `share_a` of the push and velocity change goes to `a` (0.5 for equal robots, 0 when `a`
/// cannot be moved).
pub fn separate(a: (&mut DVec2, &mut DVec2), b: (&mut DVec2, &mut DVec2), share_a: f64) {
    let n = normal(*a.0, *b.0);
    let depth = -gap(*a.0, *b.0);
    if depth <= 0.0 {
        return;
    }
    let closing = (*a.1 - *b.1).dot(n);
    *a.0 -= share_a * depth * n;
    *b.0 += (1.0 - share_a) * depth * n;
    if closing > 0.0 {
        *a.1 -= share_a * closing * n;
        *b.1 += (1.0 - share_a) * closing * n;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_and_grazing_contacts() {
        let mut s = ContactState::new([DVec2::ZERO, DVec2::new(1.0, 0.0)].into_iter());
        // Apart: nothing.
        let a = (0, DVec2::ZERO, DVec2::new(1.0, 0.0));
        assert!(s
            .update(a, (1, DVec2::new(1.0, 0.0), DVec2::ZERO))
            .is_none());
        // Head-on at 1 + 1 m/s: a crash (2 > 1.5), counted once.
        let b = (1, DVec2::new(0.15, 0.0), DVec2::new(-1.0, 0.0));
        let c = s.update(a, b).unwrap();
        assert!((c.closing_speed - 2.0).abs() < 1e-12 && c.crash);
        assert!(s.update(a, b).is_none());
        // Sideways at 2 m/s relative (perpendicular to the line of centers): no closing.
        let mut s = ContactState::new([DVec2::ZERO, DVec2::new(1.0, 0.0)].into_iter());
        let a = (0, DVec2::ZERO, DVec2::new(0.0, 1.0));
        let b = (1, DVec2::new(0.17, 0.0), DVec2::new(0.0, -1.0));
        let c = s.update(a, b).unwrap();
        assert!(c.closing_speed.abs() < 1e-12 && !c.crash);
    }

    #[test]
    fn start_overlaps_are_not_contacts() {
        let mut s = ContactState::new([DVec2::ZERO, DVec2::new(0.1, 0.0)].into_iter());
        let c = s.update(
            (0, DVec2::ZERO, DVec2::X * 3.0),
            (1, DVec2::new(0.1, 0.0), DVec2::ZERO),
        );
        assert!(c.is_none() && s.touching(0, 1));
    }

    #[test]
    fn separation_removes_overlap_and_closing_velocity() {
        let (mut pa, mut va) = (DVec2::ZERO, DVec2::new(2.0, 0.0));
        let (mut pb, mut vb) = (DVec2::new(0.1, 0.0), DVec2::ZERO);
        separate((&mut pa, &mut va), (&mut pb, &mut vb), 0.5);
        assert!(((pb - pa).length() - 2.0 * ROBOT_RADIUS).abs() < 1e-12);
        assert!(((va - vb).x).abs() < 1e-12 && (va.x - 1.0).abs() < 1e-12);
        // An immovable `a`: `b` takes everything.
        let (mut pa, mut va) = (DVec2::ZERO, DVec2::ZERO);
        let (mut pb, mut vb) = (DVec2::new(0.1, 0.0), DVec2::new(-1.0, 0.0));
        separate((&mut pa, &mut va), (&mut pb, &mut vb), 0.0);
        assert_eq!((pa, va), (DVec2::ZERO, DVec2::ZERO));
        assert!((pb.x - 2.0 * ROBOT_RADIUS).abs() < 1e-12 && vb.x.abs() < 1e-12);
    }
}
