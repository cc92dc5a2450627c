//! The loop's frames for a viewer (the field view in the browser, `sslplan run --view`):
//! after a cycle's commands are sent, the loop copies what it saw and decided into a
//! recycled [`CycleFrame`] and hands it to the viewer's thread through a bounded channel.
//! A full channel drops the frame: the loop never waits for the viewer, and once the few
//! buffers exist it allocates nothing for it.
//!
//! ```
//! use sslplan_ssl::live::tap::{tap, Offer};
//! let (mut tap, feed) = tap(2, 0.0);
//! assert_eq!(tap.offer(0.0, |f| f.t = 0.0), Offer::Sent);
//! let f = feed.recv().unwrap();
//! assert_eq!(f.t, 0.0);
//! feed.recycle(f); // back to the loop for reuse
//! ```

use crate::filter::TrackedRobot;
use glam::DVec2;
use sslplan_planner::{ObstacleKind, Safety, Shape, TeamPlanner};
use sslplan_trajectory::Composed2d;
use sslplan_world::{Field, RobotId, Team};
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};

/// One robot's plan of a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CyclePlan {
    /// The robot.
    pub id: RobotId,
    /// The destination used (m).
    pub dest: DVec2,
    /// The chosen trajectory's intermediate destination (m); `None` for the direct one.
    pub idest: Option<DVec2>,
    /// The chosen trajectory (time 0 = the cycle).
    pub trajectory: Composed2d,
    /// The planner's safety verdict.
    pub safety: Safety,
    /// Planning time of the call (ms, monotonic clock).
    pub ms: f64,
}

/// What one cycle saw and decided. The vectors keep their capacity when the frame is
/// recycled.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleFrame {
    /// Time of the cycle (s since the start of the run).
    pub t: f64,
    /// Our team.
    pub team: Team,
    /// The field.
    pub field: Field,
    /// The filtered world's robots.
    pub robots: Vec<TrackedRobot>,
    /// The filtered ball (m).
    pub ball: Option<DVec2>,
    /// Our robots' plans (only those that planned successfully).
    pub plans: Vec<CyclePlan>,
    /// Our team's obstacles of the cycle's planning call at its time: what
    /// `sslplan_planner::team::build_obstacles` built, as shapes.
    pub obstacles: Vec<(ObstacleKind, Shape)>,
}

impl CycleFrame {
    /// An empty frame with room for a full field of robots.
    pub fn new() -> Self {
        CycleFrame {
            t: 0.0,
            team: Team::Blue,
            field: Field::DIVISION_A,
            robots: Vec::with_capacity(32),
            ball: None,
            plans: Vec::with_capacity(16),
            obstacles: Vec::with_capacity(48),
        }
    }

    /// Fills the frame (capacity kept) from the filtered world and the team planner's last
    /// call; `stopped`: this cycle did not plan (HALT, vision lost), so no plans and no
    /// obstacles.
    pub fn fill(
        &mut self,
        (t, team, field): (f64, Team, Field),
        robots: &[TrackedRobot],
        ball: Option<DVec2>,
        planner: &TeamPlanner,
        stopped: bool,
    ) {
        self.t = t;
        self.team = team;
        self.field = field;
        self.robots.clear();
        self.robots.extend_from_slice(robots);
        self.ball = ball;
        self.plans.clear();
        self.obstacles.clear();
        if stopped {
            return;
        }
        self.plans.extend(planner.plans().iter().filter_map(|p| {
            let r = p.result.as_ref().ok()?;
            Some(CyclePlan {
                id: p.id,
                dest: r.dest,
                idest: r.intermediate_destination,
                trajectory: r.trajectory,
                safety: r.safety,
                ms: p.clock_ms,
            })
        }));
        self.obstacles.extend(
            planner
                .obstacles()
                .entries()
                .iter()
                .map(|e| (e.as_obstacle().kind(), e.shape_at(0.0))),
        );
    }
}

impl Default for CycleFrame {
    fn default() -> Self {
        Self::new()
    }
}

/// What became of an offered frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Offer {
    /// Handed to the viewer.
    Sent,
    /// Too soon after the last one sent (the tap's rate limit); not built.
    Skipped,
    /// The viewer is behind (or gone): dropped.
    Dropped,
}

/// The loop's end: offers a frame per cycle, never waits.
#[derive(Debug)]
pub struct FrameTap {
    frames: SyncSender<CycleFrame>,
    spare: Receiver<CycleFrame>,
    pool: Vec<CycleFrame>,
    made: usize,
    max_buffers: usize,
    min_interval: f64,
    last_sent: f64,
    sent: u64,
    dropped: u64,
}

/// The viewer's end: receives frames and gives them back for reuse.
#[derive(Debug)]
pub struct FrameFeed {
    frames: Receiver<CycleFrame>,
    spare: SyncSender<CycleFrame>,
}

