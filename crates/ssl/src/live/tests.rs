//! The loop's logic on an injected clock: the built-in simulator in process, its frames
//! delivered to [`Live`] after a transport delay, the commands applied to the simulator.
//! Every figure is on the injected clock, so nothing depends on the machine's load.

use super::*;
use crate::peer_sim::{PeerSim, PeerSimConfig};
use crate::proto;
use prost::Message;
use sslplan_world::Division;
use std::collections::VecDeque;

/// The simulator, the loop and a fake clock.
struct Bench {
    sim: PeerSim,
    live: Live,
    now: f64,
    team: Team,
    /// Vision frame period (s) and next capture time (simulated clock).
    frame_period: f64,
    next_frame: f64,
    /// Transport delay (s).
    delay: f64,
    /// Time our processing takes per cycle (s).
    busy: f64,
    vision_on: bool,
    /// The camera clock: capture time stamped for simulated time `t`.
    stamp: Box<dyn Fn(f64) -> f64>,
    queue: VecDeque<(f64, Vec<u8>)>,
    /// Cycle start times and their commands.
    log: Vec<(f64, Vec<RobotCmd>)>,
    /// Highest speed of one of our robots since it was last reset (m/s, simulator truth).
    peak: f64,
}

impl Bench {
    fn new(mut cfg: RunConfig) -> Self {
        // The loop calibrated for this bench: 4 ms transport, commands applied at once.
        cfg.filter.vision_delay = 0.004;
        cfg.control.command_delay = 0.0;
        let mut sim_cfg = PeerSimConfig::new(Division::DivisionB);
        sim_cfg.realism.robot_pos_sigma_m = 0.001;
        sim_cfg.realism.ball_pos_sigma_m = 0.001;
        Bench {
            sim: PeerSim::new(sim_cfg),
            live: Live::new(&cfg),
            now: 0.0,
            team: cfg.team,
            frame_period: 0.01,
            next_frame: 0.0,
            delay: 0.004,
            busy: 0.0005,
            vision_on: true,
            stamp: Box::new(|t| t + 1000.0),
            queue: VecDeque::new(),
            log: Vec::new(),
            peak: 0.0,
        }
    }

    fn free_play() -> Self {
        let mut cfg = RunConfig::new(Team::Blue);
        cfg.referee = None;
        Self::new(cfg)
    }

    fn advance_sim(&mut self, to: f64) {
        while self.sim.time < to - 1e-12 {
            self.sim.step((to - self.sim.time).min(0.001));
        }
        self.now = to;
    }

    fn capture(&mut self) {
        let t = (self.stamp)(self.sim.time);
        for mut p in self.sim.detection_packets() {
            if let Some(d) = p.detection.as_mut() {
                d.t_capture = t;
                d.t_sent = t;
            }
            self.queue
                .push_back((self.now + self.delay, p.encode_to_vec()));
        }
    }

    /// Runs until `end` (s, injected clock).
    fn run_until(&mut self, end: f64) {
        while self.now < end {
            let mut next = self.live.wake_at().min(end);
            if self.vision_on {
                next = next.min(self.next_frame);
            }
            if let Some((t, _)) = self.queue.front() {
                next = next.min(*t);
            }
            self.advance_sim(next.max(self.now));
            if self.vision_on && self.now >= self.next_frame {
                self.capture();
                self.next_frame += self.frame_period;
            }
            while self.queue.front().is_some_and(|(t, _)| *t <= self.now) {
                let (_, bytes) = self.queue.pop_front().unwrap();
                self.live.on_vision(&bytes, self.now);
            }
            if self.live.due(self.now) {
                let cmds = self.live.cycle(self.now).to_vec();
                self.sim.apply_commands(self.team, &cmds);
                self.live.after_send(self.now + self.busy, true);
                self.log.push((self.now, cmds));
                self.peak = self.peak.max(self.our_max_speed());
            }
        }
    }

    /// Cycles started in [from, to).
    fn cycles_in(&self, from: f64, to: f64) -> usize {
        self.log
            .iter()
            .filter(|(t, _)| *t >= from && *t < to)
            .count()
    }

    /// Whether every cycle in [from, to) told every robot it drives to stop.
    fn all_stopped_in(&self, from: f64, to: f64) -> bool {
        let n = self.live.controller.targets().len();
        n > 0
            && self
                .log
                .iter()
                .filter(|(t, _)| *t >= from && *t < to)
                .all(|(_, c)| c.len() == n && c.iter().all(|c| c.motion == Some(Motion::STOP)))
    }

