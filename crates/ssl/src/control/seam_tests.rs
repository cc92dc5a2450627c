//! Closed loop on the seam of two overlapping cameras that disagree (issue 17): the peer
//! simulator under the `realistic-seam` profile (two cameras overlapping 1 m, each camera's
//! detections shifted 2 cm towards it, 1.4 mm noise, 60 Hz, 40 ms vision delay, 3% of the
//! commands lost, 20 ms response lag) films the robots, and the loop of `sslplan run`
//! ([`Live`]) drives them at its default latency calibration. Judged from vision (the filtered world) and
//! on the simulator's true state: the position spread over the last 5 s, how far each robot
//! moves from where it stopped, and the final error to its target.

use super::*;
use crate::filter::FilterParams;
use crate::live::Live;
use crate::peer_sim::{PeerSim, PeerSimConfig};
use crate::runner::{RunConfig, Targets};
use prost::Message;
use sslplan_sim::realism::Realism;
use sslplan_sim::vision::DelayLine;
use sslplan_world::Division;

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
/// (yellow stands still on its half), through the loop of `sslplan run` ([`Live`]) on the
/// simulator under the `realistic-seam` profile with camera offset `offset`; returns one
/// [`Settle`] per target and the crashes.
fn seam_run(
    targets: &BTreeMap<RobotId, Target>,
    offset: f64,
    filter_params: FilterParams,
    control: ControlParams,
    seconds: f64,
) -> (Vec<Settle>, u64) {
    let realism = Realism {
        camera_offset_m: offset,
        ..Realism::REALISTIC_SEAM
    };
    let mut cfg = PeerSimConfig::new(Division::DivisionA);
    cfg.robots_per_team = 6;
    cfg.realism = realism;
    cfg.seed = 7;
    let mut sim = PeerSim::new(cfg);
    let mut run = RunConfig::new(Team::Blue);
    run.referee = None;
    run.targets = Targets::Map(targets.clone());
    run.period = 1.0 / realism.vision_rate_hz;
    run.filter = filter_params;
    run.control = control;
    run.control.parallel = false;
    let mut live = Live::new(&run);
    live.on_vision(&sim.geometry_packet().encode_to_vec(), 0.0);
    let mut in_flight: DelayLine<Vec<u8>> = DelayLine::default();
    let (frame_period, delay) = (1.0 / realism.vision_rate_hz, realism.total_delay_s());
    let mut next_capture = 0.0;
    let steps = (seconds * 1000.0).round() as usize;
    let tail = steps.saturating_sub(5000);
    let mut vision: BTreeMap<RobotId, Vec<DVec2>> = BTreeMap::new();
    let mut truth: BTreeMap<RobotId, Vec<DVec2>> = BTreeMap::new();
    for step in 0..steps {
        let now = step as f64 * 0.001;
        if now + 1e-9 >= next_capture {
            for p in sim.detection_packets() {
                in_flight.push(now + delay, p.encode_to_vec());
            }
            next_capture += frame_period;
        }
        while let Some(bytes) = in_flight.pop_due(now + 1e-9) {
            live.on_vision(&bytes, now);
        }
        if live.due(now) {
            let cmds = live.cycle(now).to_vec();
            live.after_send(now, true);
            sim.apply_commands(Team::Blue, &cmds);
        }
        if step >= tail && step % 10 == 0 {
            for &id in targets.keys() {
                if let Some(r) = live.filtered().robot(Team::Blue, id) {
                    vision.entry(id).or_default().push(r.pos);
                }
                let r = sim
                    .robots
                    .iter()
                    .find(|r| r.team == Team::Blue && r.id == id);
                truth.entry(id).or_default().push(r.unwrap().pos);
            }
        }
        sim.step(0.001);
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
    let (s, crashes) = seam_run(
        &seam_targets(),
        0.02,
        FilterParams::default(),
        ControlParams::default(),
        12.0,
    );
    print("seam offset 2 cm", &s);
    assert_eq!(crashes, 0);
    for r in &s {
        assert!(r.spread_vision <= 0.005, "{r:?}");
        assert!(r.spread_truth <= 0.005, "{r:?}");
        assert!(r.drift_truth <= 0.01, "{r:?}");
        assert!(r.error_truth <= 0.03, "{r:?}");
        assert!(r.error_vision <= 0.03, "{r:?}");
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

// The profile's cameras capture at once, and on it the filter without the camera correction
// settles too (spread 2.6-2.9 mm, final true error up to 9.6 mm); the alternating cameras
// that reproduce the oscillation of issue 17 are the filter's own tests
// (`filter::tests::*seam*`).

#[test]
fn without_offsets_the_camera_correction_changes_nothing() {
    // The camera correction and settling against the filter and follower before issue 17.
    let run = |f, c| seam_run(&seam_targets(), 0.0, f, c, 12.0);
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
