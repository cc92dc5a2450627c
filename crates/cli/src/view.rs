//! `sslplan view TRACE.jsonl`: replays an `sslplan evaluate --trace` file in the browser;
//! and the `--view [ADDR]` option of other commands, which starts the same server.

use anyhow::{bail, Context, Result};
use sslplan_sim::trace::read_trace;
use sslplan_view::frame::{Hello, Message, FORMAT_VERSION};
use sslplan_view::server::ServeOptions;
use sslplan_view::{replay, server, ViewServer};
use sslplan_world::{Division, Field};
use std::net::SocketAddr;
use std::path::PathBuf;

/// Most trace lines a replay loads (a `rows` run of 20 s has 2001).
const MAX_TRACE_LINES: usize = 2_000_000;

/// Arguments of `sslplan view`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The trace to replay (JSON lines of `sslplan evaluate --trace`).
    pub trace: PathBuf,
    /// Address to serve the page on; beyond loopback only when asked (with a warning).
    #[arg(long, default_value = server::DEFAULT_LISTEN)]
    pub listen: SocketAddr,
    /// Field drawn for traces that do not name theirs (version 1): division-a or division-b.
    #[arg(long, default_value = "division-a")]
    pub field: String,
}

/// Starts the view server on `listen` for `hello`, printing where to open it.
pub fn start(listen: SocketAddr, hello: Message) -> Result<ViewServer> {
    start_with(listen, hello, ServeOptions::default())
}

/// [`start`] with `options` (the pages' frame rate, the server threads' nice value).
pub fn start_with(listen: SocketAddr, hello: Message, options: ServeOptions) -> Result<ViewServer> {
    if server::is_public(&listen) {
        eprintln!(
            "sslplan: warning: the view on {listen} is reachable from other machines \
             (it has no authentication); use 127.0.0.1 to keep it local"
        );
    }
    let view = ViewServer::start_with(listen, hello, options)?;
    eprintln!("sslplan: field view at http://{}/", view.addr);
    Ok(view)
}

/// The hello of a live source.
pub fn live_hello(source: &str) -> Message {
    Message::Hello(Hello {
        version: FORMAT_VERSION,
        source: source.into(),
        timeline: None,
    })
}

/// Runs `sslplan view`.
pub fn run(args: Args) -> Result<()> {
    let field = match args.field.as_str() {
        "division-a" => Field::of(Division::DivisionA),
        "division-b" => Field::of(Division::DivisionB),
        other => bail!("--field must be division-a or division-b, got {other}"),
    };
    let file = std::fs::File::open(&args.trace)
        .with_context(|| format!("cannot open trace {}", args.trace.display()))?;
    let lines = read_trace(std::io::BufReader::new(file), MAX_TRACE_LINES)
        .with_context(|| format!("cannot load trace {}", args.trace.display()))?;
    if lines.is_empty() {
        bail!("trace {} has no lines", args.trace.display());
    }
    eprintln!(
        "sslplan: replaying {} ({} lines)",
        args.trace.display(),
        lines.len()
    );
    let view = start(args.listen, replay::hello(&lines))?;
    replay::play(&lines, &view.sink, &view.controls, field);
    Ok(())
}

/// `evaluate --view`: shows one run at a time as it is computed; the first run to start
/// while none is shown is the one shown, to its end.
pub struct EvalView {
    sink: sslplan_view::FrameSink,
    server: std::sync::Mutex<ViewServer>,
    viewed: std::sync::atomic::AtomicUsize,
    index: std::sync::atomic::AtomicUsize,
    last: std::sync::Mutex<std::time::Instant>,
    dt: f64,
}

const NONE: usize = usize::MAX;

impl EvalView {
    /// Starts the server on `listen` for an evaluation ticking every `dt` seconds.
    pub fn start(listen: SocketAddr, dt: f64) -> Result<EvalView> {
        let server = start(listen, live_hello("evaluate"))?;
        Ok(EvalView {
            sink: server.sink.clone(),
            server: std::sync::Mutex::new(server),
            viewed: NONE.into(),
            index: 0.into(),
            last: std::sync::Mutex::new(std::time::Instant::now()),
            dt,
        })
    }

