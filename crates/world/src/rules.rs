//! Numbers from the SSL rules that the motion layer and the evaluation obey (SSL rules
//! 2024+, sections on crashing, STOP and ball placement; distances in m, speeds in m/s).

/// A collision of two robots whose relative speed exceeds this is a bot crash, judged
/// against the faster robot (m/s).
pub const BOT_CRASH_SPEED: f64 = 1.5;
/// Speed limit of every robot during STOP (m/s).
pub const STOP_SPEED: f64 = 1.5;
/// Distance every robot keeps from the ball during STOP and from the ball of an
/// opponent's free kick (m, from the robot's edge).
pub const STOP_BALL_DISTANCE: f64 = 0.5;
