//! Seeded benchmark constellations of the design paper's evaluation (section 2.7), as plain
//! data: where the robots stand, which team they belong to, the ball, and where robot 0
//! starts and goes.
//!
//! * [`random`]: the paper's crowded constellations (figure 4): 32 robots, a ball and our
//!   defense area in one half of a Division A field, robot 0 from one corner to the
//!   diagonally opposite one.
//! * [`wall`]: figure 5, a line of 31 robots with a gap at the top edge.
//!
//! The same seed always gives the same constellation (ChaCha8).
//!
//! ```
//! use sslplan_world::constellation::{random, Side};
//! let c = random(7);
//! assert_eq!(c.robots.len(), 32);
//! assert_eq!(c.robots.iter().filter(|r| r.side == Side::Own).count(), 16);
//! assert_eq!(c, random(7));
//! ```

use crate::field::{Field, Rect};
use crate::robot::{RobotId, Team};
use crate::snapshot::{BallSnapshot, RobotSnapshot, WorldSnapshot};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which side a robot plays for, seen from robot 0's team.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Robot 0's team.
    Own,
    /// The other team.
    Opponent,
}

impl Side {
    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Own => Side::Opponent,
            Side::Opponent => Side::Own,
        }
    }

    /// The name used in traces and JSON: `"own"` or `"opponent"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Own => "own",
            Side::Opponent => "opponent",
        }
    }
}

/// One robot of a constellation, at rest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlacedRobot {
    /// Its id within its team.
    pub id: RobotId,
    /// Its team.
    pub side: Side,
    /// Position (m).
    pub pos: DVec2,
}

/// A benchmark constellation: robot 0 (ours, `robots[0]`) drives from `start` to `dest`
/// among the other robots, which stand still.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constellation {
    /// The field.
    pub field: Field,
    /// The area the robots are placed in (m): for [`random`] the half x in [-6, 0].
    pub area: Rect,
    /// Our defense area as an obstacle, if the scenario has one.
    pub defense_area: Option<Rect>,
    /// All robots; `robots[0]` is robot 0 of our team at `start`.
    pub robots: Vec<PlacedRobot>,
    /// Ball position (m), at rest.
    pub ball: DVec2,
    /// Start of robot 0 (m), at rest.
    pub start: DVec2,
    /// Destination of robot 0 (m).
    pub dest: DVec2,
    /// The seed it was generated from (0 for [`wall`]).
    pub seed: u64,
}

impl Constellation {
    /// Our robots other than robot 0.
    pub fn own_others(&self) -> impl Iterator<Item = &PlacedRobot> {
        self.robots.iter().skip(1).filter(|r| r.side == Side::Own)
    }

    /// The opponent robots.
    pub fn opponents(&self) -> impl Iterator<Item = &PlacedRobot> {
        self.robots.iter().filter(|r| r.side == Side::Opponent)
    }

    /// The constellation as our team (blue) sees it at time 0: every robot at rest (ours
    /// blue, the opponents yellow), the ball at rest, normal play.
    pub fn snapshot(&self) -> WorldSnapshot {
        let mut w = WorldSnapshot::new(0.0, self.field);
        w.robots.extend(self.robots.iter().map(|r| {
            let team = match r.side {
                Side::Own => Team::Blue,
                Side::Opponent => Team::Yellow,
            };
            RobotSnapshot::at_rest(team, r.id, r.pos)
        }));
        w.ball = Some(BallSnapshot {
            pos: self.ball,
            vel: DVec2::ZERO,
        });
        w
    }
}

/// Start of robot 0 in [`random`] (m).
pub const RANDOM_START: DVec2 = DVec2::new(-5.75, -4.25);
/// Destination of robot 0 in [`random`] (m).
pub const RANDOM_DEST: DVec2 = DVec2::new(-0.25, 4.25);
/// Nothing else within this distance (m) of start or destination.
pub const RANDOM_KEEP_CLEAR: f64 = 0.5;
/// Robots at least this far (m) from the ball.
pub const RANDOM_BALL_CLEARANCE: f64 = 0.112;
/// Robots at least this far apart (m, center to center).
pub const RANDOM_ROBOT_SPACING: f64 = 0.2;
/// Robots stay out of the defense area grown by this (m).
pub const RANDOM_DEFENSE_MARGIN: f64 = 0.1;
/// Number of robots besides robot 0: 15 ours, then 16 opponents.
pub const RANDOM_OTHERS: usize = 31;
/// Own robots among them.
pub const RANDOM_OWN_OTHERS: usize = 15;

