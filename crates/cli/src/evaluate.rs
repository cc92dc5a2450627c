//! `sslplan evaluate`: the paper's benchmarks (section 2.7) on the built-in simulator.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sslplan_sim::eval::{Observed, Summary};
use sslplan_sim::{EvalOptions, ScenarioSource};
use std::io::{BufWriter, Write};
use std::path::PathBuf;

use crate::output::{self, OutputFile};

/// Arguments of `sslplan evaluate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// `random` (the paper's 1000 crowded constellations), `wall` (figure 5), `rows` (16 vs
    /// 16 robots crossing into rows) or the path of a scenario JSON file.
    #[arg(long, default_value = "random")]
    pub scenario: String,
    /// Number of runs (default: 1000 for random, 1 otherwise). Run r uses seed S + r.
    #[arg(long)]
    pub runs: Option<usize>,
    /// Base seed S.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads for runs (and for the robots of a team within a tick); default all
    /// cores.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write the summary as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write JSON lines, one per tick of every run, to this file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Write the paper's figures 2 to 5 as PNG files into this directory.
    #[arg(long)]
    pub figures: Option<PathBuf>,
    /// Measurement noise: standard deviation of the measured position per axis (m).
    #[arg(long, default_value_t = 0.0)]
    pub noise_pos: f64,
    /// Measurement noise: standard deviation of the measured velocity per axis (m/s).
    #[arg(long, default_value_t = 0.0)]
    pub noise_vel: f64,
    /// Execute every plan one tick (10 ms) late.
    #[arg(long)]
    pub delay: bool,
    /// Intermediate destinations: systematic (the paper's default) or random.
    #[arg(long, default_value = "systematic")]
    pub sampling: String,
    /// Override the time limit of every run (s).
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Apply the planner's safety verdict (reduced speed, emergency brake) as a robot would.
    /// This is the default now; the flag is kept for older command lines.
    #[arg(long, conflicts_with = "no_safety")]
    pub apply_safety: bool,
    /// Ignore the planner's safety verdict: robots follow the planned trajectory exactly,
    /// as the paper's evaluation assumes.
    #[arg(long)]
    pub no_safety: bool,
    /// Use the priority map (section 2.6): robots neglect our robots of lower id. Off by
    /// default (every robot avoids every other one).
    #[arg(long)]
    pub priority_map: bool,
    /// Opponents' motion model: acceleration (m/s^2); default the planner's (1).
    #[arg(long)]
    pub opponent_acc: Option<f64>,
    /// Opponents' motion model: horizon after which the predicted circle stops moving and
    /// growing for a resting opponent (s); default the planner's (0.1).
    #[arg(long)]
    pub opponent_horizon: Option<f64>,
    /// Opponents' motion model: horizon of an opponent moving at 1 m/s or faster (s; slower
    /// ones in proportion between this and --opponent-horizon); default 0.5.
    #[arg(long)]
    pub opponent_moving_horizon: Option<f64>,
    /// Opponents' motion model: extra radius per speed of the opponent (m per m/s); default 0.
    #[arg(long)]
    pub opponent_speed_margin: Option<f64>,
    /// Constant margin around our planner-controlled robots' trajectories (m); default 0.03.
    #[arg(long)]
    pub own_margin: Option<f64>,
    /// How far the robot's center keeps inside the field lines (m); negative lets robots
    /// into the run-off area. Default 0.09 (the robot radius: the whole robot stays on the
    /// field).
    #[arg(long, allow_hyphen_values = true)]
    pub border_margin: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Watch the runs in the browser as they are computed (`sslplan view`'s page), on this
    /// address (default 127.0.0.1:8080); the view stays open after the evaluation.
    #[arg(long, num_args = 0..=1, default_missing_value = sslplan_view::DEFAULT_LISTEN)]
    pub view: Option<std::net::SocketAddr>,
    /// `ideal`: robots follow their plans exactly (the paper's evaluation); `closed`: the
    /// control stack of `sslplan run` without the network (simulated cameras, vision
    /// filter, team planner, trajectory follower, velocity commands, robot dynamics).
    #[arg(long = "loop", value_enum, default_value = "ideal")]
    pub loop_kind: LoopKind,
    /// Realism profile of the closed loop: `ideal`, `realistic`, `realistic-seam` or a
    /// JSON file (see the README); default `ideal`.
    #[arg(long)]
    pub realism: Option<String>,
    /// The closed loop's latency calibration, as `run`'s.
    #[command(flatten)]
    pub latency: crate::run::LatencyArgs,
}

