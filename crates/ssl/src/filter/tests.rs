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
