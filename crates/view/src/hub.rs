//! Between the producers of frames and the pages: a [`FrameSink`] that never makes a
//! producer wait (a bounded channel; a full channel drops the frame), and the hub task that
//! sends at most [`SEND_RATE_HZ`] frames a second to every page, each page on its own
//! bounded ring so that a slow page loses frames instead of holding anyone up.

use crate::frame::{Frame, Message};
use crate::heatmap::{heatmap_of, HEATMAP_RATE_HZ};
use sslplan_passing::Score;
use sslplan_world::Field;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::{broadcast, mpsc, watch};

/// Frames a second sent to the pages at most (the rest are merged: the newest frame is
/// sent, with the events of those left out).
pub const SEND_RATE_HZ: f64 = 60.0;
/// Frames a producer may be ahead of the hub before frames are dropped.
pub const SINK_CAPACITY: usize = 8;
/// Messages a page may be behind before it loses the oldest.
pub const PAGE_CAPACITY: usize = 8;
/// Most events one frame carries (older ones of merged frames are dropped).
pub const MAX_EVENTS: usize = 64;

/// A message ready to send: the JSON text and its raw-deflate compression.
#[derive(Debug)]
pub struct Packet {
    /// The message as JSON.
    pub text: String,
    /// The same text compressed with raw deflate (what the page asks for).
    pub deflated: Vec<u8>,
}

impl Packet {
    /// Serializes and compresses `msg`.
    pub fn of(msg: &Message) -> Packet {
        use std::io::Write;
        let text = msg.to_json();
        let mut z = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::fast());
        // Writing into a Vec cannot fail.
        let deflated = match z.write_all(text.as_bytes()) {
            Ok(()) => z.finish().unwrap_or_default(),
            Err(_) => Vec::new(),
        };
        Packet { text, deflated }
    }
}

/// What the page asked for that the server itself handles.
#[derive(Debug, Default)]
pub struct Settings {
    /// Live evaluation in real time (`true`) or as fast as computed.
    pub realtime: AtomicBool,
    /// Pass rating layer.
    pub heatmap: Mutex<Option<Score>>,
}

/// The producer's end: publish a frame per cycle; never blocks.
#[derive(Debug, Clone)]
pub struct FrameSink {
    frames: mpsc::Sender<Frame>,
    field: Arc<watch::Sender<Option<Field>>>,
    dropped: Arc<AtomicU64>,
    settings: Arc<Settings>,
}

impl FrameSink {
    /// Hands `frame` to the server; `false` (and the frame dropped) when the server is
    /// behind or gone. Never waits.
    pub fn publish(&self, frame: Frame) -> bool {
        let ok = self.frames.try_send(frame).is_ok();
        if !ok {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
        ok
    }

    /// Sets the field geometry the pages draw (sent when it changes).
    pub fn set_field(&self, field: Field) {
        self.field.send_if_modified(|f| {
            let changed = *f != Some(field);
            *f = Some(field);
            changed
        });
    }

    /// Frames dropped so far because the server was behind.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    /// Whether the page asked for real time (live evaluation).
    pub fn realtime(&self) -> bool {
        self.settings.realtime.load(Ordering::Relaxed)
    }
}

/// What a page gets on connecting, and the stream after that.
#[derive(Debug)]
pub struct Hub {
    /// Every message sent, for the pages' tasks to subscribe to.
    pub stream: broadcast::Sender<Arc<Packet>>,
    /// The hello, the field and the last frame, for a page that connects later.
    pub latest: Mutex<Latest>,
    /// Shared settings.
    pub settings: Arc<Settings>,
}

/// What a page that connects gets first.
#[derive(Debug)]
pub struct Latest {
    /// The hello.
    pub hello: Arc<Packet>,
    /// The field, once known.
    pub field: Option<Arc<Packet>>,
    /// The last frame sent.
    pub frame: Option<Arc<Packet>>,
}

/// Which [`Latest`] slot a message updates.
#[derive(Debug, Clone, Copy)]
enum Slot {
    Field,
    Frame,
}

/// The sink, the hub, and the receiving ends the hub task consumes.
pub(crate) struct Wiring {
    pub sink: FrameSink,
    pub hub: Arc<Hub>,
    pub frames: mpsc::Receiver<Frame>,
    pub field: watch::Receiver<Option<Field>>,
}

/// Makes a sink and a hub whose first message is `hello`.
pub(crate) fn wire(hello: &Message) -> Wiring {
    let (tx, rx) = mpsc::channel(SINK_CAPACITY);
    let (field_tx, field_rx) = watch::channel(None);
    let settings = Arc::new(Settings::default());
    let hub = Arc::new(Hub {
        stream: broadcast::channel(PAGE_CAPACITY).0,
        latest: Mutex::new(Latest {
            hello: Arc::new(Packet::of(hello)),
            field: None,
            frame: None,
        }),
        settings: settings.clone(),
    });
    Wiring {
        sink: FrameSink {
            frames: tx,
            field: Arc::new(field_tx),
            dropped: Arc::new(AtomicU64::new(0)),
            settings,
        },
        hub,
        frames: rx,
        field: field_rx,
    }
}

impl Hub {
    /// Sends `msg` to every page; `slot` keeps it for pages that connect later.
    fn send(&self, msg: &Message, slot: Option<Slot>) {
        let p = Arc::new(Packet::of(msg));
        if let (Some(slot), Ok(mut l)) = (slot, self.latest.lock()) {
            match slot {
                Slot::Field => l.field = Some(p.clone()),
                Slot::Frame => l.frame = Some(p.clone()),
            }
        }
        // No page connected is no error.
        let _ = self.stream.send(p);
    }

