//! Camera clocks: maps each camera's capture times onto the local clock, checks them for
//! plausibility and follows a camera whose clock jumps (a simulator restart, a vision PC
//! whose time was set) without disturbing the tracks.
//!
//! The offset `t_capture - t_arrival` of a frame is its camera's clock minus the local clock
//! minus the transport delay. Its largest value belongs to the least delayed frame; the
//! estimate follows that maximum and otherwise decays slowly ([`DRIFT_RATE`]), so clock drift
//! is followed. A frame's local capture time is `t_capture - offset`: never later than its
//! arrival, and in step with the camera's own capture times.
//!
//! A frame whose offset is more than [`PLAUSIBLE`] below its clock's (older than any plausible
//! delay) or more than [`AHEAD`] above it (newer than the least delayed frame so far) is
//! implausible and not used; when [`REBASE_AFTER`] consecutive frames of that camera agree on a
//! new offset, the camera's clock has jumped and it moves to the new clock. So one frame
//! stamped in the future cannot make every later frame look old.
//!
//! Cameras whose clocks agree share one offset (one source clock), so frames of one capture
//! time map to one local time whatever their transport delays. At most [`MAX_CAMERAS`]
//! cameras are remembered; a new one replaces the longest unseen.
//!
//! ```
//! use sslplan_ssl::vclock::CameraClocks;
//! let mut c = CameraClocks::default();
//! // Camera 0 on a clock 1000 s ahead of ours; its first frame arrives at 0.002 s (local).
//! let t0 = c.map(0, 1000.0, 0.002).unwrap();
//! assert!((t0 - 0.002).abs() < 1e-9);
//! // A frame stamped 1e15 is refused ...
//! assert_eq!(c.map(0, 1e15, 0.012), None);
//! // ... and the next frame maps 20 ms after the first, as its camera says.
//! let t = c.map(0, 1000.02, 0.022).unwrap();
//! assert!((t - t0 - 0.02).abs() < 1e-9);
//! ```

/// Largest plausible extra delay of a frame: its offset below its clock's (s).
pub const PLAUSIBLE: f64 = 0.5;
/// Largest plausible delay improvement of a frame: its offset above its clock's (s).
pub const AHEAD: f64 = 0.01;
/// Consecutive frames agreeing on a new offset (within [`AGREE`]) that re-base a camera.
pub const REBASE_AFTER: u32 = 5;
/// Agreement of the frames that re-base a camera (s).
pub const AGREE: f64 = 0.05;
/// Decay of an offset estimate towards later arrivals (s per s).
pub const DRIFT_RATE: f64 = 1e-3;
/// Cameras remembered at once.
pub const MAX_CAMERAS: usize = 16;
/// A camera counts as active after this many used frames.
const ACTIVE_AFTER: u32 = 3;

#[derive(Debug, Clone, Copy)]
struct Camera {
    id: u32,
    /// Index of the clock it is on.
    clock: usize,
    last_local: f64,
    frames: u32,
    candidate: Option<(f64, u32)>,
}

/// One source clock: its offset to the local clock (s) and when it was last updated.
#[derive(Debug, Clone, Copy)]
struct Clock {
    offset: f64,
    last_local: f64,
}

/// Counters of the camera clocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ClockStats {
    /// Frames refused for an implausible capture time.
    pub implausible_frames: u64,
    /// Camera clocks re-based after a jump.
    pub clock_jumps: u64,
    /// Cameras forgotten to make room for new ones.
    pub cameras_evicted: u64,
}

/// The clocks of all cameras seen (at most [`MAX_CAMERAS`] cameras, each on one of at most
/// as many source clocks).
#[derive(Debug, Clone, Default)]
pub struct CameraClocks {
    cams: Vec<Camera>,
    clocks: Vec<Clock>,
    stats: ClockStats,
}

impl CameraClocks {
    /// Counters.
    pub fn stats(&self) -> ClockStats {
        self.stats
    }

    /// Cameras remembered.
    pub fn len(&self) -> usize {
        self.cams.len()
    }

    /// Whether no camera was seen.
    pub fn is_empty(&self) -> bool {
        self.cams.is_empty()
    }

    /// Cameras with a used frame within `window` s before `now` (local clock), counting only
    /// cameras that delivered a few frames (a single stray packet does not count).
    pub fn active(&self, now: f64, window: f64) -> usize {
        self.cams
            .iter()
            .filter(|c| c.frames >= ACTIVE_AFTER && now - c.last_local <= window)
            .count()
    }

