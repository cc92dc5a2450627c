//! Simulated vision: what the cameras of a field report of a [`World`] under a
//! [`Realism`] profile. One frame per camera per capture; a camera sees the part of the
//! field it covers (halves or quadrants, overlapping by the profile's strip, so objects
//! near a split are detected twice), each detection with Gaussian noise and shifted towards
//! its camera by the profile's offset; ball detections go missing at the profile's rate.
//! Delivery after the profile's delay is the consumer's ([`DelayLine`]).

use crate::realism::Realism;
use crate::world::World;
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan_world::noise::standard_normal;
use sslplan_world::{Field, Rect, RobotId, Team};
use std::collections::VecDeque;

/// A robot as one camera saw it (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenRobot {
    /// Team.
    pub team: Team,
    /// Id.
    pub id: RobotId,
    /// Position (m).
    pub pos: DVec2,
    /// Orientation (rad).
    pub orientation: f64,
}

/// One camera's frame (SI).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CameraFrame {
    /// Camera id.
    pub camera_id: u32,
    /// Frame number (the same for every camera of one capture).
    pub frame_number: u32,
    /// Capture time (s, simulated).
    pub t_capture: f64,
    /// Ball detections.
    pub balls: Vec<DVec2>,
    /// Robot detections.
    pub robots: Vec<SeenRobot>,
}

/// The area (m) camera `cam` of `cameras` (1, 2 or 4) sees on `field`, `overlap` (m)
/// included.
pub fn camera_area(field: &Field, cameras: u32, overlap: f64, cam: u32) -> Rect {
    let b = field.boundary();
    let half = overlap / 2.0;
    let c = b.center();
    let (min, max) = match cameras {
        2 if cam == 0 => (b.min, DVec2::new(c.x + half, b.max.y)),
        2 => (DVec2::new(c.x - half, b.min.y), b.max),
        4 => {
            let x = if cam % 2 == 0 {
                (b.min.x, c.x + half)
            } else {
                (c.x - half, b.max.x)
            };
            let y = if cam < 2 {
                (b.min.y, c.y + half)
            } else {
                (c.y - half, b.max.y)
            };
            (DVec2::new(x.0, y.0), DVec2::new(x.1, y.1))
        }
        _ => (b.min, b.max),
    };
    Rect { min, max }
}

/// Where camera `cam` hangs: above the center of the part of the field it covers (m).
pub fn camera_position(field: &Field, cameras: u32, cam: u32) -> DVec2 {
    camera_area(field, cameras, 0.0, cam).center()
}

/// The cameras of a field.
#[derive(Debug, Clone)]
pub struct Vision {
    realism: Realism,
    rng: ChaCha8Rng,
    frame_number: u32,
}

impl Vision {
    /// Cameras under `realism` whose noise comes from `seed`.
    pub fn new(realism: Realism, seed: u64) -> Self {
        Vision {
            realism,
            rng: ChaCha8Rng::seed_from_u64(seed),
            frame_number: 0,
        }
    }

    /// The profile.
    pub fn realism(&self) -> &Realism {
        &self.realism
    }

    /// Number of cameras.
    pub fn cameras(&self) -> u32 {
        match self.realism.cameras {
            2 | 4 => self.realism.cameras,
            _ => 1,
        }
    }

    /// One frame per camera of `world` now into `out` (its frames are reused).
    pub fn capture(&mut self, world: &World, out: &mut Vec<CameraFrame>) {
        let n = self.cameras() as usize;
        out.resize_with(n, CameraFrame::default);
        self.frame_number = self.frame_number.wrapping_add(1);
        let r = self.realism;
        let field = *world.field();
        for (cam, frame) in out.iter_mut().enumerate() {
            let cam = cam as u32;
            frame.camera_id = cam;
            frame.frame_number = self.frame_number;
            frame.t_capture = world.time;
            frame.balls.clear();
            frame.robots.clear();
            let area = camera_area(&field, n as u32, r.camera_overlap_m, cam);
            let eye = camera_position(&field, n as u32, cam);
            // Each camera's detections shifted towards that camera.
            let shift = |p: DVec2| p + (eye - p).normalize_or_zero() * r.camera_offset_m;
            let rng = &mut self.rng;
            if area.contains(world.ball_pos)
                && !(r.ball_missing > 0.0 && rng.random::<f64>() < r.ball_missing)
            {
                let noise = DVec2::new(standard_normal(rng), standard_normal(rng));
                frame
                    .balls
                    .push(shift(world.ball_pos) + r.ball_pos_sigma_m * noise);
            }
            for b in world
                .robots
                .iter()
                .filter(|b| b.present && area.contains(b.pos))
            {
                let noise = DVec2::new(standard_normal(rng), standard_normal(rng));
                let turn = r.robot_angle_sigma_rad * standard_normal(rng);
                frame.robots.push(SeenRobot {
                    team: b.team,
                    id: b.id,
                    pos: shift(b.pos) + r.robot_pos_sigma_m * noise,
                    orientation: sslplan_trajectory::wrap_angle(b.orientation + turn),
                });
            }
        }
    }
}

