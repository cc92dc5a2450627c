//! `sslplan sim serve`: the built-in simulator as a network peer.

use anyhow::{Context, Result};
use clap::{Args as ClapArgs, Subcommand, ValueEnum};
use sslplan_sim::realism::Realism;
use sslplan_ssl::net;
use sslplan_ssl::peer_sim::PeerSimConfig;
use sslplan_ssl::serve::{ServeConfig, Server};
use sslplan_trajectory::Compact;
use sslplan_world::Division;
use std::net::Ipv4Addr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// `sslplan sim ...`
#[derive(ClapArgs)]
pub struct SimArgs {
    #[command(subcommand)]
    command: SimCommand,
}

#[derive(Subcommand)]
enum SimCommand {
    /// Run the built-in simulator as a network peer: SSL-Vision out, simulation protocol
    /// (and grSim legacy commands) in.
    Serve(Args),
}

#[derive(Clone, Copy, ValueEnum)]
enum Div {
    A,
    B,
}

/// Options of `sim serve`.
#[derive(ClapArgs)]
pub struct Args {
    /// Division: field size and default team size (A: 12 x 9 m, 11 robots; B: 9 x 6 m, 6).
    #[arg(long, value_enum, default_value = "a")]
    division: Div,
    /// Robots per team (default 11 on A, 6 on B).
    #[arg(long)]
    robots: Option<u32>,
    /// Stop cleanly after this many seconds.
    #[arg(long)]
    duration: Option<f64>,
    /// Vision destination (multicast group or unicast address).
    #[arg(long, default_value = "224.5.23.2:10020")]
    vision: String,
    /// Interface multicast leaves through; loopback unless you name another one.
    #[arg(long, default_value = "127.0.0.1")]
    iface: Ipv4Addr,
    /// Multicast TTL.
    #[arg(long, default_value_t = 1)]
    ttl: u32,
    /// Address the command ports listen on.
    #[arg(long, default_value = "127.0.0.1")]
    bind: Ipv4Addr,
    /// Simulator control port.
    #[arg(long, default_value_t = net::SIM_CONTROL_PORT)]
    control_port: u16,
    /// Blue robot control port.
    #[arg(long, default_value_t = net::SIM_BLUE_PORT)]
    blue_port: u16,
    /// Yellow robot control port.
    #[arg(long, default_value_t = net::SIM_YELLOW_PORT)]
    yellow_port: u16,
    /// grSim legacy command port (0 to disable).
    #[arg(long, default_value_t = net::GRSIM_COMMAND_PORT)]
    grsim_port: u16,
    /// Realism profile: `ideal`, `realistic`, `realistic-seam` (see the README's table) or
    /// a JSON file of custom values. The default, `realistic`, has a real field's delays
    /// (40 ms of vision), which `run` compensates by default; against `ideal` (no delay) run
    /// `run --vision-delay 0 --command-delay 0`.
    #[arg(long, default_value = DEFAULT_REALISM)]
    realism: String,
    /// Vision frames per second (default the realism profile's).
    #[arg(long)]
    rate: Option<f64>,
    /// Number of cameras (1, 2 or 4; default the realism profile's).
    #[arg(long)]
    cameras: Option<u32>,
    /// Position noise of detections, standard deviation in metres (default the realism
    /// profile's).
    #[arg(long)]
    noise: Option<f64>,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the summary as JSON on stdout at the end.
    #[arg(long)]
    json: bool,
    /// Watch the simulated world in the browser (`sslplan view`'s page) on this address
    /// (default 127.0.0.1:8080).
    #[arg(long, num_args = 0..=1, default_missing_value = sslplan_view::DEFAULT_LISTEN)]
    view: Option<std::net::SocketAddr>,
}

/// `sim serve`'s profile without `--realism`: a real field's delays, the latency `run`
/// compensates by default, so that the demo works out of the box.
pub const DEFAULT_REALISM: &str = "realistic";

/// Runs `sim ...`.
pub fn run(a: SimArgs) -> Result<()> {
    match a.command {
        SimCommand::Serve(a) => serve(a),
    }
}

