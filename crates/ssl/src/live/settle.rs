//! How each of our robots ended a run (issue 17): where the filter put it last, how far that
//! is from its target, and how much it moved over the last [`SETTLE_WINDOW`] s, from the
//! filter's estimate and from the raw detections. The definitions are the README's
//! ("Settling: the per-robot summary").
//!
//! Spread is the RMS distance of a window's positions from their mean. The filter's spread
//! takes one position per cycle. The detections' spread is taken per camera and the largest
//! is reported: a camera's constant offset (the seam of issue 17) is not movement, so the
//! cameras are not mixed.
//!
//! Memory is bounded: every series keeps at most [`MAX_SAMPLES`] positions, enough for the
//! window at 200 frames or cycles a second.

use crate::control::Target;
use glam::DVec2;
use sslplan_world::RobotId;
use std::collections::{BTreeMap, VecDeque};

/// Seconds before the end of a run over which the spread is taken.
pub const SETTLE_WINDOW: f64 = 5.0;
/// Positions kept per series (one robot's filtered positions, or its detections by one camera).
pub const MAX_SAMPLES: usize = 1024;
/// Cameras kept per robot.
pub const MAX_CAMERAS: usize = 8;

/// How one of our robots ended a run (`run --json`: `per_robot`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RobotEnd {
    /// Robot id.
    pub id: RobotId,
    /// Its target (m).
    pub target: [f64; 2],
    /// The filter's position at the last cycle that saw it (m), `null` if never seen.
    pub final_pos: Option<[f64; 2]>,
    /// Distance of `final_pos` from the target (m).
    pub error_m: Option<f64>,
    /// RMS distance of the filter's positions over the last 5 s of cycles from their mean (m).
    pub spread_filtered_m: Option<f64>,
    /// The same for the raw detections, per camera; the largest over the cameras (m).
    pub spread_detections_m: Option<f64>,
    /// Filter positions in the window.
    pub filtered_samples: usize,
    /// Detections in the window (all cameras).
    pub detection_samples: usize,
    /// Cameras that saw the robot in the window.
    pub cameras: usize,
}

/// A bounded series of timed positions.
#[derive(Debug, Clone, Default)]
struct Series(VecDeque<(f64, DVec2)>);

impl Series {
    fn push(&mut self, t: f64, p: DVec2) {
        if self.0.len() == MAX_SAMPLES {
            self.0.pop_front();
        }
        self.0.push_back((t, p));
    }

    /// RMS spread and count of the positions at or after `from` (s).
    fn spread(&self, from: f64) -> (Option<f64>, usize) {
        let window = || self.0.iter().filter(|(t, _)| *t >= from).map(|&(_, p)| p);
        let n = window().count();
        if n == 0 {
            return (None, 0);
        }
        let mean = window().sum::<DVec2>() / n as f64;
        let ms = window().map(|p| (p - mean).length_squared()).sum::<f64>() / n as f64;
        (Some(ms.sqrt()), n)
    }

    fn last(&self) -> Option<DVec2> {
        self.0.back().map(|&(_, p)| p)
    }
}

/// When a series last got a position (s; minus infinity when empty).
fn last_time(s: &Series) -> f64 {
    s.0.back().map_or(f64::NEG_INFINITY, |&(t, _)| t)
}

/// The positions of our robots over the end of a run.
#[derive(Debug, Clone, Default)]
pub struct SettleWatch {
    filtered: BTreeMap<RobotId, Series>,
    detections: BTreeMap<(RobotId, u32), Series>,
}

impl SettleWatch {
    /// The filter's position `p` of robot `id` at cycle time `t` (s).
    pub fn filtered(&mut self, id: RobotId, t: f64, p: DVec2) {
        self.filtered.entry(id).or_default().push(t, p);
    }

    /// A raw detection `p` of robot `id` by `camera`, arrived at `t` (s). At most
    /// [`MAX_CAMERAS`] cameras are kept per robot: a new one beyond them replaces the one
    /// seen longest ago (camera ids come off the wire).
    pub fn detection(&mut self, id: RobotId, camera: u32, t: f64, p: DVec2) {
        if !self.detections.contains_key(&(id, camera)) {
            let of_robot = || self.detections.range((id, 0)..=(id, u32::MAX));
            if of_robot().count() >= MAX_CAMERAS {
                let stalest = of_robot()
                    .min_by(|a, b| last_time(a.1).total_cmp(&last_time(b.1)))
                    .map(|(&k, _)| k);
                if let Some(k) = stalest {
                    self.detections.remove(&k);
                }
            }
        }
        self.detections.entry((id, camera)).or_default().push(t, p);
    }

