use super::*;
use crate::proto;
use prost::Message;

fn packet(cmd: proto::referee::Command, source: Option<&str>) -> Vec<u8> {
    proto::Referee {
        packet_timestamp: 1,
        stage: proto::referee::Stage::NormalFirstHalf as i32,
        command: cmd as i32,
        command_counter: 1,
        command_timestamp: 1,
        source_identifier: source.map(str::to_string),
        ..Default::default()
    }
    .encode_to_vec()
}

use proto::referee::Command as C;

#[test]
fn halt_until_the_first_packet_then_the_command() {
    let mut r = RefereeWatch::new(RefereeConfig::default());
    assert_eq!(r.mode(0.5), (RefCommand::Halt, Reason::WaitingForReferee));
    r.on_packet(&packet(C::ForceStart, Some("gc")), 0.6)
        .unwrap();
    let (cmd, why) = r.mode(0.7);
    assert_eq!((cmd.name(), why), ("FORCE_START", Reason::Referee));
    let s = r.summary();
    assert_eq!(s.followed_source.as_deref(), Some("gc"));
    let names: Vec<_> = s.timeline.iter().map(|e| (e.command, e.stage)).collect();
    assert_eq!(names, [("HALT", ""), ("FORCE_START", "NORMAL_FIRST_HALF")]);
    assert_eq!(s.timeline[1].t_s, 0.6);
}

#[test]
fn silence_falls_back_to_stop_and_recovers() {
    let mut r = RefereeWatch::new(RefereeConfig {
        silence: 0.25,
        source: None,
    });
    r.on_packet(&packet(C::NormalStart, None), 1.0).unwrap();
    assert_eq!(r.mode(1.25).1, Reason::Referee);
    assert_eq!(r.mode(1.26), (RefCommand::Stop, Reason::RefereeSilent));
    r.on_packet(&packet(C::NormalStart, None), 2.0).unwrap();
    assert_eq!(r.mode(2.0).1, Reason::Referee);
    assert_eq!(r.summary().silence_fallbacks, 1);
}

#[test]
fn first_source_is_followed_others_counted() {
    let mut r = RefereeWatch::new(RefereeConfig::default());
    r.on_packet(&packet(C::Halt, Some("a")), 0.0).unwrap();
    for k in 0..10 {
        let t = 0.01 * f64::from(k);
        r.on_packet(&packet(C::ForceStart, Some("b")), t).unwrap();
        assert_eq!(r.mode(t).0, RefCommand::Halt);
    }
    let s = r.summary();
    assert_eq!(s.ignored_packets, 10);
    assert_eq!(s.packets_by_source["a"], 1);
    assert_eq!(s.packets_by_source["b"], 10);
    assert_eq!(s.packets_by_command.get("FORCE_START"), None);
}

#[test]
fn configured_source_wins_and_sources_are_bounded() {
    let mut r = RefereeWatch::new(RefereeConfig {
        silence: 1.0,
        source: Some("mine".into()),
    });
    for k in 0..50 {
        r.on_packet(&packet(C::ForceStart, Some(&format!("s{k}"))), 0.0)
            .unwrap();
    }
    assert_eq!(r.mode(0.0).1, Reason::WaitingForReferee);
    r.on_packet(&packet(C::Stop, Some("mine")), 0.1).unwrap();
    assert_eq!(r.mode(0.1), (RefCommand::Stop, Reason::Referee));
    let s = r.summary();
    assert!(s.packets_by_source.len() <= MAX_SOURCES + 1);
    assert_eq!(s.packets_by_source.values().sum::<u64>(), 51);
    assert!(r.on_packet(&[0x0a, 0xff], 0.2).is_err());
    assert_eq!(r.summary().rejected_packets, 1);
}

#[test]
fn timeline_is_bounded_and_free_play_never_halts() {
    let mut r = RefereeWatch::new(RefereeConfig::default());
    for k in 0..(2 * MAX_TIMELINE) {
        let cmd = if k % 2 == 0 { C::Stop } else { C::ForceStart };
        r.on_packet(&packet(cmd, None), k as f64 * 0.01).unwrap();
    }
    let s = r.summary();
    assert_eq!(s.timeline.len(), MAX_TIMELINE);
    assert_eq!(s.timeline_dropped as usize, MAX_TIMELINE);
    let mut free = RefereeWatch::free_play();
    assert_eq!(free.mode(100.0).1, Reason::NoReferee);
    free.on_packet(&packet(C::Halt, None), 0.0).unwrap();
    assert_eq!(free.mode(0.0).1, Reason::NoReferee);
}
