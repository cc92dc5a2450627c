//! Closed loop on the seam of two overlapping cameras that disagree (issue 17): the peer
//! simulator moves the robots, a small test helper ([`TwoCameras`]) films them as two
//! cameras with a 1 m overlap would, each camera's detections shifted by `offset` towards
//! that camera, 1.3 mm noise, 66.7 Hz, 35 ms vision delay; commands reach the simulator one
//! 10 ms frame late and 3% of them are dropped. Judged from vision (the filtered world) and
//! on the simulator's true state: the position spread over the last 5 s, how far each robot
//! moves from where it stopped, and the final error to its target.

use super::*;
use crate::filter::{FilterParams, VisionFilter};
use crate::peer_sim::{PeerSim, PeerSimConfig};
use crate::wire::{DetectionFrame, RobotDetection};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan_world::Division;
use std::collections::VecDeque;

/// When the two cameras capture.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Camera 1 half a frame after camera 0.
    Alternating,
    /// Both at the same time (one frame each).
    Duplicate,
}

/// Two cameras split at x = 0 with `overlap` (m): camera 0 sees x <= overlap / 2, camera 1
/// x >= -overlap / 2; camera 0's detections are shifted by -offset along x, camera 1's by
/// +offset (each towards itself).
struct TwoCameras {
    overlap: f64,
    offset: f64,
    noise: f64,
    period: f64,
    delay: f64,
    next: [f64; 2],
    frame_number: u32,
    /// Frames in flight: (arrival time, frame).
    in_flight: VecDeque<(f64, DetectionFrame)>,
    rng: ChaCha8Rng,
}