    /// How every robot of `targets` ended, judged at `now` (s).
    pub fn ends(&self, targets: &BTreeMap<RobotId, Target>, now: f64) -> Vec<RobotEnd> {
        let from = now - SETTLE_WINDOW;
        targets
            .iter()
            .map(|(&id, target)| {
                let series = self.filtered.get(&id);
                let last = series.and_then(Series::last);
                let (spread_filtered_m, filtered_samples) =
                    series.map_or((None, 0), |s| s.spread(from));
                let (mut spread_det, mut detection_samples, mut cameras) = (None, 0, 0);
                for (_, s) in self.detections.range((id, 0)..=(id, u32::MAX)) {
                    let (sp, n) = s.spread(from);
                    if let Some(sp) = sp {
                        spread_det = Some(spread_det.map_or(sp, |d: f64| d.max(sp)));
                        detection_samples += n;
                        cameras += 1;
                    }
                }
                RobotEnd {
                    id,
                    target: [target.x, target.y],
                    final_pos: last.map(|p| [p.x, p.y]),
                    error_m: last.map(|p| (p - target.pos()).length()),
                    spread_filtered_m,
                    spread_detections_m: spread_det,
                    filtered_samples,
                    detection_samples,
                    cameras,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn target(x: f64, y: f64) -> Target {
        Target {
            x,
            y,
            orientation: 0.0,
        }
    }

    #[test]
    fn spread_is_the_rms_distance_from_the_mean_over_the_window() {
        let mut w = SettleWatch::default();
        // Before the window: far away, must not count.
        w.filtered(3, 0.0, DVec2::new(5.0, 5.0));
        // In the window: alternating +-0.01 m in x around (1, 0).
        for k in 0..100 {
            let t = 5.5 + k as f64 * 0.01;
            let dx = if k % 2 == 0 { 0.01 } else { -0.01 };
            w.filtered(3, t, DVec2::new(1.0 + dx, 0.0));
        }
        let targets = BTreeMap::from([(3, target(1.0, 0.03))]);
        let e = w.ends(&targets, 10.0)[0];
        assert_eq!(e.filtered_samples, 100);
        assert!((e.spread_filtered_m.unwrap() - 0.01).abs() < 1e-12, "{e:?}");
        // The last sample is k = 99: x = 0.99.
        assert_eq!(e.final_pos, Some([0.99, 0.0]));
        assert!((e.error_m.unwrap() - (0.01f64.powi(2) + 0.03f64.powi(2)).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_constant_camera_offset_is_not_spread() {
        let mut w = SettleWatch::default();
        for k in 0..300 {
            let t = 5.0 + k as f64 / 60.0;
            // Two cameras see the robot 4 cm apart, each without noise.
            w.detection(1, 0, t, DVec2::new(0.02, 0.0));
            w.detection(1, 1, t, DVec2::new(-0.02, 0.0));
            // Another robot's camera moves: must not mix in.
            w.detection(2, 0, t, DVec2::new(k as f64, 0.0));
        }
        let targets = BTreeMap::from([(1, target(0.0, 0.0))]);
        let e = w.ends(&targets, 10.0)[0];
        assert_eq!(e.cameras, 2);
        assert_eq!(e.detection_samples, 600);
        assert!(e.spread_detections_m.unwrap() < 1e-12, "{e:?}");
        // Never seen by the filter.
        assert_eq!(
            (e.final_pos, e.error_m, e.spread_filtered_m),
            (None, None, None)
        );
    }

    #[test]
    fn series_are_bounded() {
        let mut w = SettleWatch::default();
        for k in 0..10 * MAX_SAMPLES {
            w.filtered(0, 9.0 + k as f64 * 1e-6, DVec2::ZERO);
        }
        let e = w.ends(&BTreeMap::from([(0, target(0.0, 0.0))]), 10.0)[0];
        assert_eq!(e.filtered_samples, MAX_SAMPLES);
    }

    #[test]
    fn cameras_per_robot_are_bounded_and_the_stalest_goes() {
        let mut w = SettleWatch::default();
        // Camera 0 sees the robot all along; 1000 bogus camera ids come once each.
        for k in 0..1000u32 {
            let t = 6.0 + f64::from(k) * 1e-3;
            w.detection(4, 0, t, DVec2::ZERO);
            w.detection(4, 100 + k, t, DVec2::new(f64::from(k), 0.0));
        }
        assert_eq!(w.detections.len(), MAX_CAMERAS);
        assert!(w.detections.contains_key(&(4, 0)));
        // The bogus ones kept are the newest: 1000 - 7 .. 1000.
        let kept: Vec<u32> = w
            .detections
            .keys()
            .map(|&(_, c)| c)
            .filter(|&c| c != 0)
            .collect();
        assert_eq!(kept, (993..1000).map(|k| 100 + k).collect::<Vec<_>>());
        let e = w.ends(&BTreeMap::from([(4, target(0.0, 0.0))]), 10.0)[0];
        assert_eq!(e.cameras, MAX_CAMERAS);
    }
}