/// A tap whose channel holds `capacity` frames (at least 1) and that sends at most one
/// frame every `min_interval` s (0: every cycle), and its feed. At most `capacity + 1`
/// frames are ever made: `capacity` away (in the channel or at the viewer), one being
/// filled.
pub fn tap(capacity: usize, min_interval: f64) -> (FrameTap, FrameFeed) {
    let capacity = capacity.max(1);
    let max_buffers = capacity + 1;
    let (tx, rx) = mpsc::sync_channel(capacity);
    let (spare_tx, spare_rx) = mpsc::sync_channel(max_buffers);
    let min_interval = if min_interval.is_finite() {
        min_interval.max(0.0)
    } else {
        0.0
    };
    let tap = FrameTap {
        frames: tx,
        spare: spare_rx,
        pool: Vec::with_capacity(max_buffers),
        made: 0,
        max_buffers,
        min_interval,
        last_sent: f64::NEG_INFINITY,
        sent: 0,
        dropped: 0,
    };
    (
        tap,
        FrameFeed {
            frames: rx,
            spare: spare_tx,
        },
    )
}

impl FrameTap {
    /// Offers the frame of the cycle at `t` (s): when one is due, `fill` writes it into a
    /// recycled buffer, which goes to the viewer unless `capacity` frames are still away
    /// (in the channel or at the viewer): then it is dropped without being built. Never
    /// blocks.
    pub fn offer(&mut self, t: f64, fill: impl FnOnce(&mut CycleFrame)) -> Offer {
        if t < self.last_sent + self.min_interval {
            return Offer::Skipped;
        }
        while let Ok(f) = self.spare.try_recv() {
            self.pool.push(f);
        }
        if self.made - self.pool.len() >= self.max_buffers - 1 {
            self.dropped += 1;
            return Offer::Dropped;
        }
        let mut frame = match self.pool.pop() {
            Some(f) => f,
            None if self.made < self.max_buffers => {
                self.made += 1;
                CycleFrame::new()
            }
            None => {
                self.dropped += 1;
                return Offer::Dropped;
            }
        };
        fill(&mut frame);
        match self.frames.try_send(frame) {
            Ok(()) => {
                self.sent += 1;
                self.last_sent = t;
                Offer::Sent
            }
            Err(TrySendError::Full(f) | TrySendError::Disconnected(f)) => {
                self.pool.push(f);
                self.dropped += 1;
                Offer::Dropped
            }
        }
    }

    /// Frames handed to the viewer so far.
    pub fn sent(&self) -> u64 {
        self.sent
    }

    /// Frames dropped so far because the viewer was behind or gone.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Frame buffers made so far (at most the channel's capacity plus 1).
    pub fn buffers_made(&self) -> usize {
        self.made
    }
}

impl FrameFeed {
    /// The next frame; waits for it. `None` once the tap is gone and the channel empty.
    pub fn recv(&self) -> Option<CycleFrame> {
        self.frames.recv().ok()
    }

    /// The next frame if one is waiting.
    pub fn try_recv(&self) -> Option<CycleFrame> {
        self.frames.try_recv().ok()
    }

    /// Gives a frame back to the loop for reuse.
    pub fn recycle(&self, frame: CycleFrame) {
        // The pool is as large as the number of frames ever made, so it never is full;
        // a gone loop needs no frames.
        let _ = self.spare.try_send(frame);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With nobody reading, the tap takes `capacity` frames and drops the others at once,
    /// without building them; the loop never waits.
    #[test]
    fn a_full_channel_drops_instead_of_waiting() {
        let (mut tap, feed) = tap(3, 0.0);
        let mut built = 0;
        let offers: Vec<Offer> = (0..10)
            .map(|k| {
                tap.offer(f64::from(k) * 0.01, |f| {
                    built += 1;
                    f.t = f64::from(k);
                })
            })
            .collect();
        let sent = offers.iter().filter(|&&o| o == Offer::Sent).count();
        assert_eq!(sent, 3);
        assert_eq!(tap.dropped(), 7);
        assert!(offers[3..].iter().all(|&o| o == Offer::Dropped));
        assert_eq!(tap.buffers_made(), 3);
        assert_eq!(built, 3, "dropped frames are not built");
        // The viewer gets the first three, in order.
        let ts: Vec<f64> = (0..3).map(|_| feed.recv().unwrap().t).collect();
        assert_eq!(ts, vec![0.0, 1.0, 2.0]);
        drop(feed);
        assert_eq!(
            tap.offer(1.0, |_| {}),
            Offer::Dropped,
            "a gone viewer drops"
        );
    }

    /// A viewer that keeps up gets every frame, and the frames are the same few buffers.
    #[test]
    fn recycled_buffers_are_reused() {
        let (mut tap, feed) = tap(2, 0.0);
        for k in 0..100 {
            let t = f64::from(k) * 0.01;
            assert_eq!(tap.offer(t, |f| f.t = t), Offer::Sent);
            let f = feed.recv().unwrap();
            assert_eq!(f.t, t);
            feed.recycle(f);
        }
        assert_eq!(tap.sent(), 100);
        assert_eq!(tap.buffers_made(), 1);
    }

    /// At most one frame per `min_interval`; skipped ones are neither built nor dropped.
    #[test]
    fn the_rate_limit_skips_without_building() {
        let (mut tap, feed) = tap(8, 1.0 / 60.0);
        let mut built = 0;
        for k in 0..100 {
            let t = f64::from(k) * 0.01; // a 100 Hz loop for 1 s
            if let Offer::Sent = tap.offer(t, |_| built += 1) {
                feed.recycle(feed.recv().unwrap());
            }
        }
        // Every second cycle: 10 ms < 1/60 s <= 20 ms.
        assert_eq!(tap.sent(), 50);
        assert_eq!(built, 50);
        assert_eq!(tap.dropped(), 0);
    }
}