/// Draws at most this many times per object before taking the last draw (never reached
/// with the rules above; it only guards against an endless loop).
const MAX_DRAWS: usize = 100_000;

/// The paper's random crowded constellation number `seed` (section 2.7, figure 4), placed by
/// the rules of the evaluation issue:
/// * the half of a Division A field, x in [-6, 0], y in [-4.5, 4.5], our defense area at
///   x = -6;
/// * robot 0 (ours) at rest at (-5.75, -4.25), destination (-0.25, 4.25);
/// * the ball uniform in the half, re-drawn while within 0.5 m of start or destination or
///   inside the defense area;
/// * 31 more robots, one by one, uniform in the half, each re-drawn while within 0.5 m of
///   start or destination, within 0.112 m of the ball, within 0.2 m of an earlier robot or
///   inside the defense area grown by 0.1 m; the first 15 are ours (ids 1 to 15), the other
///   16 opponents (ids 0 to 15).
pub fn random(seed: u64) -> Constellation {
    let field = Field::DIVISION_A;
    let area = Rect {
        min: DVec2::new(-field.length / 2.0, -field.width / 2.0),
        max: DVec2::new(0.0, field.width / 2.0),
    };
    let defense = field.own_defense_area();
    let grown = defense.grown(RANDOM_DEFENSE_MARGIN);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let draw = |rng: &mut ChaCha8Rng| {
        DVec2::new(
            rng.random_range(area.min.x..area.max.x),
            rng.random_range(area.min.y..area.max.y),
        )
    };
    let near_ends = |p: DVec2| {
        p.distance(RANDOM_START) < RANDOM_KEEP_CLEAR || p.distance(RANDOM_DEST) < RANDOM_KEEP_CLEAR
    };

    let mut ball = draw(&mut rng);
    for _ in 0..MAX_DRAWS {
        if !(near_ends(ball) || defense.contains(ball)) {
            break;
        }
        ball = draw(&mut rng);
    }

    let mut robots = Vec::with_capacity(RANDOM_OTHERS + 1);
    robots.push(PlacedRobot {
        id: 0,
        side: Side::Own,
        pos: RANDOM_START,
    });
    for i in 0..RANDOM_OTHERS {
        let bad = |p: DVec2, placed: &[PlacedRobot]| {
            near_ends(p)
                || p.distance(ball) < RANDOM_BALL_CLEARANCE
                || placed[1..]
                    .iter()
                    .any(|r| r.pos.distance(p) < RANDOM_ROBOT_SPACING)
                || grown.contains(p)
        };
        let mut p = draw(&mut rng);
        for _ in 0..MAX_DRAWS {
            if !bad(p, &robots) {
                break;
            }
            p = draw(&mut rng);
        }
        let (id, side) = if i < RANDOM_OWN_OTHERS {
            (i as RobotId + 1, Side::Own)
        } else {
            ((i - RANDOM_OWN_OTHERS) as RobotId, Side::Opponent)
        };
        robots.push(PlacedRobot { id, side, pos: p });
    }
    Constellation {
        field,
        area,
        defense_area: Some(defense),
        robots,
        ball,
        start: RANDOM_START,
        dest: RANDOM_DEST,
        seed,
    }
}

/// Start of robot 0 in [`wall`] (m).
pub const WALL_START: DVec2 = DVec2::new(-4.5, -2.0);
/// Destination of robot 0 in [`wall`] (m).
pub const WALL_DEST: DVec2 = DVec2::new(-1.5, -2.0);
/// The wall's x (m).
pub const WALL_X: f64 = -3.0;
/// y of the lowest wall robot (m).
pub const WALL_Y0: f64 = -4.41;
/// Distance between wall robots (m, center to center).
pub const WALL_SPACING: f64 = 0.25;

