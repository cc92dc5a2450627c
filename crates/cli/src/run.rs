//! `sslplan run`: the AI against a simulator or real robots.

use anyhow::{Context, Result};
use clap::{Args as ClapArgs, ValueEnum};
use sslplan_ssl::control::parse_targets;
use sslplan_ssl::net;
use sslplan_ssl::runner::{
    self, default_port, Latency, Protocol, Report, RunConfig, Status, Targets,
};
use sslplan_world::Team;
use std::io::Write;
use std::net::Ipv4Addr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Clone, Copy, ValueEnum)]
enum TeamArg {
    Blue,
    Yellow,
}

#[derive(Clone, Copy, ValueEnum)]
enum ProtocolArg {
    /// SSL simulation protocol (grSim, ER-Force simulator, sslplan sim serve).
    SslSim,
    /// grSim's legacy command packets (port 20011).
    Grsim,
}

/// The live loop's latency calibration (README, "Latency"), shared by `run` and
/// `evaluate --loop closed`.
#[derive(ClapArgs, Debug, Clone, Copy)]
pub struct LatencyArgs {
    /// Vision latency (s): from a frame's capture to its arrival here. The filter places
    /// every frame this long before its arrival, whatever the camera's clock.
    #[arg(long, default_value_t = Latency::default().vision)]
    pub vision_delay: f64,
    /// Command latency (s): from sending a command to the robot driving it. Plans start
    /// from the world predicted this far ahead (our robots by the commands sent).
    #[arg(long, default_value_t = Latency::default().command)]
    pub command_delay: f64,
}

impl LatencyArgs {
    /// The checked latency.
    pub fn latency(&self) -> Result<Latency> {
        let l = Latency {
            vision: self.vision_delay,
            command: self.command_delay,
        };
        l.validate()
            .map_err(|e| anyhow::anyhow!("--vision-delay / --command-delay: {e}"))?;
        Ok(l)
    }

    /// Whether both are their defaults.
    pub fn is_default(&self) -> bool {
        let d = Latency::default();
        self.vision_delay == d.vision && self.command_delay == d.command
    }
}

/// Options of `run`.
#[derive(ClapArgs)]
pub struct Args {
    /// Our team.
    #[arg(long, value_enum)]
    team: TeamArg,
    /// Vision address (224.5.23.2:10006 for SSL-Vision, 10020 for simulators).
    #[arg(long, default_value = "224.5.23.2:10020")]
    vision: String,
    /// Referee address, or `none` for free play. With a referee, robots stay halted until
    /// its first valid packet.
    #[arg(long, default_value = "224.5.23.1:10003")]
    referee: String,
    /// Seconds without a referee packet after which robots fall back to STOP.
    #[arg(long, default_value_t = 1.0)]
    referee_silence: f64,
    /// Obey only the game controller with this source identifier (default: the first seen).
    #[arg(long)]
    referee_source: Option<String>,
    /// Interface to receive multicast on (loopback unless you name another one).
    #[arg(long, default_value = "127.0.0.1")]
    iface: Ipv4Addr,
    /// Simulator HOST[:PORT] for robot commands (port default: 10301 blue / 10302 yellow,
    /// 20011 with --protocol grsim).
    #[arg(long, default_value = "127.0.0.1")]
    sim: String,
    /// Command protocol.
    #[arg(long, value_enum, default_value = "ssl-sim")]
    protocol: ProtocolArg,
    /// Targets: a JSON file {"id": {"x": m, "y": m, "orientation": rad}, ...} or the demo
    /// `rows` (every robot to a row on the far side of the center line from the team's
    /// centroid, so that two teams cross wherever they start).
    #[arg(long, default_value = "rows")]
    targets: String,
    /// Stop cleanly after this many seconds.
    #[arg(long)]
    duration: Option<f64>,
    /// Write the summary as JSON to this file (`-` for stdout).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Loop period in seconds.
    #[arg(long, default_value_t = 0.01)]
    period: f64,
    /// No live status line (warnings are still printed).
    #[arg(long)]
    quiet: bool,
    /// Fail (exit non-zero, after stopping the robots and writing the summary) when no
    /// usable vision frame arrives within the first 2 s.
    #[arg(long)]
    require_vision: bool,
    /// Watch the filtered world and our plans (trajectories, destinations, obstacles) in
    /// the browser (`sslplan view`'s page) on this address (default 127.0.0.1:8080). The
    /// loop never waits for the page.
    #[arg(long, num_args = 0..=1, default_missing_value = sslplan_view::DEFAULT_LISTEN)]
    view: Option<std::net::SocketAddr>,
    /// Latency calibration.
    #[command(flatten)]
    latency: LatencyArgs,
    /// Frames a second sent to the view's pages at most (1 to 60): fewer frames, less work
    /// for the browser. The view's threads run at nice 10, below the loop.
    #[arg(long, default_value_t = sslplan_view::hub::SEND_RATE_HZ)]
    view_rate: f64,
    /// Run the control loop's thread at real-time priority (SCHED_FIFO, 1 to 99; default
    /// 10) so that other programs on the machine (a browser showing the view, a build) do
    /// not delay it. Needs root or CAP_SYS_NICE; without it a warning, normal priority.
    #[arg(long, num_args = 0..=1, default_missing_value = "10")]
    realtime: Option<i32>,
}