fn serve(a: Args) -> Result<()> {
    let division = match a.division {
        Div::A => Division::DivisionA,
        Div::B => Division::DivisionB,
    };
    let mut sim = PeerSimConfig::new(division);
    sim.realism = Realism::load(&a.realism)?;
    if let Some(n) = a.robots {
        anyhow::ensure!(n <= 16, "--robots must be at most 16 per team, got {n}");
        sim.robots_per_team = n;
    }
    if let Some(c) = a.cameras {
        anyhow::ensure!(
            matches!(c, 1 | 2 | 4),
            "--cameras must be 1, 2 or 4, got {c}"
        );
        sim.realism.cameras = c;
    }
    let noise = a.noise.unwrap_or(sim.realism.robot_pos_sigma_m);
    // SSL-Vision's noise is a few mm: 0.1 m is a stress test already.
    anyhow::ensure!(
        noise.is_finite() && (0.0..=0.1).contains(&noise),
        "--noise must be in [0, 0.1] m, got {}",
        Compact(noise)
    );
    let rate = a.rate.unwrap_or(sim.realism.vision_rate_hz);
    anyhow::ensure!(
        rate.is_finite() && rate > 0.0 && rate <= 1000.0,
        "--rate must be in (0, 1000] Hz, got {}",
        Compact(rate)
    );
    if let Some(d) = a.duration {
        anyhow::ensure!(
            d.is_finite() && d >= 0.0,
            "--duration must be >= 0 s, got {}",
            Compact(d)
        );
    }
    if a.noise.is_some() {
        sim.realism.robot_pos_sigma_m = noise;
        sim.realism.ball_pos_sigma_m = noise;
    }
    sim.seed = a.seed;
    let mut cfg = ServeConfig::new(sim);
    cfg.vision_addr = net::resolve(&a.vision, net::SIM_VISION_ADDR.port())?;
    cfg.vision_iface = a.iface;
    cfg.ttl = a.ttl;
    cfg.bind = a.bind;
    cfg.control_port = a.control_port;
    cfg.blue_port = a.blue_port;
    cfg.yellow_port = a.yellow_port;
    cfg.grsim_port = (a.grsim_port != 0).then_some(a.grsim_port);
    cfg.vision_rate = rate;
    cfg.duration = a.duration;
    let server = Server::bind(cfg).context("starting the simulator")?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let r = &sim.realism;
    eprintln!(
        "sim serve: realism {}: vision delay {:.0} ms, {} cameras, noise {:.1} mm, {:.0}% of \
         commands lost (run compensates {:.0} ms of vision delay by default)",
        a.realism,
        1e3 * r.total_delay_s(),
        r.cameras,
        1e3 * noise,
        100.0 * r.command_loss,
        1e3 * sslplan_ssl::runner::Latency::default().vision
    );
    eprintln!(
        "sim serve: {} robots per team, vision to {} via {} at {} Hz, control {}:{}, blue {}, yellow {}{}",
        sim.robots_per_team,
        cfg.vision_addr,
        cfg.vision_iface,
        cfg.vision_rate,
        cfg.bind,
        cfg.control_port,
        cfg.blue_port,
        cfg.yellow_port,
        cfg.grsim_port
            .map(|p| format!(", grSim commands {p}"))
            .unwrap_or_default()
    );
    let summary = match a.view {
        Some(addr) => {
            let mut view = crate::view::SimView::start(addr)?;
            server.run_observed(&stop, |sim| view.publish(sim))
        }
        None => server.run(&stop),
    };
    eprintln!(
        "sim serve: {} frames, {:.1} s simulated, {} packets in ({} rejected), {} contacts, {} crashes",
        summary.frames,
        summary.sim_time,
        summary.packets_received,
        summary.packets_rejected,
        summary.contacts.contacts,
        summary.contacts.crashes
    );
    if a.json {
        crate::output::outln!("{}", serde_json::to_string_pretty(&summary)?);
    }
    Ok(())
}
