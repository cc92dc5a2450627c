//! Filter tests: the Kalman step against hand computation, and the filter's error on noisy
//! simulated detections of known ground truth (two overlapping cameras, dropouts, outliers).

use super::*;
use crate::wire::BallDetection;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    // Box-Muller.
    let u1: f64 = rng.random::<f64>().max(1e-12);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn frame(
    camera_id: u32,
    t: f64,
    robots: Vec<RobotDetection>,
    balls: Vec<BallDetection>,
) -> DetectionFrame {
    DetectionFrame {
        camera_id,
        frame_number: (t * 60.0) as u32,
        t_capture: t,
        t_sent: t,
        balls,
        robots,
    }
}

fn det(id: RobotId, pos: DVec2, o: f64) -> RobotDetection {
    RobotDetection {
        team: Team::Blue,
        id,
        pos,
        orientation: Some(o),
        confidence: 0.9,
    }
}

#[test]
fn kalman_step_matches_hand_computation() {
    let mut k = Kf1::new(0.0, 1.0, 1.0);
    k.v = 2.0;
    k.predict(0.1, 0.0);
    // p = 0 + 2 * 0.1; P = F P F' = [[1 + 0.01, 0.1], [0.1, 1]].
    assert!((k.p - 0.2).abs() < 1e-12);
    assert!((k.cov[0] - 1.01).abs() < 1e-12 && (k.cov[1] - 0.1).abs() < 1e-12);
    k.update_innovation(1.0, 1.0);
    // S = 2.01, K = [1.01, 0.1] / 2.01.
    assert!((k.p - (0.2 + 1.01 / 2.01)).abs() < 1e-12);
    assert!((k.v - (2.0 + 0.1 / 2.01)).abs() < 1e-12);
    assert!((k.cov[0] - (1.01 - 1.01 * 1.01 / 2.01)).abs() < 1e-12);
    // Process noise: Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] from zero covariance.
    let mut z = Kf1::new(0.0, 0.0, 0.0);
    z.predict(0.2, 3.0);
    assert!((z.cov[0] - 3.0 * 0.008 / 3.0).abs() < 1e-12);
    assert!((z.cov[1] - 3.0 * 0.04 / 2.0).abs() < 1e-12);
    assert!((z.cov[2] - 3.0 * 0.2).abs() < 1e-12);
}

#[test]
fn robot_error_on_noisy_two_camera_detections_with_outliers() {
    let sigma = 0.005;
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut f = VisionFilter::new(FilterParams::default());
    let truth = |t: f64| {
        // A circle of radius 1 m at 1 rad/s: speed 1 m/s; the robot faces along its path.
        let pos = DVec2::new(t.cos(), t.sin());
        let vel = DVec2::new(-t.sin(), t.cos());
        (pos, vel, wrap_angle(t + std::f64::consts::FRAC_PI_2))
    };
    let (mut se_pos, mut se_vel, mut se_ang, mut n) = (0.0, 0.0, 0.0, 0);
    let mut out = WorldState::default();
    let mut outliers_sent = 0;
    for k in 0..600 {
        let t = 10.0 + k as f64 / 60.0;
        let (pos, _, o) = truth(t);
        for cam in 0..2 {
            if rng.random::<f64>() < 0.1 {
                continue; // dropout
            }
            let mut d = det(
                4,
                pos + sigma * DVec2::new(gauss(&mut rng), gauss(&mut rng)),
                o + 0.01 * gauss(&mut rng),
            );
            if rng.random::<f64>() < 0.05 {
                d.pos = DVec2::new(rng.random_range(-6.0..6.0), rng.random_range(-4.5..4.5));
                outliers_sent += 1;
            }
            f.add_frame(&frame(cam, t + cam as f64 * 1e-4, vec![d], vec![]));
        }
        if k >= 60 {
            f.world_at(t, &mut out);
            let r = out.robot(Team::Blue, 4).expect("tracked");
            let (pos, vel, o) = truth(t);
            se_pos += (r.pos - pos).length_squared();
            se_vel += (r.vel - vel).length_squared();
            se_ang += wrap_angle(r.orientation - o).powi(2);
            n += 1;
        }
    }
    let rms_pos = (se_pos / n as f64).sqrt();
    let rms_vel = (se_vel / n as f64).sqrt();
    let rms_ang = (se_ang / n as f64).sqrt();
    // Two cameras: the filtered error is below one detection's noise.
    assert!(rms_pos < 0.9 * sigma, "rms position error {rms_pos}");
    assert!(rms_vel < 0.2, "rms velocity error {rms_vel}");
    assert!(rms_ang < 0.02, "rms orientation error {rms_ang}");
    let s = f.stats();
    // Nearly all injected outliers are rejected (a few may land inside the gate).
    assert!(
        s.outliers as f64 >= 0.9 * outliers_sent as f64,
        "{s:?} vs {outliers_sent}"
    );
    assert_eq!(s.reinitialised, 0);
}