    /// The observer of `sslplan_sim::eval::evaluate_observed`.
    pub fn observe(&self, run: usize, what: sslplan_sim::eval::Observed<'_, '_>) {
        use sslplan_sim::eval::Observed;
        use std::sync::atomic::Ordering::SeqCst;
        let sink = &self.sink;
        match what {
            Observed::Start(field) => {
                if self
                    .viewed
                    .compare_exchange(NONE, run, SeqCst, SeqCst)
                    .is_ok()
                {
                    sink.set_field(*field);
                }
            }
            Observed::Tick(v) if self.viewed.load(SeqCst) == run => {
                let realtime = sink.realtime();
                // As fast as computed, frames are built at most twice the send rate (and
                // whenever a contact happens, so that none is lost).
                let due = {
                    let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
                    let due = realtime
                        || !v.events.is_empty()
                        || last.elapsed().as_secs_f64() >= 0.5 / sslplan_view::hub::SEND_RATE_HZ;
                    if due {
                        *last = std::time::Instant::now();
                    }
                    due
                };
                if due {
                    let line = sslplan_sim::trace::TraceLine::of(run, v, None);
                    let i = self.index.fetch_add(1, SeqCst);
                    sink.publish(sslplan_view::convert::frame_of(&line, i));
                }
                if realtime {
                    std::thread::sleep(std::time::Duration::from_secs_f64(self.dt));
                }
            }
            Observed::Tick(_) => {}
            Observed::Done => {
                let _ = self.viewed.compare_exchange(run, NONE, SeqCst, SeqCst);
            }
        }
    }

    /// Keeps serving until the process is interrupted.
    pub fn linger(self) {
        let server = self.server.into_inner().unwrap_or_else(|e| e.into_inner());
        eprintln!(
            "sslplan: evaluation done; the view stays at http://{}/ (Ctrl-C to end)",
            server.addr
        );
        server.wait();
    }
}

/// `sim serve --view`: the simulator's ground truth, one frame per simulated frame.
pub struct SimView {
    server: ViewServer,
    index: usize,
    contacts_seen: usize,
}

impl SimView {
    /// Starts the server on `listen`.
    pub fn start(listen: SocketAddr) -> Result<SimView> {
        Ok(SimView {
            server: start(listen, live_hello("sim"))?,
            index: 0,
            contacts_seen: 0,
        })
    }

    /// Publishes the world now (called once per simulated frame; never blocks).
    pub fn publish(&mut self, sim: &sslplan_ssl::peer_sim::PeerSim) {
        use sslplan_view::frame::{point, round_to, EventFrame, Frame, RobotFrame};
        let sink = &self.server.sink;
        sink.set_field(*sim.field());
        let at = |(team, id): (sslplan_world::Team, u32)| {
            sim.robots
                .iter()
                .find(|r| r.team == team && r.id == id)
                .map(|r| r.pos)
        };
        let events: Vec<EventFrame> = sim.contact_log
            [self.contacts_seen.min(sim.contact_log.len())..]
            .iter()
            .filter_map(|e| {
                let (a, b) = (at(e.robots[0])?, at(e.robots[1])?);
                Some(EventFrame {
                    crash: e.closing_speed > sslplan_ssl::peer_sim::CRASH_SPEED,
                    pos: point(0.5 * (a + b), 3),
                    robots: e.robots,
                })
            })
            .collect();
        self.contacts_seen = sim.contact_log.len();
        let frame = Frame {
            index: self.index,
            run: 0,
            t: round_to(sim.time, 4),
            robots: sim
                .robots
                .iter()
                .filter(|r| r.present)
                .map(|r| RobotFrame::rounded((r.team, r.id), r.pos, r.orientation, r.vel, None))
                .collect(),
            ball: Some(point(sim.ball_pos, 3)),
            events,
            playing: true,
            speed: 1.0,
            // The simulator's ground truth has no planner, so no obstacles.
            obstacles: vec![],
        };
        self.index += 1;
        sink.publish(frame);
    }
}
