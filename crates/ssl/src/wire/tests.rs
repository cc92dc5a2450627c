//! Wire tests against byte strings built by hand from the protobuf encoding rules
//! (key = field number << 3 | wire type; varints little-endian base 128; fixed32/64 LE).

use super::*;
use crate::proto;
use glam::DVec2;
use proptest::prelude::*;
use prost::Message;
use sslplan_world::{BallModel, Field, Team};

fn varint(mut v: u64) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let b = (v & 0x7f) as u8;
        v >>= 7;
        if v == 0 {
            out.push(b);
            return out;
        }
        out.push(b | 0x80);
    }
}
fn key(field: u64, wt: u64) -> Vec<u8> {
    varint(field << 3 | wt)
}
fn f_varint(field: u64, v: u64) -> Vec<u8> {
    [key(field, 0), varint(v)].concat()
}
fn f_f32(field: u64, v: f32) -> Vec<u8> {
    [key(field, 5), v.to_le_bytes().to_vec()].concat()
}
fn f_f64(field: u64, v: f64) -> Vec<u8> {
    [key(field, 1), v.to_le_bytes().to_vec()].concat()
}
fn f_bytes(field: u64, b: &[u8]) -> Vec<u8> {
    [key(field, 2), varint(b.len() as u64), b.to_vec()].concat()
}

fn robot_bytes(id: u64, x: f32, y: f32, o: f32) -> Vec<u8> {
    [
        f_f32(1, 0.9),
        f_varint(2, id),
        f_f32(3, x),
        f_f32(4, y),
        f_f32(5, o),
        f_f32(6, 10.0),
        f_f32(7, 20.0),
    ]
    .concat()
}

#[test]
fn vision_detection_from_hand_built_bytes() {
    let ball = [
        f_f32(1, 0.8),
        f_f32(3, 250.0),
        f_f32(4, -125.0),
        f_f32(6, 1.0),
        f_f32(7, 2.0),
    ]
    .concat();
    let frame = [
        f_varint(1, 77),
        f_f64(2, 1234.5),
        f_f64(3, 1234.52),
        f_varint(4, 2),
        f_bytes(5, &ball),
        f_bytes(6, &robot_bytes(5, -3000.0, 100.0, -0.5)),
        f_bytes(7, &robot_bytes(3, 1000.0, -500.0, 1.5)),
    ]
    .concat();
    let wrapper = [f_bytes(1, &frame), f_varint(3, 5)].concat();
    let p = decode_vision(&wrapper).unwrap();
    assert!(p.geometry.is_none());
    let d = p.detection.unwrap();
    assert_eq!((d.camera_id, d.frame_number), (2, 77));
    assert_eq!(d.t_capture, 1234.5);
    assert_eq!(d.balls.len(), 1);
    assert!((d.balls[0].pos - DVec2::new(0.25, -0.125)).length() < 1e-9);
    assert!((d.balls[0].confidence - 0.8).abs() < 1e-6);
    assert_eq!(d.robots.len(), 2);
    let blue = d.robots.iter().find(|r| r.team == Team::Blue).unwrap();
    assert_eq!(blue.id, 3);
    assert!((blue.pos - DVec2::new(1.0, -0.5)).length() < 1e-9);
    assert!((blue.orientation.unwrap() - 1.5).abs() < 1e-6);
    let yellow = d.robots.iter().find(|r| r.team == Team::Yellow).unwrap();
    assert_eq!(yellow.id, 5);
    assert!((yellow.pos - DVec2::new(-3.0, 0.1)).length() < 1e-9);
}

#[test]
fn vision_rejects_bad_values_and_truncation() {
    let frame = |r: Vec<u8>| {
        let f = [
            f_varint(1, 1),
            f_f64(2, 1.0),
            f_f64(3, 1.0),
            f_varint(4, 0),
            f_bytes(7, &r),
        ]
        .concat();
        f_bytes(1, &f)
    };
    assert!(decode_vision(&frame(robot_bytes(3, 0.0, 0.0, 0.0))).is_ok());
    assert!(matches!(
        decode_vision(&frame(robot_bytes(3, f32::NAN, 0.0, 0.0))),
        Err(WireError::Implausible { .. })
    ));
    assert!(matches!(
        decode_vision(&frame(robot_bytes(16, 0.0, 0.0, 0.0))),
        Err(WireError::RobotId(16))
    ));
    assert!(matches!(
        decode_vision(&frame(robot_bytes(1, 1e9, 0.0, 0.0))),
        Err(WireError::Implausible { .. })
    ));
    let good = frame(robot_bytes(3, 0.0, 0.0, 0.0));
    for cut in 1..good.len() {
        assert!(decode_vision(&good[..cut]).is_err(), "cut at {cut}");
    }
    assert_eq!(decode_vision(&[]), Err(WireError::Empty));
}