/// The wall of figure 5: 31 robots standing at x = -3.0, y = -4.41 + 0.25 k (k = 0..30),
/// which leaves a gap at the top edge (1.32 m between the top robot's body and the
/// field line); robot 0 goes from (-4.5, -2.0) to
/// (-1.5, -2.0). The first 15 wall robots are ours (ids 1 to 15), the other 16 opponents
/// (ids 0 to 15), as in [`random`]. No defense area, no moving ball (the ball lies at the
/// top right corner of the half, out of the way).
pub fn wall() -> Constellation {
    let field = Field::DIVISION_A;
    let area = Rect {
        min: DVec2::new(-field.length / 2.0, -field.width / 2.0),
        max: DVec2::new(0.0, field.width / 2.0),
    };
    let mut robots = Vec::with_capacity(32);
    robots.push(PlacedRobot {
        id: 0,
        side: Side::Own,
        pos: WALL_START,
    });
    for k in 0..31usize {
        let pos = DVec2::new(WALL_X, WALL_Y0 + WALL_SPACING * k as f64);
        let (id, side) = if k < RANDOM_OWN_OTHERS {
            (k as RobotId + 1, Side::Own)
        } else {
            ((k - RANDOM_OWN_OTHERS) as RobotId, Side::Opponent)
        };
        robots.push(PlacedRobot { id, side, pos });
    }
    Constellation {
        field,
        area,
        defense_area: None,
        robots,
        ball: DVec2::new(-0.3, 4.2),
        start: WALL_START,
        dest: WALL_DEST,
        seed: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inside_grown_defense(p: DVec2) -> bool {
        // Independent: our Division A defense area spans x <= -6 + 1.8, |y| <= 1.8.
        p.x <= -4.2 + 0.1 && p.y.abs() <= 1.8 + 0.1
    }

    #[test]
    fn random_respects_every_spacing_rule() {
        for seed in 0..200u64 {
            let c = random(seed);
            assert_eq!(c.robots.len(), 32);
            assert_eq!(c.robots[0].pos, DVec2::new(-5.75, -4.25));
            assert_eq!(c.dest, DVec2::new(-0.25, 4.25));
            let b = c.ball;
            assert!((-6.0..=0.0).contains(&b.x) && (-4.5..=4.5).contains(&b.y));
            assert!(b.distance(c.start) >= 0.5 && b.distance(c.dest) >= 0.5);
            assert!(!(b.x <= -4.2 && b.y.abs() <= 1.8), "ball in defense area");
            for (i, r) in c.robots.iter().enumerate().skip(1) {
                let p = r.pos;
                assert!((-6.0..=0.0).contains(&p.x) && (-4.5..=4.5).contains(&p.y));
                assert!(
                    p.distance(c.start) >= 0.5,
                    "seed {seed} robot {i} near start"
                );
                assert!(p.distance(c.dest) >= 0.5, "seed {seed} robot {i} near dest");
                assert!(p.distance(b) >= 0.112, "seed {seed} robot {i} on the ball");
                assert!(!inside_grown_defense(p), "seed {seed} robot {i} in defense");
                for q in &c.robots[1..i] {
                    assert!(p.distance(q.pos) >= 0.2, "seed {seed} robot {i} too close");
                }
            }
            let own = c.robots.iter().filter(|r| r.side == Side::Own).count();
            assert_eq!(own, 16);
            assert_eq!(c.opponents().count(), 16);
            assert_eq!(c.own_others().count(), 15);
        }
    }

    #[test]
    fn random_is_deterministic_and_seeds_differ() {
        assert_eq!(random(42), random(42));
        assert_ne!(random(42).robots, random(43).robots);
    }

    #[test]
    fn random_uses_the_whole_half() {
        // Over many constellations robots land in every quarter of the half.
        let mut quarters = [0usize; 4];
        for seed in 0..20 {
            for r in random(seed).robots.iter().skip(1) {
                let q = (r.pos.x > -3.0) as usize * 2 + (r.pos.y > 0.0) as usize;
                quarters[q] += 1;
            }
        }
        assert!(quarters.iter().all(|&n| n > 60), "{quarters:?}");
    }

    #[test]
    fn wall_leaves_a_gap_at_the_top() {
        let c = wall();
        assert_eq!(c.robots.len(), 32);
        let ys: Vec<f64> = c.robots[1..].iter().map(|r| r.pos.y).collect();
        assert!((ys[0] + 4.41).abs() < 1e-12);
        assert!((ys[30] - 3.09).abs() < 1e-9);
        assert!(c.robots[1..].iter().all(|r| r.pos.x == -3.0));
        // Gap between the top robot's body and the field edge: 4.5 - 3.09 - 0.09 m.
        let gap = 4.5 - (ys[30] + 0.09);
        assert!((gap - 1.32).abs() < 1e-9, "{gap}");
        assert_eq!(c.start, DVec2::new(-4.5, -2.0));
        assert_eq!(c.dest, DVec2::new(-1.5, -2.0));
    }
}