#[test]
fn dropout_is_bridged_and_long_absence_removes_the_track() {
    let mut f = VisionFilter::new(FilterParams::default());
    let mut out = WorldState::default();
    let v = DVec2::new(1.0, 0.0);
    for k in 0..60 {
        let t = k as f64 / 60.0;
        f.add_frame(&frame(0, t, vec![det(1, v * t, 0.0)], vec![]));
    }
    // 0.3 s without this robot (another one keeps the clock going), then it reappears where
    // its motion takes it: the track continues and predicts through the gap.
    for k in 60..78 {
        let t = k as f64 / 60.0;
        f.add_frame(&frame(
            0,
            t,
            vec![det(2, DVec2::new(3.0, 3.0), 0.0)],
            vec![],
        ));
    }
    f.world_at(78.0 / 60.0, &mut out);
    let r = out
        .robot(Team::Blue, 1)
        .expect("still tracked through the gap");
    assert!((r.pos - v * 1.3).length() < 0.02, "{:?}", r.pos);
    f.add_frame(&frame(0, 1.3, vec![det(1, v * 1.3, 0.0)], vec![]));
    assert_eq!(f.stats().reinitialised, 0);
    // Now 1.2 s of absence: removed.
    for k in 79..160 {
        let t = k as f64 / 60.0;
        f.add_frame(&frame(
            0,
            t,
            vec![det(2, DVec2::new(3.0, 3.0), 0.0)],
            vec![],
        ));
    }
    f.world_at(160.0 / 60.0, &mut out);
    assert!(out.robot(Team::Blue, 1).is_none());
    assert!(f.stats().timed_out >= 1);
}

#[test]
fn teleported_robot_is_reacquired() {
    let mut f = VisionFilter::new(FilterParams::default());
    let mut out = WorldState::default();
    for k in 0..30 {
        f.add_frame(&frame(
            0,
            k as f64 / 60.0,
            vec![det(3, DVec2::ZERO, 0.0)],
            vec![],
        ));
    }
    let new_pos = DVec2::new(2.0, -1.0);
    for k in 30..60 {
        f.add_frame(&frame(
            0,
            k as f64 / 60.0,
            vec![det(3, new_pos, 0.0)],
            vec![],
        ));
    }
    f.world_at(1.0, &mut out);
    let r = out.robot(Team::Blue, 3).unwrap();
    assert!((r.pos - new_pos).length() < 0.01, "{:?}", r.pos);
    assert_eq!(f.stats().reinitialised, 1);
}

#[test]
fn ball_track_ignores_a_decoy() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut f = VisionFilter::new(FilterParams::default());
    let mut out = WorldState::default();
    let ball = |t: f64| DVec2::new(-2.0 + 2.0 * t, 0.5);
    let mut worst: f64 = 0.0;
    for k in 0..120 {
        let t = k as f64 / 60.0;
        let b = |p: DVec2| BallDetection {
            pos: p,
            z: None,
            confidence: 0.8,
        };
        let real = b(ball(t) + 0.005 * DVec2::new(gauss(&mut rng), gauss(&mut rng)));
        // A false ball (a reflection) appears once the real one is tracked.
        let balls = if k < 10 {
            vec![real]
        } else {
            vec![real, b(DVec2::new(3.0, -2.0))]
        };
        f.add_frame(&frame(0, t, vec![], balls));
        if k > 20 {
            f.world_at(t, &mut out);
            let tb = out.ball.unwrap();
            worst = worst.max((tb.pos - ball(t)).length());
        }
    }
    assert!(worst < 0.02, "worst ball error {worst}");
    f.world_at(2.0, &mut out);
    let v = out.ball.unwrap().vel;
    assert!(
        (v - DVec2::new(2.0, 0.0)).length() < 0.3,
        "{v:?} {:?}",
        f.stats()
    );
}

/// Two cameras split at x = 0 with a 1 m overlap, each shifting its detections `offset`
/// (m) towards itself (camera 0 to -x), noise 1.3 mm, 66.7 Hz, camera 1 half a frame later
/// (`alternating`) or at the same time. Feeds a robot on `path(t)` for `seconds` and returns
/// the estimate at every frame with the true position.
fn seam_estimates(
    params: FilterParams,
    offset: f64,
    alternating: bool,
    seconds: f64,
    path: impl Fn(f64) -> DVec2,
) -> Vec<(f64, DVec2, DVec2)> {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut f = VisionFilter::new(params);
    let mut w = WorldState::default();
    let mut out = Vec::new();
    let period = 1.0 / 66.7;
    let frames = (seconds / period) as u32;
    for k in 0..frames {
        for cam in 0..2u32 {
            let shift = if alternating {
                0.5 * f64::from(cam)
            } else {
                0.0
            };
            let t = (f64::from(k) + shift) * period;
            let p = path(t);
            let side = if cam == 0 { -1.0 } else { 1.0 };
            let mut robots = Vec::new();
            if side * p.x >= -0.5 {
                let noise = 0.0013 * DVec2::new(gauss(&mut rng), gauss(&mut rng));
                robots.push(det(0, p + DVec2::new(side * offset, 0.0) + noise, 0.0));
            }
            f.add_frame(&frame(cam, t, robots, vec![]));
            f.world_at(t, &mut w);
            if let Some(r) = w.robot(Team::Blue, 0) {
                out.push((t, r.pos, p));
            }
        }
    }
    out
}