#[test]
fn geometry_round_trip_and_hand_built() {
    for field in [Field::DIVISION_A, Field::DIVISION_B] {
        let g = geometry_to_proto(&field, &BallModel::default());
        let bytes = proto::SslWrapperPacket {
            detection: None,
            geometry: Some(g),
            source: None,
        }
        .encode_to_vec();
        let p = decode_vision(&bytes).unwrap();
        let got = p.geometry.unwrap();
        assert_eq!(got.field, field);
        let m = got.ball_model.unwrap();
        assert!((m.acc_slide - 3.6).abs() < 1e-12 && (m.acc_roll - 0.4).abs() < 1e-12);
    }
    // Hand-built: 9000 x 6000 field, goal 1000 x 180, boundary 300, penalty 1000 x 2000.
    let size = [
        f_varint(1, 9000),
        f_varint(2, 6000),
        f_varint(3, 1000),
        f_varint(4, 180),
        f_varint(5, 300),
        f_varint(8, 1000),
        f_varint(9, 2000),
        f_varint(10, 500),
    ]
    .concat();
    let geo = f_bytes(1, &size);
    let p = decode_vision(&f_bytes(2, &geo)).unwrap();
    assert_eq!(p.geometry.unwrap().field, Field::DIVISION_B);
}

#[test]
fn robot_control_encodes_to_hand_built_bytes() {
    let mut buf = Vec::new();
    encode_robot_control(
        &[RobotCmd::moving(
            1,
            Motion::Local {
                forward: 1.0,
                left: -0.5,
                angular: 2.0,
            },
        )],
        &mut buf,
    );
    let local = [f_f32(1, 1.0), f_f32(2, -0.5), f_f32(3, 2.0)].concat();
    let mv = f_bytes(2, &local);
    let cmd = [f_varint(1, 1), f_bytes(2, &mv)].concat();
    let expected = f_bytes(1, &cmd);
    assert_eq!(buf, expected);
    assert_eq!(buf.len(), 23);
    let back = decode_robot_control(&expected).unwrap();
    assert_eq!(back[0].id, 1);
    assert_eq!(
        back[0].motion,
        Some(Motion::Local {
            forward: 1.0,
            left: -0.5,
            angular: 2.0
        })
    );
}

#[test]
fn robot_control_global_and_kick_from_hand_built_bytes() {
    let global = [f_f32(1, 0.25), f_f32(2, -1.5), f_f32(3, 0.5)].concat();
    let mv = f_bytes(3, &global);
    let cmd = [
        f_varint(1, 7),
        f_bytes(2, &mv),
        f_f32(3, 6.5),
        f_f32(4, 45.0),
        f_f32(5, 1000.0),
    ]
    .concat();
    let bytes = f_bytes(1, &cmd);
    let c = decode_robot_control(&bytes).unwrap();
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].id, 7);
    assert_eq!(
        c[0].motion,
        Some(Motion::Global {
            vel: DVec2::new(0.25, -1.5),
            angular: 0.5
        })
    );
    assert_eq!(
        (c[0].kick_speed, c[0].kick_angle, c[0].dribbler_speed),
        (6.5, 45.0, 1000.0)
    );
    let mut buf = Vec::new();
    encode_robot_control(&c, &mut buf);
    assert_eq!(buf, bytes);
}

#[test]
fn referee_from_hand_built_bytes() {
    let team = |name: &str, score: u64, keeper: u64| {
        [
            f_bytes(1, name.as_bytes()),
            f_varint(2, score),
            f_varint(3, 0),
            f_varint(5, 0),
            f_varint(6, 4),
            f_varint(7, 300_000_000),
            f_varint(8, keeper),
        ]
        .concat()
    };
    let point = [f_f32(1, 1500.0), f_f32(2, -300.0)].concat();
    let bytes = [
        f_varint(1, 1_700_000_000_000_000),
        f_varint(2, 1),
        f_varint(4, 1),
        f_varint(5, 42),
        f_varint(6, 1_700_000_000_000_001),
        f_bytes(7, &team("Yellows", 2, 0)),
        f_bytes(8, &team("Blues", 3, 1)),
        f_bytes(9, &point),
        f_varint(10, 1),
    ]
    .concat();
    let r = decode_referee(&bytes).unwrap();
    assert_eq!(r.command, RefCommand::Stop);
    assert_eq!(r.command_counter, 42);
    assert_eq!(r.stage, 1);
    assert_eq!(r.goalkeepers, (1, 0));
    assert_eq!(r.names, ("Blues".to_string(), "Yellows".to_string()));
    assert_eq!(r.scores, (3, 2));
    assert_eq!(r.blue_team_on_positive_half, Some(true));
    assert!((r.designated_position.unwrap() - DVec2::new(1.5, -0.3)).length() < 1e-9);
    // HALT is command 0; an unknown command number is rejected.
    let halt = [f_varint(1, 5), f_varint(4, 0)].concat();
    assert_eq!(decode_referee(&halt).unwrap().command, RefCommand::Halt);
    let bad = [f_varint(1, 5), f_varint(4, 99)].concat();
    assert!(decode_referee(&bad).is_err());
}

