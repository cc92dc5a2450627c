//! The serve loop on an injected clock: when the delayed vision packets leave. Every time is
//! the injected clock's, so nothing depends on the machine's load.

use super::*;
use crate::wire::decode_vision;
use sslplan_world::Division;
use std::sync::{Arc, Mutex};

/// A clock that jumps to each wake-up time at once.
struct JumpClock {
    now: Arc<Mutex<f64>>,
}

impl Clock for JumpClock {
    fn now(&mut self) -> f64 {
        *self.now.lock().unwrap()
    }

    fn sleep_until(&mut self, t: f64) {
        let mut now = self.now.lock().unwrap();
        *now = now.max(t);
    }
}

/// Everything the loop published, each with the clock's time at the send.
type Sent = Arc<Mutex<Vec<(f64, Vec<u8>)>>>;

/// A server on free ports of loopback whose vision is recorded on `clock`'s time.
fn server(rate: f64, delay: f64, duration: f64) -> (Server, JumpClock, Sent) {
    let mut sim = PeerSimConfig::new(Division::DivisionB);
    sim.realism.vision_delay_s = delay * 0.75;
    sim.realism.processing_delay_s = delay * 0.25;
    let mut cfg = ServeConfig::new(sim);
    (cfg.control_port, cfg.blue_port, cfg.yellow_port) = (0, 0, 0);
    cfg.grsim_port = None;
    cfg.vision_rate = rate;
    cfg.duration = Some(duration);
    let mut server = Server::bind(cfg).expect("binds on loopback");
    let now = Arc::new(Mutex::new(0.0));
    let sent: Sent = Arc::default();
    let (t, log) = (now.clone(), sent.clone());
    server.vision = Box::new(move |b: &[u8]| {
        let at = *t.lock().unwrap();
        log.lock().unwrap().push((at, b.to_vec()));
    });
    (server, JumpClock { now }, sent)
}

/// Runs the loop and checks every detection packet against its frame: sent `delay / speed`
/// (s) after the frame within 1 ms, and every frame due before the end sent on all cameras.
fn check(rate: f64, delay: f64, speed: f64) {
    let duration = 1.0;
    let (mut server, mut clock, sent) = server(rate, delay, duration);
    server.sim.speed = speed;
    let cameras = server.sim.config().realism.cameras as usize;
    let stop = AtomicBool::new(false);
    // The clock's time of every frame, by the simulated time it captured.
    let frames: Arc<Mutex<Vec<(f64, f64)>>> = Arc::default();
    let (f, t) = (frames.clone(), clock.now.clone());
    let out = server.run_clocked(
        &stop,
        move |sim| f.lock().unwrap().push((*t.lock().unwrap(), sim.time)),
        &mut clock,
    );
    let frames = frames.lock().unwrap().clone();
    assert_eq!(out.frames as usize, frames.len());
    assert_eq!(out.late_frames, 0);
    assert!(
        frames.len() as f64 >= rate * duration - 1.0,
        "{} frames",
        frames.len()
    );
    let wait = delay / speed;
    let mut per_frame = vec![0usize; frames.len()];
    for (at, bytes) in sent.lock().unwrap().iter() {
        let Some(d) = decode_vision(bytes).unwrap().detection else {
            continue;
        };
        // The frame of this capture (the wire carries its time as f64: exact).
        let k = frames
            .iter()
            .position(|&(_, t)| t == d.t_capture)
            .expect("a frame of the loop");
        per_frame[k] += 1;
        let late = at - (frames[k].0 + wait);
        assert!(
            (-1e-9..=1e-3).contains(&late),
            "rate {rate} Hz, delay {delay} s, speed {speed}: frame at {:.4} s sent at {at:.4} s, \
             {:.2} ms after its due time",
            frames[k].0,
            late * 1e3
        );
    }
    for (k, &(t, _)) in frames.iter().enumerate() {
        if t + wait < duration - 1e-9 {
            assert_eq!(per_frame[k], cameras, "frame {k} at {t:.4} s");
        }
    }
}

#[test]
fn delayed_frames_leave_at_their_due_time_not_at_a_later_frame() {
    // The realistic profile (40 ms at 60 Hz: 2.4 periods), delays off the frame grid, none.
    check(60.0, 0.040, 1.0);
    check(100.0, 0.0123, 1.0);
    check(75.0, 0.0071, 1.0);
    check(60.0, 0.0, 1.0);
}

#[test]
fn delays_run_with_the_simulation_speed() {
    // Twice as fast: the simulated 40 ms pass in 20 ms of the clock.
    check(60.0, 0.040, 2.0);
    check(100.0, 0.025, 0.5);
}