    /// Largest distance between a filtered robot and the simulator's truth (m).
    fn tracking_error(&self) -> f64 {
        self.live
            .world()
            .robots
            .iter()
            .filter_map(|t| {
                let r = self
                    .sim
                    .robots
                    .iter()
                    .find(|r| r.team == t.team && r.id == t.id)?;
                Some((r.pos - t.pos).length())
            })
            .fold(0.0, f64::max)
    }

    fn our_max_speed(&self) -> f64 {
        self.sim
            .robots
            .iter()
            .filter(|r| r.team == self.team)
            .map(|r| r.vel.length())
            .fold(0.0, f64::max)
    }
}

/// The datagram of the issue: a detection frame stamped 1e15 s.
const T_1E15: &str = "0a1608011100003426f56b0c431900003426f56b0c432007";
/// A detection frame without a capture time.
const NO_T: &str = "0a020800";

fn hex(s: &str) -> Vec<u8> {
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
        .collect()
}

fn referee(cmd: proto::referee::Command, source: &str) -> Vec<u8> {
    proto::Referee {
        packet_timestamp: 1,
        stage: proto::referee::Stage::NormalFirstHalf as i32,
        command: cmd as i32,
        command_counter: 1,
        command_timestamp: 1,
        source_identifier: Some(source.into()),
        ..Default::default()
    }
    .encode_to_vec()
}

#[test]
fn rows_are_reached_in_step_with_vision() {
    let mut b = Bench::free_play();
    b.run_until(8.0);
    let s = b.live.summary(b.now);
    assert_eq!(s.robots_controlled, 6, "{s:?}");
    assert_eq!(s.targets_reached, 6, "{s:?}");
    assert_eq!(s.timing.paced_by, "vision");
    assert_eq!(s.counters.deadline_misses, 0);
    // 100 Hz frames, one cycle per capture time (2 cameras merged into one cycle).
    assert!(
        (s.timing.frame_period.median_ms - 10.0).abs() < 0.1,
        "{s:?}"
    );
    assert!((s.timing.loop_period.median_ms - 10.0).abs() < 0.1, "{s:?}");
    assert!(s.timing.loop_jitter.p99_ms < 0.1, "{s:?}");
    assert!(
        s.counters.vision_cycles > 790 && s.counters.timer_cycles < 5,
        "{s:?}"
    );
    assert_eq!(s.bot_crashes, 0);
}

#[test]
fn a_robot_off_target_for_most_of_the_last_second_is_not_at_target() {
    let mut b = Bench::free_play();
    b.run_until(7.0);
    // Robot 0 is carried off at 7.3 s (0.7 s before the end), robot 1 at 7.8 s.
    b.run_until(7.3);
    let k0 = b
        .sim
        .robots
        .iter()
        .position(|r| r.team == Team::Blue && r.id == 0);
    b.sim.robots[k0.unwrap()].pos.x -= 1.0;
    b.run_until(7.8);
    let k1 = b
        .sim
        .robots
        .iter()
        .position(|r| r.team == Team::Blue && r.id == 1);
    b.sim.robots[k1.unwrap()].pos.x -= 1.0;
    b.run_until(8.0);
    let s = b.live.summary(b.now);
    assert_eq!(s.not_reached, vec![0], "{s:?}");
    assert_eq!(s.targets_reached, 5);
}

#[test]
fn a_time_jumping_datagram_does_not_lower_the_command_rate() {
    // Stamped 1e15 (a new camera), without a capture time, garbage, and a real camera's frame
    // stamped 0.4 s in the future.
    for case in 0..4 {
        let mut b = Bench::free_play();
        b.run_until(1.0);
        let bytes = match case {
            0 => hex(T_1E15),
            1 => hex(NO_T),
            2 => vec![0xff, 0x13, 0x37, 0x00],
            _ => {
                let mut p = b.sim.detection_packets().remove(0);
                p.detection.as_mut().unwrap().t_capture = (b.stamp)(b.sim.time) + 0.4;
                p.encode_to_vec()
            }
        };
        b.live.on_vision(&bytes, b.now);
        b.run_until(2.0);
        // At the frame rate throughout (the target: back within 0.5 s), every track kept
        // and where the simulator says.
        assert!(
            b.cycles_in(1.0, 1.5) >= 49,
            "case {case}: {}",
            b.cycles_in(1.0, 1.5)
        );
        assert!(
            b.cycles_in(1.5, 2.0) >= 49,
            "case {case}: {}",
            b.cycles_in(1.5, 2.0)
        );
        assert_eq!(b.live.world().robots.len(), 12);
        assert!(
            b.tracking_error() < 0.05,
            "case {case}: {}",
            b.tracking_error()
        );
        assert_eq!(b.live.summary(b.now).filter.timed_out, 0);
    }
}