#[test]
fn simulator_command_from_hand_built_bytes() {
    let ball = [f_f32(1, 1.0), f_f32(2, 2.0), f_f32(4, 0.5), f_f32(5, 0.0)].concat();
    let id = [f_varint(1, 4), f_varint(2, 2)].concat();
    let robot = [
        f_bytes(1, &id),
        f_f32(2, -1.0),
        f_f32(3, 0.5),
        f_f32(4, 3.0),
        f_varint(8, 1),
    ]
    .concat();
    let control = [f_bytes(1, &ball), f_bytes(2, &robot), f_f32(3, 2.0)].concat();
    let bytes = f_bytes(1, &control);
    let c = decode_simulator_command(&bytes).unwrap();
    let b = c.ball.unwrap();
    assert_eq!(b.pos, Some(DVec2::new(1.0, 2.0)));
    assert_eq!(b.vel, Some(DVec2::new(0.5, 0.0)));
    assert_eq!(c.robots.len(), 1);
    let r = c.robots[0];
    assert_eq!((r.team, r.id), (Team::Blue, 4));
    assert_eq!(r.pos, Some(DVec2::new(-1.0, 0.5)));
    assert_eq!(r.orientation, Some(3.0));
    assert_eq!(r.present, Some(true));
    assert_eq!(c.simulation_speed, Some(2.0));
    // Our encoder produces a command that decodes to the same thing.
    assert_eq!(
        decode_simulator_command(&encode_simulator_command(&c)),
        Ok(c)
    );
}

#[test]
fn grsim_commands_encode_to_hand_built_bytes() {
    let mut buf = Vec::new();
    encode_grsim_commands(
        Team::Yellow,
        2.5,
        &[GrSimCmd {
            id: 2,
            forward: 1.0,
            left: 0.5,
            angular: -1.0,
            kick_speed: 0.0,
            spinner: false,
        }],
        &mut buf,
    );
    let robot = [
        f_varint(1, 2),
        f_f32(2, 0.0),
        f_f32(3, 0.0),
        f_f32(4, 1.0),
        f_f32(5, 0.5),
        f_f32(6, -1.0),
        f_varint(7, 0),
        f_varint(8, 0),
    ]
    .concat();
    let cmds = [f_f64(1, 2.5), f_varint(2, 1), f_bytes(3, &robot)].concat();
    assert_eq!(buf, f_bytes(1, &cmds));
    let (team, c) = decode_grsim_commands(&buf).unwrap();
    assert_eq!(team, Team::Yellow);
    assert_eq!(c[0].motion.unwrap().to_local(0.0), Some((1.0, 0.5, -1.0)));
}

#[test]
fn local_global_conversion_by_hand() {
    // Facing +y (pi/2): forward is +y, left is -x.
    let m = Motion::Local {
        forward: 2.0,
        left: 1.0,
        angular: 0.3,
    };
    let (v, w) = m.to_global(std::f64::consts::FRAC_PI_2).unwrap();
    assert!((v - DVec2::new(-1.0, 2.0)).length() < 1e-12);
    assert_eq!(w, 0.3);
    let g = Motion::Global {
        vel: DVec2::new(-1.0, 2.0),
        angular: 0.3,
    };
    let (f, l, _) = g.to_local(std::f64::consts::FRAC_PI_2).unwrap();
    assert!((f - 2.0).abs() < 1e-12 && (l - 1.0).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn decoders_never_panic_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let _ = decode_vision(&bytes);
        let _ = decode_referee(&bytes);
        let _ = decode_robot_control(&bytes);
        let _ = decode_simulator_command(&bytes);
        let _ = decode_grsim_commands(&bytes);
    }

    #[test]
    fn decoders_never_panic_on_mutated_valid_packets(
        flips in proptest::collection::vec((0usize..200, any::<u8>()), 1..6),
        cut in 0usize..300,
    ) {
        let g = geometry_to_proto(&Field::DIVISION_B, &BallModel::default());
        let mut bytes = proto::SslWrapperPacket { detection: None, geometry: Some(g), source: None }
            .encode_to_vec();
        for (i, b) in flips {
            let n = bytes.len();
            bytes[i % n] ^= b;
        }
        bytes.truncate(cut.max(1));
        let _ = decode_vision(&bytes);
    }

    #[test]
    fn robot_control_round_trips_within_f32(
        id in 0u32..16, fwd in -5.0f64..5.0, left in -5.0f64..5.0, w in -10.0f64..10.0,
    ) {
        let mut buf = Vec::new();
        encode_robot_control(&[RobotCmd::moving(id, Motion::Local { forward: fwd, left, angular: w })], &mut buf);
        let back = decode_robot_control(&buf).unwrap();
        prop_assert_eq!(back.len(), 1);
        let (f2, l2, w2) = back[0].motion.unwrap().to_local(0.0).unwrap();
        prop_assert!((f2 - fwd).abs() < 1e-6 && (l2 - left).abs() < 1e-6 && (w2 - w).abs() < 1e-5);
    }
}