/// Nice value of the view's threads under `run --view`: below the control loop.
const VIEW_NICE: i32 = 10;

/// The live status line.
fn status_line(s: &Status) -> String {
    let why = match s.reason.explain() {
        "" => String::new(),
        r => format!(" ({r})"),
    };
    let lost = if s.vision_lost {
        " | NO VISION: braking"
    } else {
        ""
    };
    let errors = match (&s.sim_error_code, s.sim_errors) {
        (Some(code), n) if n > 0 => format!(" | sim errors {n} ({code})"),
        _ => String::new(),
    };
    let rows = match s.rows {
        Some(r) => format!(" | rows at x {:+.1} m (from {:+.1})", r.x, r.centroid_x),
        None => String::new(),
    };
    format!(
        "{:5.0} vision pkt/s | {:2} robots seen | {:2}/{:2} at target{rows} | loop {:.2} ms (max {:.2}) | {}{why}{lost}{errors}   ",
        s.vision_rate, s.robots_seen, s.reached, s.controlled, s.loop_ms, s.loop_max_ms, s.referee
    )
}

/// Runs `run`.
pub fn run(a: Args) -> Result<()> {
    let team = match a.team {
        TeamArg::Blue => Team::Blue,
        TeamArg::Yellow => Team::Yellow,
    };
    let protocol = match a.protocol {
        ProtocolArg::SslSim => Protocol::SslSim,
        ProtocolArg::Grsim => Protocol::GrSim,
    };
    let mut cfg = RunConfig::new(team);
    cfg.protocol = protocol;
    cfg.vision = net::resolve(&a.vision, net::SIM_VISION_ADDR.port())?;
    cfg.referee = if a.referee == "none" {
        None
    } else {
        Some(net::resolve(&a.referee, net::REFEREE_ADDR.port())?)
    };
    cfg.iface = a.iface;
    cfg.referee_silence = a.referee_silence;
    cfg.referee_source = a.referee_source;
    cfg.require_vision = a.require_vision;
    cfg.sim = net::resolve(&a.sim, default_port(team, protocol))?;
    cfg.period = a.period;
    a.latency.latency()?.apply(&mut cfg);
    if let Some(p) = a.realtime {
        let (lo, hi) = sslplan_ssl::sched::RT_PRIORITY_RANGE;
        anyhow::ensure!(
            (lo..=hi).contains(&p),
            "--realtime priority must be in {lo}..={hi}, got {p}"
        );
    }
    cfg.realtime = a.realtime;
    let rate = a.view_rate;
    anyhow::ensure!(
        rate.is_finite() && (1.0..=sslplan_view::hub::SEND_RATE_HZ).contains(&rate),
        "--view-rate must be in 1..=60 frames a second, got {}",
        // Huge values in exponent form, not hundreds of digits.
        if rate.abs() < 1e6 {
            rate.to_string()
        } else {
            format!("{rate:e}")
        }
    );
    if let Some(d) = a.duration {
        anyhow::ensure!(
            d.is_finite() && d >= 0.0,
            "--duration must be >= 0 s, got {d}"
        );
    }
    cfg.duration = a.duration;
    cfg.targets = if a.targets == "rows" {
        Targets::Rows
    } else {
        let text = std::fs::read_to_string(&a.targets)
            .with_context(|| format!("reading targets file {}", a.targets))?;
        Targets::Map(parse_targets(&text).map_err(anyhow::Error::msg)?)
    };
    // The summary's file is checked (and created) before the loop starts.
    let json_out = match &a.json {
        Some(p) => Some(crate::output::JsonOut::create(p, "--json file")?),
        None => None,
    };
    let stop = Arc::new(AtomicBool::new(false));
    {
        // SIGINT, SIGTERM and SIGHUP (ctrlc's `termination` feature): stop commands and the
        // summary, whoever ends the program.
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed))
            .context("installing the SIGINT/SIGTERM/SIGHUP handler")?;
    }
    if !a.quiet {
        eprintln!(
            "run: {:?} team, vision {} on {}, commands to {} ({:?})",
            team, cfg.vision, cfg.iface, cfg.sim, protocol
        );
    }
    // The view: the loop's tap, a thread converting its frames, the server.
    let mut view = None;
    let tap = match a.view {
        Some(addr) => {
            let options = sslplan_view::server::ServeOptions {
                nice: Some(VIEW_NICE),
                rate_hz: a.view_rate,
            };
            let server = crate::view::start_with(addr, crate::view::live_hello("run"), options)?;
            // Two frames in flight at most; at most twice the page's send rate.
            let (tap, feed) = sslplan_ssl::live::tap::tap(2, 0.5 / a.view_rate);
            let forward =
                sslplan_view::live::spawn_forward(feed, server.sink.clone(), Some(VIEW_NICE));
            view = Some((server, forward));
            Some(tap)
        }
        None => None,
    };
    let quiet = a.quiet;
    let summary = runner::run_with_tap(
        &cfg,
        &stop,
        |r| match r {
            Report::Status(s) if !quiet => {
                eprint!("\r{}", status_line(s));
                let _ = std::io::stderr().flush();
            }
            Report::Status(_) => {}
            Report::Warning(w) => eprintln!("\nrun: warning: {w}"),
        },
        tap,
    )?;
    if let Some((_server, forward)) = view {
        // The loop's tap is gone with the loop: the converter ends.
        let _ = forward.join();
    }
    if !quiet {
        let t = &summary.timing;
        eprintln!();
        eprintln!(
            "run: {}/{} at target over the last second, {} contacts, {} crashes; followed {} ({}): \
             frame period median {:.2} ms, loop period median {:.2} ms, jitter p99 {:.3} ms, \
             latency median {:.3} ms p99 {:.3} ms, {} deadline misses (our processing late)",
            summary.targets_reached,
            summary.robots_controlled,
            summary.contacts,
            summary.bot_crashes,
            t.paced_by,
            t.vision_source,
            t.frame_period.median_ms,
            t.loop_period.median_ms,
            t.loop_jitter.p99_ms,
            t.latency.median_ms,
            t.latency.p99_ms,
            summary.counters.deadline_misses
        );
        if let Some(r) = summary.rows {
            eprintln!(
                "run: rows: {} robots sent to x = {:+.2} m, the far side of the center line from \
                 the team's centroid at x = {:+.2} m",
                r.robots, r.x, r.centroid_x
            );
        }
    }
    if !quiet {
        let worst = |f: fn(&sslplan_ssl::live::settle::RobotEnd) -> Option<f64>| {
            summary
                .per_robot
                .iter()
                .filter_map(f)
                .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
        };
        if let (Some(spread), Some(error)) = (worst(|r| r.spread_filtered_m), worst(|r| r.error_m))
        {
            eprintln!(
                "run: over the last {:.0} s, largest position spread {:.1} mm (filter), {:.1} mm \
                 (detections, per camera); largest final distance to target {:.1} mm \
                 (per robot: `per_robot` in --json)",
                sslplan_ssl::live::settle::SETTLE_WINDOW,
                1e3 * spread,
                1e3 * worst(|r| r.spread_detections_m).unwrap_or(f64::NAN),
                1e3 * error
            );
        }
    }
    if let Some(out) = json_out {
        out.write(&serde_json::to_string_pretty(&summary)?)?;
    }
    if a.require_vision && summary.vision_missing {
        let why = summary.warnings.first().map_or("no vision", |w| w.as_str());
        anyhow::bail!("--require-vision: {why}");
    }
    Ok(())
}
