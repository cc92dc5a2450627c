//! The motion constraints of the referee's game states (SSL rules, section "Game States"
//! and the states' own sections: "Halt", "Stop", "Ball Placement", "Kick-Off",
//! "Free Kick", "Penalty Kick", "Timeout"): which zones a state forbids to which of our
//! robots, the speed limit it sets, and where a destination inside a zone moves. The zones
//! are [`RuleZoneObstacle`]s in the team's obstacle set ([`super::build_obstacles`]), so a
//! robot inside one when it appears leaves it by the planner's way out of a start inside an
//! obstacle (the quickest trajectory out), and none enters one.
//!
//! Every distance is the rules' plus [`TeamModel::rule_margin`], measured to the robot's
//! edge (the zone's radius adds the robot radius, as the planner plans for its center).

use super::model::TeamModel;
use crate::obstacle::RuleZoneObstacle;
use glam::DVec2;
use sslplan_world::rules::{PENALTY_BEHIND_BALL, STOP_BALL_DISTANCE};
use sslplan_world::{GameState, Rect, RobotId, Team, WorldSnapshot, ROBOT_RADIUS};

/// Our robots the caller names for the current state ([`super::Role`]): they are exempt
/// from the zones their job needs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Roles {
    /// The robot placing the ball in our ball placement.
    pub placer: Option<RobotId>,
    /// The robot taking our kick-off or penalty kick.
    pub kicker: Option<RobotId>,
    /// Our goalkeeper (the request's role, else the snapshot's goalkeeper id).
    pub keeper: Option<RobotId>,
}

/// At most this many zones per state.
pub const MAX_RULE_ZONES: usize = 2;

/// How far beyond the field a half-field zone reaches (m): further than any robot gets.
const BEYOND: f64 = 2.0;

/// Whether every robot stops: HALT, and a break (timeout, half time, the end) unless the
/// model allows free movement then.
pub fn halts(model: &TeamModel, game: GameState) -> bool {
    match game {
        GameState::Halt => true,
        GameState::Stopped => !model.stopped_free_movement,
        _ => false,
    }
}

/// The speed limit of robot `id` of `team` in `game` (m/s), if the state sets one: STOP's,
/// and during a ball placement for every robot but our placer (the game controller enters
/// placement from STOP; the rules' placement section keeps the robots off the ball, and we
/// keep STOP's speed too).
pub fn speed_limit(
    model: &TeamModel,
    team: Team,
    game: GameState,
    roles: &Roles,
    id: RobotId,
) -> Option<f64> {
    match game {
        GameState::Stop => Some(model.stop_speed),
        GameState::BallPlacement { by, .. } if !(by == team && roles.placer == Some(id)) => {
            Some(model.stop_speed)
        }
        _ => None,
    }
}

/// The zones `game` forbids to `team`'s robots in `snapshot`, each with the robots it
/// exempts (STOP's ball circle is the [`crate::obstacle::BallRestrictionObstacle`] of
/// [`super::build_obstacles`], not one of these).
pub fn rule_zones(
    model: &TeamModel,
    team: Team,
    snapshot: &WorldSnapshot,
    roles: &Roles,
) -> [Option<RuleZoneObstacle>; MAX_RULE_ZONES] {
    let keep = STOP_BALL_DISTANCE + ROBOT_RADIUS + model.rule_margin;
    let ball = snapshot.ball.map(|b| b.pos);
    let field = &snapshot.field;
    match snapshot.game {
        GameState::BallPlacement { by, target } => {
            let except = [roles.placer.filter(|_| by == team), None];
            let a = ball.unwrap_or(target);
            [
                Some(RuleZoneObstacle::capsule(a, target, keep).except(except)),
                None,
            ]
        }
        GameState::FreeKick { by } if by != team => {
            [ball.map(|b| RuleZoneObstacle::capsule(b, b, keep)), None]
        }
        GameState::Kickoff { by } => {
            let except = [roles.kicker.filter(|_| by == team), None];
            // The other half, from the halfway line on (robots keep their body in ours).
            let other = -snapshot.own_goal_sign(team);
            let h = DVec2::new(field.length / 2.0, field.width / 2.0) + DVec2::splat(BEYOND);
            let half = Rect::from_corners(DVec2::new(0.0, -h.y), DVec2::new(other * h.x, h.y));
            let circle = field.center_circle_radius + ROBOT_RADIUS + model.rule_margin;
            [
                Some(RuleZoneObstacle::rect(half, ROBOT_RADIUS + model.rule_margin).except(except)),
                Some(RuleZoneObstacle::capsule(DVec2::ZERO, DVec2::ZERO, circle).except(except)),
            ]
        }
        GameState::Penalty { by } => {
            let Some(b) = ball else {
                return [None, None];
            };
            // The kick goes towards the defending team's goal; everyone else stays behind
            // the line PENALTY_BEHIND_BALL behind the ball, on the other side of it.
            let defending = by.opponent();
            let towards = snapshot.own_goal_sign(defending);
            let line = b.x - towards * PENALTY_BEHIND_BALL;
            let h = DVec2::new(field.length / 2.0, field.width / 2.0) + DVec2::splat(BEYOND);
            let zone = Rect::from_corners(DVec2::new(line, -h.y), DVec2::new(towards * h.x, h.y));
            let except = if team == by {
                [roles.kicker, None]
            } else {
                [roles.keeper, None]
            };
            let margin = ROBOT_RADIUS + model.rule_margin;
            [
                Some(RuleZoneObstacle::rect(zone, margin).except(except)),
                None,
            ]
        }
        _ => [None, None],
    }
}

/// Where robot `id` at `robot` (m) of `team` may go instead of `dest` (m) in `snapshot`:
/// out of every zone that applies to it, to the nearest allowed point
/// (`rule_destination_clearance` beyond the zone's border; a few rounds, as zones can
/// touch), and for the defending goalkeeper of a penalty onto its goal line (as far out as
/// the field border margin lets it: with the default margin its edge touches the line)
/// within the goal's width.
pub fn legal_destination(
    model: &TeamModel,
    team: Team,
    snapshot: &WorldSnapshot,
    roles: &Roles,
    zones: &[Option<RuleZoneObstacle>],
    id: RobotId,
    dest: DVec2,
) -> DVec2 {
    let mut d = dest;
    if let GameState::Penalty { by } = snapshot.game {
        if by != team && roles.keeper == Some(id) {
            let f = &snapshot.field;
            let x = snapshot.own_goal_sign(team) * (f.length / 2.0 - model.border_margin);
            let y = d.y.clamp(-f.goal_width / 2.0, f.goal_width / 2.0);
            return DVec2::new(x, y);
        }
    }
    let applying = || {
        zones
            .iter()
            .flatten()
            .filter(|z| !z.except.contains(&Some(id)))
    };
    for _ in 0..3 {
        let Some(z) = applying().find(|z| z.shape.contains(d)) else {
            break;
        };
        d = z.shape.project_out(d, model.rule_destination_clearance);
    }
    if d.is_finite() {
        d
    } else {
        dest
    }
}