fn rms_about_mean(p: &[DVec2]) -> f64 {
    let mean = p.iter().copied().sum::<DVec2>() / p.len() as f64;
    (p.iter().map(|q| (*q - mean).length_squared()).sum::<f64>() / p.len() as f64).sqrt()
}

fn uncorrected() -> FilterParams {
    FilterParams {
        camera_bias_window: 0,
        ..FilterParams::default()
    }
}

#[test]
fn stationary_robot_on_the_seam_of_offset_cameras_does_not_jump() {
    for alternating in [true, false] {
        let at = |_| DVec2::new(0.0, 0.4);
        let spread = |params| {
            let e = seam_estimates(params, 0.02, alternating, 5.0, at);
            // After the first second (the bias converges in well under that).
            let p: Vec<DVec2> = e.iter().filter(|e| e.0 > 1.0).map(|e| e.1).collect();
            let steps = p
                .windows(2)
                .map(|w| (w[1] - w[0]).length())
                .fold(0.0, f64::max);
            (rms_about_mean(&p), steps)
        };
        let (new, new_step) = spread(FilterParams::default());
        let (old, old_step) = spread(uncorrected());
        eprintln!(
            "seam, alternating {alternating}: spread {:.2} mm (uncorrected {:.2}), largest \
             frame-to-frame step {:.2} mm (uncorrected {:.2})",
            new * 1e3,
            old * 1e3,
            new_step * 1e3,
            old_step * 1e3
        );
        assert!(new < 0.0015, "spread {new}");
        assert!(new_step < 0.004, "step {new_step}");
        // Uncorrected, the estimate follows whichever camera spoke last.
        assert!(old_step > 2.0 * new_step, "{old_step} vs {new_step}");
    }
}

#[test]
fn robot_crossing_the_seam_of_offset_cameras_does_not_jump() {
    // 1.5 m/s along x from camera 0's side across the overlap into camera 1's.
    let path = |t: f64| DVec2::new(-1.5 + 1.5 * t, -0.7);
    for alternating in [true, false] {
        let e = seam_estimates(FilterParams::default(), 0.02, alternating, 2.0, path);
        // Estimated minus true position: in camera 0's frame (the reference) throughout,
        // so it changes only by noise from frame to frame, also where camera 1 takes over.
        let err: Vec<DVec2> = e.iter().filter(|e| e.0 > 0.3).map(|e| e.1 - e.2).collect();
        let jump = err
            .windows(2)
            .map(|w| (w[1] - w[0]).length())
            .fold(0.0, f64::max);
        let worst = err.iter().map(|d| (*d - DVec2::new(-0.02, 0.0)).length());
        let worst = worst.fold(0.0, f64::max);
        eprintln!(
            "crossing, alternating {alternating}: largest step of the error {:.2} mm, worst \
             distance from camera 0's frame {:.2} mm",
            jump * 1e3,
            worst * 1e3
        );
        assert!(jump < 0.004, "{jump}");
        assert!(worst < 0.012, "{worst}");
    }
}

#[test]
fn without_offsets_the_camera_correction_changes_nothing() {
    let path = |t: f64| DVec2::new(-1.0 + 0.8 * t, 0.2 * t);
    let new = seam_estimates(FilterParams::default(), 0.0, true, 3.0, path);
    let old = seam_estimates(uncorrected(), 0.0, true, 3.0, path);
    assert_eq!(new.len(), old.len());
    let diff = new
        .iter()
        .zip(&old)
        .map(|(a, b)| (a.1 - b.1).length())
        .fold(0.0, f64::max);
    // The biases learned are noise-sized; the few detections of camera 1 held back while
    // its bias is learned move the estimate by less than two noise sigmas.
    assert!(diff < 0.003, "{diff}");
    let rms = |e: &[(f64, DVec2, DVec2)]| {
        (e.iter().map(|e| (e.1 - e.2).length_squared()).sum::<f64>() / e.len() as f64).sqrt()
    };
    assert!(
        rms(&new) <= rms(&old) + 0.0002,
        "{} vs {}",
        rms(&new),
        rms(&old)
    );
    // One camera only: exactly the old filter.
    let one = |params| seam_estimates(params, 0.0, true, 2.0, |_| DVec2::new(-2.0, 0.0));
    assert_eq!(one(FilterParams::default()), one(uncorrected()));
}