#[test]
fn a_simulator_restart_is_back_at_the_frame_rate_within_half_a_second() {
    for jump in [-1000.0, 3600.0] {
        let mut b = Bench::free_play();
        b.run_until(2.0);
        b.stamp = Box::new(move |t| t + 1000.0 + jump);
        b.run_until(3.0);
        assert!(b.cycles_in(2.5, 3.0) >= 49, "{}", b.cycles_in(2.5, 3.0));
        assert_eq!(b.live.world().robots.len(), 12);
        let s = b.live.summary(b.now);
        assert_eq!(s.clocks.clock_jumps, 2, "one per camera: {s:?}");
        assert_eq!(s.filter.timed_out, 0);
    }
}

#[test]
fn a_rogue_sender_with_absurd_times_keeps_the_tracks() {
    // Frames stamped 1e15 at 50 Hz for 5 s next to the real 100 Hz source.
    let mut b = Bench::free_play();
    b.run_until(1.0);
    let mut rogue = b.sim.detection_packets().remove(0);
    for k in 1..=250 {
        b.run_until(1.0 + 0.02 * f64::from(k));
        rogue.detection.as_mut().unwrap().t_capture = 1e15;
        b.live.on_vision(&rogue.encode_to_vec(), b.now);
        assert_eq!(b.live.world().robots.len(), 12, "at {}", b.now);
    }
    assert!(b.cycles_in(1.0, 6.0) >= 495);
    assert!(b.live.summary(b.now).clocks.implausible_frames >= 240);
}

#[test]
fn vision_loss_brakes_tracks_expire_and_the_timer_keeps_its_deadline() {
    let mut b = Bench::free_play();
    b.run_until(1.0);
    b.vision_on = false;
    b.run_until(3.0);
    // Without frames: 0.2 s later every robot is told to stop, and 1 s later the tracks are gone.
    assert!(b.all_stopped_in(1.25, 3.0));
    assert!(b.live.world().robots.is_empty());
    let s = b.live.summary(b.now);
    assert!(s.filter.timed_out >= 12, "{s:?}");
    // The timer: a cycle 12.5 ms after the previous one, every time (80 per second).
    assert!((79..=81).contains(&b.cycles_in(2.0, 3.0)));
    assert!(s.timing.loop_period.max_ms <= 12.5 * 1.006, "{s:?}");
    assert_eq!(s.timing.timer_lateness.max_ms, 0.0);
}

#[test]
fn losing_every_track_is_vision_loss() {
    // Frames keep coming but show nothing (every robot taken off the field).
    let mut b = Bench::free_play();
    b.run_until(1.0);
    for r in &mut b.sim.robots {
        r.present = false;
    }
    b.run_until(2.5);
    assert!(b.live.world().robots.is_empty());
    assert!(b.all_stopped_in(2.2, 2.5));
    assert!(b.live.summary(b.now).counters.vision_timeout_cycles > 20);
}

#[test]
fn slower_vision_is_followed_and_only_our_lateness_misses() {
    // 60 Hz frames: no deadline misses although the period is 10 ms.
    let mut b = Bench::free_play();
    b.frame_period = 1.0 / 60.0;
    b.run_until(3.0);
    let s = b.live.summary(b.now);
    assert_eq!(s.counters.deadline_misses, 0, "{s:?}");
    assert!(
        (s.timing.frame_period.median_ms - 16.67).abs() < 0.1,
        "{s:?}"
    );
    assert_eq!(s.timing.paced_by, "vision");
    // The same with 15 ms of processing per cycle: every cycle is late.
    let mut b = Bench::free_play();
    b.busy = 0.015;
    b.run_until(1.0);
    let s = b.live.summary(b.now);
    assert_eq!(s.counters.deadline_misses, s.cycles, "{s:?}");
}

