//! Replaying a trace: a playhead on the trace's timeline that moves with the wall clock
//! times the speed, controlled from the page (play, pause, step, speed, seek).

use crate::convert::frame_of;
use crate::frame::{Control, Frame, Hello, Message, Timeline, FORMAT_VERSION};
use crate::hub::FrameSink;
use sslplan_sim::trace::TraceLine;
use sslplan_world::Field;
use std::time::{Duration, Instant};

/// Slowest and fastest replay speed.
pub const SPEED_RANGE: (f64, f64) = (0.05, 20.0);
/// Gap shown between two runs on the timeline (s).
const RUN_GAP: f64 = 0.5;

/// Where a replay is.
#[derive(Debug, Clone, PartialEq)]
pub struct Player {
    /// Per trace line: its time on the timeline (s; runs one after the other).
    clock: Vec<f64>,
    /// The playhead (s on the timeline).
    head: f64,
    /// Playing or paused.
    pub playing: bool,
    /// Speed (1 = real time).
    pub speed: f64,
}

impl Player {
    /// A paused-at-start player, playing, over `lines` (in file order).
    pub fn new(lines: &[TraceLine]) -> Player {
        let mut clock = Vec::with_capacity(lines.len());
        let mut prev: Option<&TraceLine> = None;
        for l in lines {
            let t = match (prev, clock.last()) {
                (Some(p), Some(&c)) if p.run == l.run => c + (l.t - p.t).max(0.0),
                (Some(_), Some(&c)) => c + RUN_GAP,
                _ => 0.0,
            };
            clock.push(t);
            prev = Some(l);
        }
        Player {
            clock,
            head: 0.0,
            playing: true,
            speed: 1.0,
        }
    }

    /// The line shown: the last whose timeline time is at or before the playhead.
    pub fn index(&self) -> usize {
        self.clock
            .partition_point(|&c| c <= self.head + 1e-9)
            .saturating_sub(1)
    }

    /// Moves the playhead by `wall` seconds of wall clock when playing; at the end the
    /// replay pauses.
    pub fn advance(&mut self, wall: f64) {
        if !self.playing || !wall.is_finite() {
            return;
        }
        let end = self.clock.last().copied().unwrap_or(0.0);
        self.head = (self.head + wall.max(0.0) * self.speed).min(end);
        if self.head >= end {
            self.playing = false;
        }
    }

    /// Acts on a control from the page.
    pub fn control(&mut self, c: Control) {
        let last = self.clock.len().saturating_sub(1);
        let go =
            |p: &mut Player, i: usize| p.head = p.clock.get(i.min(last)).copied().unwrap_or(0.0);
        match c {
            Control::Play => {
                if self.index() >= last {
                    go(self, 0);
                }
                self.playing = true;
            }
            Control::Pause => self.playing = false,
            Control::Step { n } => {
                self.playing = false;
                let i = (self.index() as i64)
                    .saturating_add(n)
                    .clamp(0, last as i64);
                go(self, i as usize);
            }
            Control::Speed { x } if x.is_finite() => {
                self.speed = x.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
            }
            Control::Seek { index } => go(self, index),
            _ => {}
        }
    }
}

/// The hello of a replay of `lines`.
pub fn hello(lines: &[TraceLine]) -> Message {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        if runs.last().is_none_or(|&(r, _)| r != l.run) {
            runs.push((l.run, i));
        }
    }
    Message::Hello(Hello {
        version: FORMAT_VERSION,
        source: "replay".into(),
        timeline: Some(Timeline {
            frames: lines.len(),
            runs,
        }),
    })
}

/// The field of line `i`: the latest one given at or before it in its run (version 2
/// traces), else `default`.
fn field_at(lines: &[TraceLine], i: usize, default: Field) -> Field {
    let run = lines[i].run;
    lines[..=i]
        .iter()
        .rev()
        .take_while(|l| l.run == run)
        .find_map(|l| l.field)
        .unwrap_or(default)
}

/// The frame shown for the player's position; events of every line passed since `from`
/// (exclusive) are included, so that none is skipped when frames are.
pub fn frame_at(lines: &[TraceLine], from: Option<usize>, p: &Player) -> Frame {
    let i = p.index();
    let mut f = frame_of(&lines[i], i);
    if let Some(from) = from.filter(|&k| k < i) {
        f.events = (from + 1..i)
            .flat_map(|k| frame_of(&lines[k], k).events)
            .chain(f.events)
            .collect();
    }
    f.playing = p.playing;
    f.speed = p.speed;
    f
}