impl TwoCameras {
    fn new(offset: f64, phase: Phase, seed: u64) -> Self {
        let period = 1.0 / 66.7;
        let shift = if phase == Phase::Alternating {
            period / 2.0
        } else {
            0.0
        };
        TwoCameras {
            overlap: 1.0,
            offset,
            noise: 0.0013,
            period,
            delay: 0.035,
            next: [0.0, shift],
            frame_number: 0,
            in_flight: VecDeque::new(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    fn gauss(&mut self) -> f64 {
        sslplan_world::noise::standard_normal(&mut self.rng)
    }

    /// Captures the frames due at the simulator's time.
    fn capture(&mut self, sim: &PeerSim) {
        for cam in 0..2u32 {
            if sim.time + 1e-9 < self.next[cam as usize] {
                continue;
            }
            self.next[cam as usize] += self.period;
            self.frame_number += 1;
            let (side, half) = (if cam == 0 { -1.0 } else { 1.0 }, self.overlap / 2.0);
            let mut frame = DetectionFrame {
                camera_id: cam,
                frame_number: self.frame_number,
                t_capture: sim.time,
                t_sent: sim.time,
                balls: Vec::new(),
                robots: Vec::new(),
            };
            for r in sim.robots.iter().filter(|r| r.present) {
                if side * r.pos.x < -half {
                    continue;
                }
                let noise = self.noise * DVec2::new(self.gauss(), self.gauss());
                let angle_noise = 0.01 * self.gauss();
                frame.robots.push(RobotDetection {
                    team: r.team,
                    id: r.id,
                    pos: r.pos + DVec2::new(side * self.offset, 0.0) + noise,
                    orientation: Some(wrap_angle(r.orientation + angle_noise)),
                    confidence: 0.9,
                });
            }
            self.in_flight.push_back((sim.time + self.delay, frame));
        }
    }

    /// Hands the frames that have arrived by `now` to the filter.
    fn deliver(&mut self, now: f64, filter: &mut VisionFilter) {
        while self
            .in_flight
            .front()
            .is_some_and(|(t, _)| *t <= now + 1e-9)
        {
            let (_, f) = self.in_flight.pop_front().unwrap();
            filter.add_frame(&f);
        }
    }
}

/// What one robot did over the last 5 s of a run.
#[derive(Debug, Clone, Copy)]
struct Settle {
    id: RobotId,
    /// RMS distance of the filtered position from its mean (m).
    spread_vision: f64,
    /// The same on the true position (m).
    spread_truth: f64,
    /// Largest distance of the true position from where it was 5 s before the end (m).
    drift_truth: f64,
    /// Final distance of the filtered position from the target (m).
    error_vision: f64,
    /// Final distance of the true position from the target (m).
    error_truth: f64,
}

fn rms_spread(samples: &[DVec2]) -> f64 {
    let n = samples.len().max(1) as f64;
    let mean = samples.iter().copied().sum::<DVec2>() / n;
    (samples
        .iter()
        .map(|p| (*p - mean).length_squared())
        .sum::<f64>()
        / n)
        .sqrt()
}

/// Blue robots from x = -2 m to `targets` (on the seam), for `seconds`, both teams present
/// (yellow stands still on its half); returns one [`Settle`] per target and the crashes.
fn seam_run(
    targets: &BTreeMap<RobotId, Target>,
    offset: f64,
    phase: Phase,
    filter_params: FilterParams,
    control: ControlParams,
    seconds: f64,
) -> (Vec<Settle>, u64) {
    let mut cfg = PeerSimConfig::new(Division::DivisionA);
    cfg.robots_per_team = 6;
    // Truth without noise: the test's own two cameras film it.
    cfg.realism = sslplan_sim::realism::Realism {
        cameras: 4,
        camera_overlap_m: 0.2,
        ..sslplan_sim::realism::Realism::IDEAL
    };
    let mut sim = PeerSim::new(cfg);
    let field = *sim.field();
    let mut cams = TwoCameras::new(offset, phase, 7);
    let mut drop_rng = ChaCha8Rng::seed_from_u64(11);
    let mut ctl = Controller::new(Team::Blue, field, control, targets.clone());
    let mut filter = VisionFilter::new(filter_params);
    let mut world = WorldState::default();
    let mut out = Vec::new();
    let mut queued: Option<Vec<RobotCmd>> = None;
    let steps = (seconds * 100.0).round() as usize;
    let tail = steps.saturating_sub(500);
    let mut vision: BTreeMap<RobotId, Vec<DVec2>> = BTreeMap::new();
    let mut truth: BTreeMap<RobotId, Vec<DVec2>> = BTreeMap::new();
    for step in 0..steps {
        cams.deliver(sim.time, &mut filter);
        filter.world_at(sim.time, &mut world);
        ctl.cycle(
            &world,
            sim.time,
            RefCommand::Play(3),
            Override::None,
            &mut out,
        );
        if let Some(cmds) = queued.take() {
            let kept: Vec<RobotCmd> = cmds
                .into_iter()
                .filter(|_| drop_rng.random::<f64>() >= 0.03)
                .collect();
            sim.apply_commands(Team::Blue, &kept);
        }
        queued = Some(out.clone());
        if step >= tail {
            for &id in targets.keys() {
                if let Some(r) = world.robot(Team::Blue, id) {
                    vision.entry(id).or_default().push(r.pos);
                }
                let r = sim
                    .robots
                    .iter()
                    .find(|r| r.team == Team::Blue && r.id == id);
                truth.entry(id).or_default().push(r.unwrap().pos);
            }
        }
        for _ in 0..5 {
            sim.step(0.002);
            cams.capture(&sim);
        }
    }
    let settle = targets
        .iter()
        .map(|(&id, t)| {
            let v = &vision[&id];
            let tr = &truth[&id];
            Settle {
                id,
                spread_vision: rms_spread(v),
                spread_truth: rms_spread(tr),
                drift_truth: tr.iter().map(|p| (*p - tr[0]).length()).fold(0.0, f64::max),
                error_vision: (*v.last().unwrap() - t.pos()).length(),
                error_truth: (*tr.last().unwrap() - t.pos()).length(),
            }
        })
        .collect();
    (settle, sim.contact_stats().crashes)
}

/// Six blue targets inside the 1 m overlap, three of them exactly on the seam.
fn seam_targets() -> BTreeMap<RobotId, Target> {
    (0..6u32)
        .map(|k| {
            let x = [0.0, 0.2, -0.2][k as usize % 3];
            let y = (f64::from(k) - 2.5) * 0.7;
            let t = Target {
                x,
                y,
                orientation: 0.0,
            };
            (k, t)
        })
        .collect()
}

fn print(label: &str, s: &[Settle]) {
    for r in s {
        eprintln!(
            "{label} robot {}: spread vision {:.1} mm truth {:.1} mm, drift {:.1} mm, \
             final error vision {:.1} mm truth {:.1} mm",
            r.id,
            r.spread_vision * 1e3,
            r.spread_truth * 1e3,
            r.drift_truth * 1e3,
            r.error_vision * 1e3,
            r.error_truth * 1e3
        );
    }
}

#[test]
fn robots_settle_on_the_seam_of_two_offset_cameras() {
    for phase in [Phase::Alternating, Phase::Duplicate] {
        let (s, crashes) = seam_run(
            &seam_targets(),
            0.02,
            phase,
            FilterParams::default(),
            ControlParams::default(),
            12.0,
        );
        print(&format!("seam offset 2 cm {phase:?}"), &s);
        assert_eq!(crashes, 0);
        for r in &s {
            assert!(r.spread_vision <= 0.005, "{phase:?} {r:?}");
            assert!(r.spread_truth <= 0.005, "{phase:?} {r:?}");
            assert!(r.drift_truth <= 0.01, "{phase:?} {r:?}");
            assert!(r.error_truth <= 0.03, "{phase:?} {r:?}");
            assert!(r.error_vision <= 0.03, "{phase:?} {r:?}");
        }
    }
}

/// The follower as before issue 17: no settling.
fn unsettled() -> ControlParams {
    ControlParams {
        settle_distance: 0.0,
        ..ControlParams::default()
    }
}

/// The filter as before issue 17: every camera taken as it is.
fn uncorrected() -> FilterParams {
    FilterParams {
        camera_bias_window: 0,
        ..FilterParams::default()
    }
}

#[test]
fn without_the_camera_correction_the_seam_case_does_not_settle() {
    // The harness reproduces the issue: the old filter and follower on the same run.
    let (s, _) = seam_run(
        &seam_targets(),
        0.02,
        Phase::Alternating,
        uncorrected(),
        unsettled(),
        12.0,
    );
    print("seam offset 2 cm, no camera correction", &s);
    let worst = s.iter().map(|r| r.spread_vision).fold(0.0, f64::max);
    assert!(worst > 0.005, "{s:?}");
}

#[test]
fn without_offsets_the_camera_correction_changes_nothing() {
    // The camera correction and settling against the filter and follower before issue 17.
    let run = |f, c| seam_run(&seam_targets(), 0.0, Phase::Alternating, f, c, 12.0);
    let (new, crashes) = run(FilterParams::default(), ControlParams::default());
    let (old, _) = run(uncorrected(), unsettled());
    print("seam offset 0, camera correction and settling", &new);
    print("seam offset 0, as before", &old);
    assert_eq!(crashes, 0);
    let deadband = ControlParams::default().settle_deadband;
    for (a, b) in new.iter().zip(&old) {
        // At most the settling deadband further from the target.
        assert!(
            a.error_truth <= b.error_truth + deadband + 0.001,
            "{a:?} {b:?}"
        );
        assert!(a.spread_truth <= b.spread_truth + 0.001, "{a:?} {b:?}");
        assert!(a.error_truth <= 0.01, "{a:?}");
    }
}