#[test]
fn with_a_referee_nothing_moves_before_its_first_packet_and_silence_is_stop() {
    let mut b = Bench::new(RunConfig::new(Team::Blue));
    b.run_until(2.0);
    assert!(b.all_stopped_in(0.5, 2.0));
    assert!(b.peak < 1e-9);
    assert_eq!(b.live.status(b.now).referee, "HALT");
    // NORMAL_START at 10 Hz from 2 s to 4 s: the robots drive.
    for k in 1..=20 {
        b.live
            .on_referee(&referee(proto::referee::Command::NormalStart, "gc"), b.now);
        b.run_until(2.0 + 0.1 * f64::from(k));
    }
    assert!(b.peak > 1.5, "{}", b.peak);
    // Silent from 4 s on: STOP 1 s later, and within another second at most 1.5 m/s.
    b.run_until(5.05);
    let st = b.live.status(b.now);
    assert_eq!((st.referee, st.reason), ("STOP", Reason::RefereeSilent));
    b.run_until(5.9);
    b.peak = 0.0;
    b.run_until(7.0);
    assert!(b.peak <= 1.5, "{}", b.peak);
    let s = b.live.summary(b.now);
    let names: Vec<_> = s.referee.timeline.iter().map(|e| e.command).collect();
    assert_eq!(names, ["HALT", "NORMAL_START", "STOP"]);
    assert_eq!(s.referee.silence_fallbacks, 1);
    assert_eq!(s.counters.referee_packets, 20);
}

#[test]
fn a_second_game_controller_is_counted_not_obeyed() {
    let mut b = Bench::new(RunConfig::new(Team::Blue));
    for k in 1..=60 {
        b.live
            .on_referee(&referee(proto::referee::Command::Halt, "one"), b.now);
        b.live
            .on_referee(&referee(proto::referee::Command::ForceStart, "two"), b.now);
        b.run_until(0.05 * f64::from(k));
    }
    assert!(b.peak < 1e-9);
    let s = b.live.summary(b.now);
    assert_eq!(s.referee.followed_source.as_deref(), Some("one"));
    assert_eq!(
        s.referee.packets_by_source["two"],
        s.referee.ignored_packets
    );
}

#[test]
fn simulator_errors_are_counted_by_code() {
    let mut b = Bench::free_play();
    let reply = |code: &str| {
        proto::RobotControlResponse {
            errors: vec![proto::SimulatorError {
                code: Some(code.into()),
                message: Some("rejected".into()),
            }],
            feedback: vec![],
        }
        .encode_to_vec()
    };
    for k in 0..30 {
        b.live.on_sim_reply(&reply(if k % 3 == 0 {
            "UNREADABLE"
        } else {
            "VELOCITY_TYPE"
        }));
    }
    for k in 0..100 {
        b.live.on_sim_reply(&reply(&format!("CODE_{k}")));
    }
    b.live.on_sim_reply(&[0xff, 0xff]);
    let st = b.live.status(0.5);
    assert_eq!(st.sim_errors, 130);
    assert_eq!(st.sim_error_code.as_deref(), Some("(others)"));
    let s = b.live.summary(0.5);
    assert_eq!(s.sim_errors["VELOCITY_TYPE"], 20);
    assert_eq!(s.sim_errors["UNREADABLE"], 10);
    assert_eq!(s.sim_errors.len(), MAX_ERROR_CODES + 1);
    assert_eq!(s.counters.sim_replies, 131);
    assert_eq!(s.counters.sim_replies_rejected, 1);
}

#[test]
fn no_vision_gives_a_warning_naming_the_address() {
    let mut b = Bench::free_play();
    b.vision_on = false;
    b.run_until(1.9);
    assert!(b.live.warnings().is_empty());
    b.run_until(2.1);
    assert!(b.live.vision_missing());
    let w = &b.live.summary(b.now).warnings[0];
    assert!(
        w.contains("224.5.23.2:10020") && w.contains("127.0.0.1"),
        "{w}"
    );
    assert!(w.contains("--vision") && w.contains("--iface"), "{w}");
    assert_eq!(b.live.summary(b.now).counters.vision_packets, 0);
    b.run_until(5.0);
    assert_eq!(b.live.warnings().len(), 1);
}

#[test]
fn only_garbage_on_the_vision_port_gives_a_warning_too() {
    let mut b = Bench::free_play();
    b.vision_on = false;
    for k in 1..=210 {
        b.live.on_vision(&[0xff, 0x13, 0x37], b.now);
        b.run_until(0.01 * f64::from(k));
    }
    let w = b.live.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("no usable detection frame") && w[0].contains("--vision"));
    assert!(b.live.vision_missing());
    assert!(b.live.summary(b.now).vision_missing);
    assert_eq!(b.live.status(b.now).referee, "FREE_PLAY");
}