/// Plays `lines` (not empty) into `sink` at 60 frames a second, acting on `controls`,
/// until the server is gone. `default_field` is drawn for traces without a field.
pub fn play(
    lines: &[TraceLine],
    sink: &FrameSink,
    controls: &std::sync::mpsc::Receiver<Control>,
    default_field: Field,
) {
    if lines.is_empty() {
        return;
    }
    let mut p = Player::new(lines);
    let mut shown: Option<usize> = None;
    let mut last = Instant::now();
    // Twice the send rate, so that the hub finds a fresh frame at each of its ticks.
    let period = Duration::from_secs_f64(0.5 / crate::hub::SEND_RATE_HZ);
    let mut next = last + period;
    let mut resend = 0u32;
    loop {
        loop {
            match controls.try_recv() {
                Ok(c) => {
                    p.control(c);
                    shown = None;
                }
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => return,
            }
        }
        let now = Instant::now();
        p.advance((now - last).as_secs_f64());
        last = now;
        let i = p.index();
        // A paused replay still sends its frame now and then (its state for the page).
        resend += 1;
        if shown != Some(i) || resend >= 30 {
            sink.set_field(field_at(lines, i, default_field));
            let moved_on = shown.filter(|&s| s < i && p.playing);
            if sink.publish(frame_at(lines, moved_on, &p)) {
                shown = Some(i);
                resend = 0;
            }
        }
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        next = (next + period).max(now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(run: usize, t: f64) -> TraceLine {
        serde_json::from_str(&format!(
            r#"{{"run":{run},"t":{t},"robots":[],"ball":null}}"#
        ))
        .unwrap()
    }

    /// Two runs of 11 lines, 10 ms apart: run 1 starts 0.5 s after run 0 ends.
    fn two_runs() -> Vec<TraceLine> {
        (0..2)
            .flat_map(|r| (0..=10).map(move |k| line(r, k as f64 * 0.01)))
            .collect()
    }

    #[test]
    fn the_playhead_follows_the_wall_clock_times_the_speed() {
        let lines = two_runs();
        let mut p = Player::new(&lines);
        assert_eq!(p.index(), 0);
        p.advance(0.05);
        assert_eq!(p.index(), 5);
        p.control(Control::Speed { x: 2.0 });
        p.advance(0.025);
        assert_eq!(p.index(), 10);
        // Run 0 ends at 0.1 s on the timeline, run 1 starts at 0.6 s.
        p.advance(0.2);
        assert_eq!(p.index(), 10);
        p.advance(0.05);
        assert_eq!(p.index(), 11);
        p.advance(100.0);
        assert_eq!(p.index(), 21);
        assert!(!p.playing, "the end pauses");
        p.control(Control::Play);
        assert_eq!(p.index(), 0, "play at the end starts over");
    }

    #[test]
    fn controls_step_seek_and_clamp() {
        let lines = two_runs();
        let mut p = Player::new(&lines);
        p.control(Control::Seek { index: 15 });
        assert_eq!(p.index(), 15);
        p.control(Control::Step { n: -3 });
        assert_eq!(p.index(), 12);
        assert!(!p.playing, "stepping pauses");
        p.advance(1.0);
        assert_eq!(p.index(), 12);
        p.control(Control::Step { n: -100 });
        assert_eq!(p.index(), 0);
        p.control(Control::Seek { index: 1000 });
        assert_eq!(p.index(), 21);
        p.control(Control::Speed { x: f64::NAN });
        assert_eq!(p.speed, 1.0);
        p.control(Control::Speed { x: 1e9 });
        assert_eq!(p.speed, SPEED_RANGE.1);
    }

    #[test]
    fn the_timeline_names_each_runs_first_frame() {
        let Message::Hello(h) = hello(&two_runs()) else {
            panic!("not a hello")
        };
        let tl = h.timeline.unwrap();
        assert_eq!(tl.frames, 22);
        assert_eq!(tl.runs, vec![(0, 0), (1, 11)]);
    }
}