    /// The messages a page that connects now gets first: hello, field, last frame.
    pub fn greeting(&self) -> Vec<Arc<Packet>> {
        match self.latest.lock() {
            Ok(l) => std::iter::once(l.hello.clone())
                .chain(l.field.clone())
                .chain(l.frame.clone())
                .collect(),
            Err(_) => Vec::new(),
        }
    }
}

/// The pages' frame rate for a requested `rate_hz`: within 1..=[`SEND_RATE_HZ`] (a bad
/// value is the default, [`SEND_RATE_HZ`]).
pub fn send_rate(rate_hz: f64) -> f64 {
    if rate_hz.is_finite() && rate_hz > 0.0 {
        rate_hz.clamp(1.0, SEND_RATE_HZ)
    } else {
        SEND_RATE_HZ
    }
}

/// The hub task: merges frames to at most [`send_rate`]`(rate_hz)` a second, sends field
/// changes and, when the layer is on, heatmaps at [`HEATMAP_RATE_HZ`]. Ends when every
/// sink is gone.
pub(crate) async fn run_hub(
    hub: Arc<Hub>,
    mut frames: mpsc::Receiver<Frame>,
    mut field: watch::Receiver<Option<Field>>,
    rate_hz: f64,
) {
    let rate = send_rate(rate_hz);
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / rate));
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let heat_every = (rate / HEATMAP_RATE_HZ).round().max(1.0) as u64;
    let mut pending: Option<Frame> = None;
    let mut current_field: Option<Field> = None;
    let mut last_heat: Option<(usize, Option<Score>)> = None;
    let mut ticks: u64 = 0;
    let mut field_open = true;
    loop {
        tokio::select! {
            f = frames.recv() => match f {
                Some(mut f) => {
                    if let Some(old) = pending.take() {
                        let mut ev = old.events;
                        ev.append(&mut f.events);
                        let extra = ev.len().saturating_sub(MAX_EVENTS);
                        ev.drain(..extra);
                        f.events = ev;
                    }
                    pending = Some(f);
                }
                None => break,
            },
            r = field.changed(), if field_open => match r {
                Ok(()) => {
                    current_field = *field.borrow_and_update();
                    if let Some(g) = current_field {
                        hub.send(&Message::Field(g), Some(Slot::Field));
                    }
                }
                Err(_) => field_open = false,
            },
            _ = tick.tick() => {
                ticks += 1;
                if let Some(f) = pending.take() {
                    hub.send(&Message::Frame(f.clone()), Some(Slot::Frame));
                    let score = hub.settings.heatmap.lock().map(|s| *s).unwrap_or(None);
                    let due = ticks % heat_every == 0 || last_heat.is_none_or(|(_, s)| s != score);
                    if let (Some(score), Some(g), true) = (score, current_field, due) {
                        if let Some(h) = heatmap_of(&f, &g, score) {
                            hub.send(&Message::Heatmap(h), None);
                        }
                    }
                    last_heat = Some((f.index, score));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{Hello, FORMAT_VERSION};

    fn frame(index: usize) -> Frame {
        Frame {
            index,
            run: 0,
            t: 0.0,
            robots: vec![],
            ball: None,
            events: vec![],
            playing: true,
            speed: 1.0,
            obstacles: vec![],
        }
    }

    /// With nobody reading, the sink takes `SINK_CAPACITY` frames and drops the rest at
    /// once (the producer never waits).
    #[test]
    fn a_full_sink_drops_instead_of_waiting() {
        let hello = Message::Hello(Hello {
            version: FORMAT_VERSION,
            source: "test".into(),
            timeline: None,
        });
        let w = wire(&hello);
        let taken = (0..SINK_CAPACITY + 5)
            .filter(|&i| w.sink.publish(frame(i)))
            .count();
        assert_eq!(taken, SINK_CAPACITY);
        assert_eq!(w.sink.dropped(), 5);
        // The hello is all a page would get so far.
        assert_eq!(w.hub.greeting().len(), 1);
        drop(w.frames);
        assert!(!w.sink.publish(frame(99)), "a gone server drops too");
    }

    /// Frames published faster than the send rate are merged into one whose events are
    /// all of theirs, in order.
    #[test]
    fn merged_frames_keep_every_event() {
        use crate::frame::EventFrame;
        use sslplan_world::Team;
        let hello = Message::Hello(Hello {
            version: FORMAT_VERSION,
            source: "test".into(),
            timeline: None,
        });
        let w = wire(&hello);
        let mut pages = w.hub.stream.subscribe();
        for i in 0..3 {
            let mut f = frame(i);
            f.events.push(EventFrame {
                crash: i == 1,
                pos: [i as f64, 0.0],
                robots: [(Team::Blue, 0), (Team::Yellow, i as u32)],
            });
            assert!(w.sink.publish(f));
        }
        let sink = w.sink;
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_time()
            .build()
            .unwrap();
        let got = rt.block_on(async move {
            let hub = tokio::spawn(run_hub(w.hub, w.frames, w.field, SEND_RATE_HZ));
            let p = pages.recv().await.unwrap();
            drop(sink);
            hub.await.unwrap();
            p
        });
        let Message::Frame(f) = serde_json::from_str(&got.text).unwrap() else {
            panic!("not a frame: {}", got.text)
        };
        assert_eq!(f.index, 2, "the newest frame is sent");
        let xs: Vec<f64> = f.events.iter().map(|e| e.pos[0]).collect();
        assert_eq!(xs, vec![0.0, 1.0, 2.0]);
        assert!(f.events[1].crash && !f.events[0].crash);
    }

    /// The pages' rate is capped at the default and at least 1 Hz; nonsense is the default.
    #[test]
    fn the_send_rate_is_capped() {
        assert_eq!(send_rate(30.0), 30.0);
        assert_eq!(send_rate(500.0), SEND_RATE_HZ);
        assert_eq!(send_rate(0.2), 1.0);
        for bad in [0.0, -5.0, f64::NAN, f64::INFINITY] {
            assert_eq!(send_rate(bad), SEND_RATE_HZ, "{bad}");
        }
    }

    #[test]
    fn packets_inflate_to_their_text() {
        use std::io::Read;
        let p = Packet::of(&Message::Frame(frame(3)));
        let mut text = String::new();
        flate2::read::DeflateDecoder::new(&p.deflated[..])
            .read_to_string(&mut text)
            .unwrap();
        assert_eq!(text, p.text);
        assert!(p.text.contains("\"index\":3"));
    }
}