/// Which loop `evaluate` runs.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopKind {
    /// Plans executed exactly.
    Ideal,
    /// The control stack that plays.
    Closed,
}

/// A target of one table row: its text and, where it can be decided from the summary,
/// whether it is met. Planning-time targets are decided on the planning thread's CPU time,
/// which other processes on a busy machine do not inflate.
#[derive(Clone, Copy)]
struct Target {
    text: &'static str,
    met: Option<fn(&Summary) -> bool>,
}

const NO_TARGET: Target = Target {
    text: "-",
    met: None,
};

const fn target(text: &'static str, met: fn(&Summary) -> bool) -> Target {
    Target {
        text,
        met: Some(met),
    }
}

const fn report(text: &'static str) -> Target {
    Target { text, met: None }
}

/// What the paper (and the issue, for the paper's implementation on this machine) reports.
struct Reference {
    paper: [&'static str; 6],
    paper_impl: [&'static str; 6],
    target: [Target; 6],
}

fn reference(name: &str) -> Reference {
    // Rows: reached, reach time, avg ms, avg of run max, contacts, wall clock.
    match name {
        "random" => Reference {
            paper: ["always", "5.7 / 6.9 / 14", "0.3", "3.6", "-", "-"],
            paper_impl: ["1000/1000", "4.35 / 4.75 / 6.16", "1.01", "7.2", "0", "499"],
            target: [
                target("all", |s| s.reached == s.runs),
                target("avg <= 4.75, max <= 7", |s| {
                    s.reach_time_s
                        .is_some_and(|r| r.avg <= 4.75 && r.max <= 7.0)
                }),
                target("CPU <= 0.1", |s| s.planning_cpu_ms.avg <= 0.1),
                target("CPU <= 0.5", |s| s.planning_cpu_ms.avg_of_run_max <= 0.5),
                target("0", |s| s.collisions.contacts == 0),
                target("<= 60", |s| s.wall_clock_s <= 60.0),
            ],
        },
        "wall" => Reference {
            paper: ["never", "-", "0.9", "6.1", "-", "-"],
            paper_impl: ["never", "-", "2.5", "-", "-", "-"],
            target: [
                report("report"),
                report("report"),
                target("CPU <= 0.3", |s| s.planning_cpu_ms.avg <= 0.3),
                NO_TARGET,
                NO_TARGET,
                NO_TARGET,
            ],
        },
        "rows" => Reference {
            paper: ["all (video)", "-", "4 (per robot)", "peaks 60", "-", "-"],
            paper_impl: ["-", "-", "-", "-", "-", "-"],
            target: [
                target("32/32", |s| s.robots_reached == s.robots),
                NO_TARGET,
                target("CPU <= 0.2", |s| s.planning_cpu_ms.avg <= 0.2),
                target("CPU max call <= 2", |s| s.planning_cpu_ms.max <= 2.0),
                target("0 crashes", |s| s.collisions.bot_crashes == 0),
                NO_TARGET,
            ],
        },
        _ => Reference {
            paper: ["-"; 6],
            paper_impl: ["-"; 6],
            target: [NO_TARGET; 6],
        },
    }
}

/// The target column: the target and whether this evaluation met it.
fn verdict(t: &Target, s: &Summary) -> String {
    match t.met {
        Some(met) if met(s) => format!("{}: met", t.text),
        Some(_) => format!("{}: MISSED", t.text),
        None => t.text.to_string(),
    }
}

fn fmt_opt(v: Option<sslplan_sim::eval::MinAvgMax>) -> String {
    match v {
        Some(m) => format!("{:.2} / {:.2} / {:.2}", m.min, m.avg, m.max),
        None => "-".into(),
    }
}

/// The table of our figures next to the paper's.
pub fn table(s: &Summary) -> String {
    let r = reference(&s.scenario);
    let reached = if s.robots == s.runs {
        format!("{}/{}", s.reached, s.runs)
    } else {
        format!(
            "{}/{} runs, {}/{} robots",
            s.reached, s.runs, s.robots_reached, s.robots
        )
    };
    let reach = if s.robots == s.runs {
        fmt_opt(s.reach_time_s)
    } else {
        format!("per robot {}", fmt_opt(s.robot_reach_time_s))
    };
    let rows: Vec<(&str, String, usize)> = vec![
        ("reached", reached, 0),
        ("reach time min / avg / max (s)", reach, 1),
        (
            "planning per call: avg, clock / CPU (ms)",
            format!("{:.4} / {:.4}", s.planning_ms.avg, s.planning_cpu_ms.avg),
            2,
        ),
        (
            "avg of each run's max, clock / CPU (ms)",
            format!(
                "{:.3} / {:.3}",
                s.planning_ms.avg_of_run_max, s.planning_cpu_ms.avg_of_run_max
            ),
            3,
        ),
        (
            "contacts / bot crashes",
            format!("{} / {}", s.collisions.contacts, s.collisions.bot_crashes),
            4,
        ),
        ("wall clock (s)", format!("{:.1}", s.wall_clock_s), 5),
    ];
    let extra: Vec<(&str, String)> = vec![
        (
            "planning per call: median / p99 / max (ms)",
            format!(
                "{:.4} / {:.3} / {:.3}",
                s.planning_ms.median, s.planning_ms.p99, s.planning_ms.max
            ),
        ),
        (
            "planning CPU time per call: avg / avg run max / max (ms)",
            format!(
                "{:.4} / {:.3} / {:.3}",
                s.planning_cpu_ms.avg, s.planning_cpu_ms.avg_of_run_max, s.planning_cpu_ms.max
            ),
        ),
        ("planning calls", s.calls.to_string()),
        (
            "trajectories per call: avg / max",
            format!(
                "{:.1} / {}",
                s.trajectories_per_call.avg, s.trajectories_per_call.max
            ),
        ),
        ("defense area entries", s.defense_area_entries.to_string()),
        (
            "field exits (center beyond a field line)",
            s.field_exits.to_string(),
        ),
        (
            "time inside another robot: avg / max over runs (s)",
            s.time_inside_s
                .map_or("-".into(), |t| format!("{:.2} / {:.2}", t.avg, t.max)),
        ),
        (
            "path length / straight distance: avg / max",
            s.path_length_ratio
                .map_or("-".into(), |t| format!("{:.3} / {:.3}", t.avg, t.max)),
        ),
        (
            "intermediate destination switches per s: avg / max",
            s.intermediate_switches_per_s
                .map_or("-".into(), |t| format!("{:.2} / {:.2}", t.avg, t.max)),
        ),
        (
            "min clearance to another robot: min / avg (m)",
            s.min_clearance_m
                .map_or("-".into(), |t| format!("{:.3} / {:.3}", t.min, t.avg)),
        ),
        ("runs with a stalled robot", s.stalled.to_string()),
        (
            "safety: slow-downs / emergency brakes (calls)",
            format!(
                "{} / {}",
                s.call_events.reduce_speed, s.call_events.emergency_brakes
            ),
        ),
        (
            "state resets / planning errors (calls)",
            format!("{} / {}", s.call_events.state_resets, s.call_events.errors),
        ),
        (
            "work cap hits: trajectories / grid cells (calls)",
            format!(
                "{} / {}",
                s.call_events.trajectory_cap_hits, s.call_events.grid_cap_hits
            ),
        ),
        (
            "grid cells closed per call: max",
            s.call_events.max_grid_cells.to_string(),
        ),
        ("simulated time (s)", format!("{:.1}", s.simulated_s)),
    ];
    let mut out = String::new();
    out.push_str(&format!(
        "sslplan evaluate --scenario {}: {} run(s), seed {}, {} thread(s), 100 Hz{}\n\n",
        s.scenario,
        s.runs,
        s.seed,
        s.threads,
        {
            let mut extra = String::new();
            if !s.safety_applied {
                extra.push_str(", safety verdicts ignored");
            }
            if let Some(a) = s.opponent_acc {
                extra.push_str(&format!(", opponent acc {a} m/s^2"));
            }
            if let Some(h) = s.opponent_horizon {
                extra.push_str(&format!(", opponent horizon {h} s"));
            }
            if let Some(h) = s.opponent_moving_horizon {
                extra.push_str(&format!(", moving opponent horizon {h} s"));
            }
            if let Some(m) = s.own_margin {
                extra.push_str(&format!(", own margin {m} m"));
            }
            if s.priority_map {
                extra.push_str(", priority map");
            }
            extra
        }
    ));
    let w0 = 58;
    out.push_str(&format!(
        "{:<w0$} {:<32} {:<18} {:<22} {}\n",
        "", "ours", "paper (ETDP 2019)", "paper's impl., here", "target: met or MISSED"
    ));
    for (name, ours, i) in rows {
        out.push_str(&format!(
            "{:<w0$} {:<32} {:<18} {:<22} {}\n",
            name,
            ours,
            r.paper[i],
            r.paper_impl[i],
            verdict(&r.target[i], s)
        ));
    }
    for (name, ours) in extra {
        out.push_str(&format!("{name:<w0$} {ours}\n"));
    }
    out
}

/// Runs `sslplan evaluate`.
pub fn run(args: Args) -> Result<()> {
    let options = EvalOptions {
        runs: args.runs,
        seed: args.seed,
        threads: args.threads,
        noise_pos: args.noise_pos,
        noise_vel: args.noise_vel,
        delay: args.delay,
        sampling: args.sampling.clone(),
        time_limit: args.time_limit,
        no_safety: args.no_safety,
        priority_map: args.priority_map,
        opponent_acc: args.opponent_acc,
        opponent_horizon: args.opponent_horizon,
        opponent_moving_horizon: args.opponent_moving_horizon,
        opponent_speed_margin: args.opponent_speed_margin,
        own_margin: args.own_margin,
        border_margin: args.border_margin,
    };
    let prepared = options.prepare(ScenarioSource::load(&args.scenario)?)?;
    if args.loop_kind == LoopKind::Closed {
        return crate::closed::run(&args, &prepared);
    }
    anyhow::ensure!(
        args.realism.is_none(),
        "--realism applies to the closed loop: add --loop closed"
    );
    anyhow::ensure!(
        args.latency.is_default(),
        "--vision-delay and --command-delay apply to the closed loop: add --loop closed"
    );
    let (name, runs) = (prepared.name.clone(), prepared.runs);
    // Every output is checked (and created) before any run starts.
    let figures_dir = match &args.figures {
        Some(dir) => Some(output::create_dir(dir, "--figures")?),
        None => None,
    };
    let json_file = match &args.json {
        Some(p) => Some(OutputFile::create(p, "--json file")?),
        None => None,
    };
    let mut trace_file = match &args.trace {
        Some(p) => Some(OutputFile::create(p, "--trace file")?),
        None => None,
    };
    let trace_path = trace_file.as_ref().map(|f| f.path().to_path_buf());
    let mut trace_writer = trace_file.as_mut().map(|f| BufWriter::new(f.file()));

    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(runs as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:40}] {pos}/{len} runs, {elapsed_precise} elapsed, eta {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b.set_prefix(format!("evaluate {name}"));
        b
    };
    let view = match args.view {
        Some(addr) => Some(crate::view::EvalView::start(addr, prepared.config.dt)?),
        None => None,
    };
    let observe = |run: usize, what: Observed<'_, '_>| {
        if let Some(v) = &view {
            v.observe(run, what);
        }
    };
    let tick = || bar.inc(1);
    let (summary, results) = prepared
        .run_observed(
            trace_writer.as_mut().map(|f| f as &mut (dyn Write + Send)),
            &tick,
            view.is_some()
                .then_some(&observe as sslplan_sim::eval::Observer<'_>),
        )
        .with_context(|| match &trace_path {
            Some(p) => format!("cannot write --trace file {}", p.display()),
            None => "evaluation failed".into(),
        })?;
    drop(trace_writer);
    bar.finish_and_clear();
    // Files first, so that a closed standard output (`| head`) does not lose them.
    if let Some(f) = json_file {
        let text = serde_json::to_string_pretty(&summary)? + "\n";
        f.write_all(text.as_bytes())?;
    }
    if let Some(dir) = &figures_dir {
        let files =
            sslplan_sim::figures::write_figures(dir, &name, &prepared.evaluation(), &results)
                .with_context(|| format!("cannot write figures into {}", dir.display()))?;
        for f in files {
            output::note!("wrote {}", f.display());
        }
    }
    output::print(&table(&summary))?;
    if let Some(v) = view {
        v.linger();
    }
    Ok(())
}
