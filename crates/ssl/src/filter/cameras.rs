//! Per-camera bias, estimated online where cameras overlap.
//!
//! Cameras calibrated separately disagree by a few centimetres about where an object is.
//! Merging such detections unchanged makes a robot seen by two cameras jump between their
//! readings from frame to frame. Each camera's bias is estimated relative to a reference
//! camera (the first camera seen, bias 0): whenever one object is detected by camera `c`
//! and, within [`PAIR_WINDOW`], by a camera `k` whose bias is known, the sample
//! `z_c - (z_k + v (t_c - t_k) - b_k)` (the track's velocity `v` bridging the capture
//! times) goes into a running mean of `b_c`, which turns into an exponential average after
//! `window` samples so that the bias follows a slow change (a camera recalibrated during a
//! match). A camera's detections are corrected by its bias once `MIN_SAMPLES` samples are
//! in; before that they only feed the estimate while a camera of known bias sees the same
//! object, and are used as they are where no such camera does.
//!
//! Limits: only a constant offset per camera is modelled (no rotation, scale or height
//! dependent error across the overlap); a camera that never shares an object with a camera
//! of known bias keeps bias 0; the reference camera's own absolute error is unobservable
//! from vision, so the whole estimate (and robots driven to targets) sits off the truth by
//! that error, about 2 cm for cameras shifted 2 cm each.

use glam::DVec2;

/// Cameras with an id below this get a bias; others are used uncorrected.
pub const MAX_CAMERAS: usize = 8;

/// Two detections of one object are compared when their capture times differ by at most
/// this (s): a camera frame at 60 Hz or faster.
pub const PAIR_WINDOW: f64 = 0.02;

/// A bias is applied once this many samples are in.
pub const MIN_SAMPLES: u32 = 1;

/// Samples further than this (m) from the bias so far (0 at first) are rejected: a wrong
/// association, the velocity bridging a hard acceleration, or a camera off by more than a
/// calibration error.
pub const SAMPLE_GATE: f64 = 0.1;

/// The last raw detection of one object per camera: (position m, capture time s).
pub type LastSeen = [Option<(DVec2, f64)>; MAX_CAMERAS];

/// The bias estimate of every camera.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CameraBiases {
    reference: Option<u32>,
    bias: [DVec2; MAX_CAMERAS],
    samples: [u32; MAX_CAMERAS],
}

impl CameraBiases {
    /// The reference camera (bias 0 by definition), once a camera has been seen.
    pub fn reference(&self) -> Option<u32> {
        self.reference
    }

    /// The bias (m) of `camera` relative to the reference, if known: what is subtracted from
    /// its detections.
    pub fn bias(&self, camera: u32) -> Option<DVec2> {
        let c = camera as usize;
        if self.reference == Some(camera) {
            Some(DVec2::ZERO)
        } else if c < MAX_CAMERAS && self.samples[c] >= MIN_SAMPLES {
            Some(self.bias[c])
        } else {
            None
        }
    }

    /// Whether a detection of `camera` at `t` (s) should wait: its bias is not known yet and
    /// the object was seen by a camera of known bias within [`PAIR_WINDOW`] (so the track
    /// keeps to that camera until the bias is learned instead of jumping to this reading).
    pub fn defer(&self, camera: u32, t: f64, seen: &LastSeen) -> bool {
        self.bias(camera).is_none()
            && (camera as usize) < MAX_CAMERAS
            && seen.iter().enumerate().any(|(k, last)| {
                k != camera as usize
                    && self.bias(k as u32).is_some()
                    && last.is_some_and(|(_, tk)| (t - tk).abs() <= PAIR_WINDOW)
            })
    }

    /// The detection `z` (m) of `camera` corrected by its bias (unchanged if unknown).
    pub fn correct(&self, camera: u32, z: DVec2) -> DVec2 {
        z - self.bias(camera).unwrap_or(DVec2::ZERO)
    }

    /// Learns from the detection `z` (m) of `camera` at `t` (s) of an object whose other
    /// cameras' last detections are `seen` and whose velocity is `vel` (m/s); `window` is the
    /// averaging window in samples (0: never learn). The first camera ever seen becomes the
    /// reference.
    pub fn learn(
        &mut self,
        camera: u32,
        z: DVec2,
        t: f64,
        vel: DVec2,
        seen: &LastSeen,
        window: u32,
    ) {
        let c = camera as usize;
        if window == 0 || c >= MAX_CAMERAS {
            return;
        }
        let reference = *self.reference.get_or_insert(camera);
        if reference == camera {
            return;
        }
        for (k, last) in seen.iter().enumerate() {
            let Some((zk, tk)) = *last else { continue };
            let Some(bk) = self.bias(k as u32).filter(|_| k != c) else {
                continue;
            };
            let dt = t - tk;
            // Also skips a NaN time difference.
            let paired = dt.abs() <= PAIR_WINDOW;
            if !paired {
                continue;
            }
            // The other camera's reading brought to t and into the reference's frame.
            let sample = z - (zk + vel * dt - bk);
            let n = self.samples[c];
            if !sample.is_finite() || (sample - self.bias[c]).length() > SAMPLE_GATE {
                continue;
            }
            let weight = 1.0 / f64::from(n.saturating_add(1).min(window));
            self.bias[c] += weight * (sample - self.bias[c]);
            self.samples[c] = n.saturating_add(1);
            return;
        }
    }
}

/// Records the raw detection `z` (m) of `camera` at `t` (s) in `seen`.
pub fn record(seen: &mut LastSeen, camera: u32, z: DVec2, t: f64) {
    if let Some(slot) = seen.get_mut(camera as usize) {
        if slot.is_none_or(|(_, t0)| t >= t0) {
            *slot = Some((z, t));
        }
    }
}