/// A queue that hands items out once their delivery time (s) has come, in order.
#[derive(Debug, Clone)]
pub struct DelayLine<T> {
    queue: VecDeque<(f64, T)>,
}

impl<T> Default for DelayLine<T> {
    fn default() -> Self {
        DelayLine {
            queue: VecDeque::new(),
        }
    }
}

impl<T> DelayLine<T> {
    /// Queues `item` for delivery at `due` (s); items are delivered in the order queued.
    pub fn push(&mut self, due: f64, item: T) {
        self.queue.push_back((due, item));
    }

    /// The next item due at `now` (s), if any.
    pub fn pop_due(&mut self, now: f64) -> Option<T> {
        if self.queue.front().is_some_and(|(t, _)| *t <= now) {
            self.queue.pop_front().map(|(_, x)| x)
        } else {
            None
        }
    }

    /// When the next item is due (s), if any waits.
    pub fn next_due(&self) -> Option<f64> {
        self.queue.front().map(|(t, _)| *t)
    }

    /// Items waiting.
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    /// Whether nothing waits.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::RobotDynamics;
    use crate::world::SimRobot;
    use sslplan_world::BallModel;

    fn world_with(p: DVec2) -> World {
        let mut w = World::new(
            Field::DIVISION_A,
            RobotDynamics::default(),
            BallModel::default(),
        );
        w.add_robot(SimRobot::new(Team::Blue, 3, p, 0.5));
        w.set_ball(DVec2::new(-3.0, 1.0), DVec2::ZERO);
        w
    }

    #[test]
    fn ideal_vision_is_the_truth() {
        let w = world_with(DVec2::new(1.0, 2.0));
        let mut v = Vision::new(Realism::IDEAL, 1);
        let mut out = Vec::new();
        v.capture(&w, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].robots[0].pos, DVec2::new(1.0, 2.0));
        assert_eq!(out[0].robots[0].orientation, 0.5);
        assert_eq!(out[0].balls, vec![DVec2::new(-3.0, 1.0)]);
    }

    #[test]
    fn the_seam_sees_a_robot_twice_shifted_towards_each_camera() {
        let w = world_with(DVec2::new(0.3, 0.0));
        let mut v = Vision::new(
            Realism {
                cameras: 2,
                camera_overlap_m: 1.0,
                camera_offset_m: 0.02,
                ..Realism::IDEAL
            },
            1,
        );
        let mut out = Vec::new();
        v.capture(&w, &mut out);
        // Camera 0 hangs over x = -3.15 (the left half of the 12.6 m boundary), camera 1
        // over x = +3.15; both on y = 0: the shifts are along x.
        let seen: Vec<DVec2> = out
            .iter()
            .flat_map(|f| f.robots.iter().map(|r| r.pos))
            .collect();
        assert_eq!(seen.len(), 2);
        assert!(
            (seen[0] - DVec2::new(0.28, 0.0)).length() < 1e-12,
            "{seen:?}"
        );
        assert!(
            (seen[1] - DVec2::new(0.32, 0.0)).length() < 1e-12,
            "{seen:?}"
        );
        // Outside the overlap: one camera only.
        let w = world_with(DVec2::new(0.6, 0.0));
        v.capture(&w, &mut out);
        assert_eq!(out.iter().map(|f| f.robots.len()).sum::<usize>(), 1);
    }

    #[test]
    fn noise_has_the_profile_sigma_and_balls_go_missing() {
        let w = world_with(DVec2::new(1.0, 2.0));
        let mut v = Vision::new(Realism::REALISTIC, 7);
        let mut out = Vec::new();
        let (mut sum2, mut n, mut balls) = (0.0, 0, 0);
        for _ in 0..4000 {
            v.capture(&w, &mut out);
            for f in &out {
                balls += f.balls.len();
                for r in &f.robots {
                    sum2 += (r.pos.x - 1.0).powi(2);
                    n += 1;
                }
            }
        }
        let sigma = (sum2 / n as f64).sqrt();
        assert!((sigma - 0.0014).abs() < 0.0001, "{sigma}");
        // The ball is in one camera's area; 5 % of 4000 frames missing: 3800 +- 14.
        assert!((balls as f64 - 3800.0).abs() < 70.0, "{balls}");
    }

    #[test]
    fn delay_line_delivers_in_order_when_due() {
        let mut d = DelayLine::default();
        d.push(0.04, 1);
        d.push(0.05, 2);
        assert_eq!(d.pop_due(0.039), None);
        assert_eq!(d.pop_due(0.045), Some(1));
        assert_eq!(d.pop_due(0.045), None);
        assert_eq!(d.len(), 1);
        assert_eq!(d.pop_due(1.0), Some(2));
        assert!(d.is_empty());
    }
}
