//! Pass targets (TIGERs ETDP 2017): candidate points sampled around each of our robots that
//! could receive, inside the field and outside both defense areas; each rated, the best per
//! robot kept, and the best of all chosen by equation (8).

use serde::{Deserialize, Serialize};
use sslplan_world::{DVec2, RobotId, ROBOT_RADIUS};

use crate::rating::{select_best, Rater, Rating, Strategy};
use crate::situation::OurRobot;

/// Our robot within this distance of the pass origin is the passer, not a receiver (m).
pub const PASSER_RADIUS: f64 = 0.3;
/// Radii of the candidate rings around a receiver (m); 0 is the robot's own position.
pub const RING_RADII: [f64; 4] = [0.0, 0.3, 0.6, 0.9];
/// Candidates per ring (except radius 0).
pub const RING_POINTS: usize = 12;

/// A rated pass target of one receiver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PassTarget {
    /// The receiving robot.
    pub robot_id: RobotId,
    /// Where the ball is to be received (m).
    pub pos: DVec2,
    /// Its rating.
    pub rating: Rating,
}

/// Whether a receiver can stand at `p`: a robot there is fully inside the playing area and
/// does not touch either defense area.
pub fn is_receivable(rater: &Rater, p: DVec2) -> bool {
    let f = rater.field();
    f.playing_area().grown(-ROBOT_RADIUS).contains(p)
        && !f.own_defense_area().grown(ROBOT_RADIUS).contains(p)
        && !f.opponent_defense_area().grown(ROBOT_RADIUS).contains(p)
}

/// The candidate points around one receiver at `pos` (m), receivable ones only, in ring order.
pub fn candidates(rater: &Rater, pos: DVec2) -> impl Iterator<Item = DVec2> + '_ {
    RING_RADII
        .iter()
        .flat_map(move |&r| {
            let n = if r > 0.0 { RING_POINTS } else { 1 };
            (0..n).map(move |k| {
                let phi = std::f64::consts::TAU * k as f64 / n as f64;
                pos + DVec2::from_angle(phi) * r
            })
        })
        .filter(move |&p| is_receivable(rater, p))
}

/// The best pass target of every receiver (our robots except the passer at the origin),
/// chosen among its candidates by equation (8) applied to that robot alone. Robots without a
/// receivable candidate are left out.
pub fn pass_targets(rater: &Rater, ours: &[OurRobot]) -> Vec<PassTarget> {
    let mut out = Vec::with_capacity(ours.len());
    let mut rated: Vec<(DVec2, Rating)> = Vec::new();
    let mut ratings: Vec<Rating> = Vec::new();
    for robot in ours {
        if (robot.pos - rater.origin()).length() < PASSER_RADIUS {
            continue;
        }
        rated.clear();
        rated.extend(candidates(rater, robot.pos).map(|p| (p, rater.rate(p))));
        ratings.clear();
        ratings.extend(rated.iter().map(|&(_, r)| r));
        if let Some((i, _)) = select_best(&ratings) {
            out.push(PassTarget {
                robot_id: robot.id,
                pos: rated[i].0,
                rating: rated[i].1,
            });
        }
    }
    out
}

/// `T_best`, equation (8) over the receivers' best targets, with its strategy.
pub fn best_pass_target(targets: &[PassTarget]) -> Option<(PassTarget, Strategy)> {
    let ratings: Vec<Rating> = targets.iter().map(|t| t.rating).collect();
    select_best(&ratings).map(|(i, s)| (targets[i], s))
}