/// A viewer's tap gets the cycles' frames (the filtered world, our plans, our team's
/// obstacles) and changes nothing the loop does; a viewer that never reads costs dropped
/// frames, not waiting.
#[test]
fn a_tap_sees_the_cycles_and_changes_no_command() {
    use sslplan_planner::{ObstacleKind, Shape};
    let mut plain = Bench::free_play();
    plain.run_until(1.5);
    let mut watched = Bench::free_play();
    let (tap, feed) = tap::tap(4, 0.0);
    watched.live.set_tap(tap);
    let mut frames = Vec::new();
    for k in 1..=15 {
        watched.run_until(0.1 * f64::from(k));
        while let Some(f) = feed.try_recv() {
            frames.push(f.clone());
            feed.recycle(f);
        }
    }
    assert_eq!(plain.log, watched.log, "the tap changed a command");
    let cycles = watched.log.len();
    // Up to 4 frames wait in the channel between two reads: the rest are dropped.
    assert!(
        frames.len() >= 15 && frames.len() <= cycles,
        "{}",
        frames.len()
    );
    let last = frames.last().unwrap();
    assert_eq!(last.robots.len(), watched.live.world().robots.len());
    let ours = last.robots.iter().filter(|r| r.team == Team::Blue).count();
    assert_eq!(last.plans.len(), ours, "every robot of ours planned");
    let kind = |k: ObstacleKind| last.obstacles.iter().filter(|o| o.0 == k).count();
    assert_eq!(kind(ObstacleKind::FieldBorder), 1);
    for r in last.robots.iter().filter(|r| r.team == Team::Yellow) {
        let at = last.obstacles.iter().any(|(k, s)| {
            *k == ObstacleKind::Opponent
                && matches!(s, Shape::Circle { center, .. } if (*center - r.pos).length() < 1e-9)
        });
        assert!(at, "no obstacle at opponent {}", r.id);
    }
    let s = watched.live.summary(watched.now);
    let v = s.view_frames.unwrap();
    assert_eq!(v.sent as usize, frames.len());
    assert_eq!(v.sent + v.dropped, cycles as u64);
}

/// The latency is the wait for the frame's cameras plus the cycle: with every camera's
/// packet arriving together there is no wait, and the latency is the cycle's busy time.
/// A frame one of whose two cameras stays away waits the merge wait, then cycles.
#[test]
fn the_latency_splits_into_the_wait_for_cameras_and_the_cycle() {
    let mut b = Bench::free_play();
    b.busy = 0.0007;
    b.run_until(1.0);
    let t = b.live.summary(b.now).timing;
    assert!(t.frame_wait.median_ms < 0.01, "{:?}", t.frame_wait);
    assert!(
        (t.cycle_time.median_ms - 0.7).abs() < 0.02,
        "{:?}",
        t.cycle_time
    );
    let sum = t.frame_wait.median_ms + t.cycle_time.median_ms;
    assert!((t.latency.median_ms - sum).abs() < 0.02, "{t:?}");

    // Only the first camera's packet of each frame from now on: both cameras are active,
    // so each frame waits the merge wait (1 ms) for the second.
    let mut cfg = RunConfig::new(Team::Blue);
    cfg.referee = None;
    let mut live = Live::new(&cfg);
    let mut cams = PeerSim::new(PeerSimConfig::new(Division::DivisionB));
    let mut now = 0.0;
    for k in 0..100 {
        let t_capture = 1000.0 + f64::from(k) * 0.01;
        let mut packets = cams.detection_packets();
        let all = k < 50;
        for p in packets.iter_mut().take(if all { 2 } else { 1 }) {
            if let Some(d) = p.detection.as_mut() {
                d.t_capture = t_capture;
                d.t_sent = t_capture;
            }
            live.on_vision(&p.encode_to_vec(), now);
        }
        let wake = if live.due(now) { now } else { live.wake_at() };
        live.cycle(wake);
        live.after_send(wake + 0.0007, true);
        cams.step(0.01);
        now += 0.01;
    }
    let t = live.summary(now).timing;
    // The frames of the second half waited the merge wait, then cycled for 0.7 ms.
    assert!(
        (t.frame_wait.max_ms - 1.0).abs() < 0.02,
        "{:?}",
        t.frame_wait
    );
    assert!((t.latency.max_ms - 1.7).abs() < 0.03, "{:?}", t.latency);
}