    /// The local capture time (s) of a frame of `camera` stamped `t_capture` (camera clock, s)
    /// that arrived at `arrival` (local clock, s); `None` when the time is implausible.
    pub fn map(&mut self, camera: u32, t_capture: f64, arrival: f64) -> Option<f64> {
        let sample = t_capture - arrival;
        if !sample.is_finite() {
            self.stats.implausible_frames += 1;
            return None;
        }
        let k = match self.cams.iter().position(|c| c.id == camera) {
            Some(k) => k,
            None => self.insert(camera, sample, arrival),
        };
        let d = sample - self.clocks[self.cams[k].clock].offset;
        if !(-PLAUSIBLE..=AHEAD).contains(&d) {
            let cam = &mut self.cams[k];
            let (offset, n) = match cam.candidate {
                Some((o, n)) if (sample - o).abs() <= AGREE => (o.max(sample), n + 1),
                _ => (sample, 1),
            };
            if n < REBASE_AFTER {
                cam.candidate = Some((offset, n));
                self.stats.implausible_frames += 1;
                return None;
            }
            self.cams[k].clock = self.clock_for(offset, arrival);
            self.stats.clock_jumps += 1;
        }
        let cam = &mut self.cams[k];
        cam.candidate = None;
        cam.last_local = cam.last_local.max(arrival);
        cam.frames = cam.frames.saturating_add(1);
        let clock = &mut self.clocks[cam.clock];
        let decayed = clock.offset - DRIFT_RATE * (arrival - clock.last_local).max(0.0);
        clock.offset = sample.max(decayed);
        clock.last_local = clock.last_local.max(arrival);
        Some(t_capture - clock.offset)
    }

    /// The clock that agrees with `offset`, or a new one (in the slot of a clock no camera
    /// is on any more).
    fn clock_for(&mut self, offset: f64, arrival: f64) -> usize {
        if let Some(k) = self
            .clocks
            .iter()
            .position(|c| (-PLAUSIBLE..=AHEAD).contains(&(offset - c.offset)))
        {
            return k;
        }
        let clock = Clock {
            offset,
            last_local: arrival,
        };
        let free = (0..self.clocks.len()).find(|&k| !self.cams.iter().any(|c| c.clock == k));
        match free {
            Some(k) => {
                self.clocks[k] = clock;
                k
            }
            None => {
                self.clocks.push(clock);
                self.clocks.len() - 1
            }
        }
    }

    fn insert(&mut self, id: u32, sample: f64, arrival: f64) -> usize {
        let k = if self.cams.len() < MAX_CAMERAS {
            self.cams.push(Camera {
                id,
                clock: usize::MAX,
                last_local: arrival,
                frames: 0,
                candidate: None,
            });
            self.cams.len() - 1
        } else {
            let k = (0..self.cams.len())
                .min_by(|&a, &b| self.cams[a].last_local.total_cmp(&self.cams[b].last_local))
                .unwrap_or(0);
            self.stats.cameras_evicted += 1;
            k
        };
        // Detached while its clock is chosen, so that the slot of its old clock can be reused.
        self.cams[k] = Camera {
            id,
            clock: usize::MAX,
            last_local: arrival,
            frames: 0,
            candidate: None,
        };
        self.cams[k].clock = self.clock_for(sample, arrival);
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restart_is_followed_after_a_few_frames() {
        let mut c = CameraClocks::default();
        // 100 Hz, camera clock = local + 500 s, 3 ms delay: mapped in step with the camera.
        for k in 0..100 {
            let local = k as f64 * 0.01;
            let t = c.map(0, local - 0.003 + 500.0, local).unwrap();
            assert!((t - local).abs() < 1e-9);
        }
        // The source restarts at 0: REBASE_AFTER - 1 frames refused, then followed.
        let mut used = Vec::new();
        for k in 100..120 {
            let local = k as f64 * 0.01;
            let t_cam = (k - 100) as f64 * 0.01;
            used.push(c.map(0, t_cam, local));
        }
        let refused = used.iter().take_while(|u| u.is_none()).count();
        assert_eq!(refused as u32, REBASE_AFTER - 1);
        assert!(used[refused..].iter().all(Option::is_some));
        // Mapped times stay on the local clock.
        let last = used.last().unwrap().unwrap();
        assert!((last - 1.19).abs() < 0.01, "{last}");
        assert_eq!(c.stats().clock_jumps, 1);
    }

    #[test]
    fn one_frame_from_the_future_does_not_age_the_others() {
        let mut c = CameraClocks::default();
        for k in 0..10 {
            c.map(0, 100.0 + k as f64 * 0.01, k as f64 * 0.01);
        }
        // 0.4 s ahead: refused, and the next frame maps to its arrival as before.
        assert_eq!(c.map(0, 100.5, 0.1), None);
        let t = c.map(0, 100.11, 0.11).unwrap();
        assert!((t - 0.11).abs() < 1e-6, "{t}");
        // A frame 5 ms less delayed than any before is used and lowers the delay estimate.
        let t = c.map(0, 100.125, 0.12).unwrap();
        assert!((t - 0.12).abs() < 1e-9, "{t}");
    }

    #[test]
    fn camera_ids_are_bounded() {
        let mut c = CameraClocks::default();
        for id in 0..1000u32 {
            c.map(id, 10.0, f64::from(id) * 0.001);
        }
        assert_eq!(c.len(), MAX_CAMERAS);
        assert_eq!(c.stats().cameras_evicted, 1000 - MAX_CAMERAS as u64);
        // A stray packet does not make a camera active.
        assert_eq!(c.active(1.0, 0.5), 0);
    }

    #[test]
    fn non_finite_and_missing_times() {
        let mut c = CameraClocks::default();
        assert_eq!(c.map(0, f64::NAN, 0.0), None);
        assert!(c.map(0, 1.7e9, 0.0).is_some());
        // A frame without t_capture (0) on a Unix-time camera is refused.
        assert_eq!(c.map(0, 0.0, 0.01), None);
        assert!(c.map(0, 1.7e9 + 0.02, 0.02).is_some());
    }
}
