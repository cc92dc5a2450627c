//! `sslplan evaluate`: the paper's benchmarks (section 2.7) on the built-in simulator.

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sslplan_planner::{PlannerParams, Sampling, TeamModel};
use sslplan_sim::eval::{evaluate, Evaluation, Summary};
use sslplan_sim::scenario::{self, Scenario};
use sslplan_sim::sim::Noise;
use sslplan_sim::{ScenarioFile, SimConfig};
use std::io::{BufWriter, Write};
use std::path::PathBuf;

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
}

/// What the paper (and the issue, for the paper's implementation on this machine) reports.
struct Reference {
    paper: [&'static str; 6],
    paper_impl: [&'static str; 6],
    target: [&'static str; 6],
}

fn reference(name: &str) -> Reference {
    // Rows: reached, reach time, avg ms, avg of run max, contacts, wall clock.
    match name {
        "random" => Reference {
            paper: ["always", "5.7 / 6.9 / 14", "0.3", "3.6", "-", "-"],
            paper_impl: ["1000/1000", "4.35 / 4.75 / 6.16", "1.01", "7.2", "0", "499"],
            target: [
                "all",
                "avg <= 4.75, max <= 7",
                "<= 0.1",
                "<= 0.5",
                "0",
                "<= 60",
            ],
        },
        "wall" => Reference {
            paper: ["never", "-", "0.9", "6.1", "-", "-"],
            paper_impl: ["never", "-", "2.5", "-", "-", "-"],
            target: ["report", "report", "<= 0.3", "-", "-", "-"],
        },
        "rows" => Reference {
            paper: ["all (video)", "-", "4 (per robot)", "peaks 60", "-", "-"],
            paper_impl: ["-", "-", "-", "-", "-", "-"],
            target: ["32/32", "-", "<= 0.2", "max call <= 2", "0 crashes", "-"],
        },
        _ => Reference {
            paper: ["-"; 6],
            paper_impl: ["-"; 6],
            target: ["-"; 6],
        },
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
            "planning per call: avg (ms)",
            format!("{:.4}", s.planning_ms.avg),
            2,
        ),
        (
            "avg of each run's max (ms)",
            format!("{:.3}", s.planning_ms.avg_of_run_max),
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
        "", "ours", "paper (ETDP 2019)", "paper's impl., here", "target"
    ));
    for (name, ours, i) in rows {
        out.push_str(&format!(
            "{:<w0$} {:<32} {:<18} {:<22} {}\n",
            name, ours, r.paper[i], r.paper_impl[i], r.target[i]
        ));
    }
    for (name, ours) in extra {
        out.push_str(&format!("{name:<w0$} {ours}\n"));
    }
    out
}

/// Makes the scenario of one run from its seed.
type MakeScenario = Box<dyn Fn(u64) -> Scenario + Sync>;

fn load_scenario(name: &str) -> Result<(String, MakeScenario)> {
    Ok(match name {
        "random" => ("random".into(), Box::new(scenario::random)),
        "wall" => ("wall".into(), Box::new(|_| scenario::wall())),
        "rows" => ("rows".into(), Box::new(|seed| scenario::rows(seed, 16))),
        path => {
            let s = ScenarioFile::load(path)?;
            (path.to_string(), Box::new(move |_| s.clone()))
        }
    })
}

/// Runs `sslplan evaluate`.
pub fn run(args: Args) -> Result<()> {
    let (name, make) = load_scenario(&args.scenario)?;
    let runs = args.runs.unwrap_or(if name == "random" { 1000 } else { 1 });
    if runs == 0 {
        bail!("--runs must be at least 1");
    }
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 {
        bail!("--threads must be at least 1");
    }
    for (n, v) in [
        ("--noise-pos", args.noise_pos),
        ("--noise-vel", args.noise_vel),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{n} must be a finite number >= 0, got {v}");
        }
    }
    for (n, v) in [
        ("--opponent-acc", args.opponent_acc),
        ("--opponent-horizon", args.opponent_horizon),
        ("--opponent-moving-horizon", args.opponent_moving_horizon),
        ("--opponent-speed-margin", args.opponent_speed_margin),
        ("--own-margin", args.own_margin),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v >= 0.0) {
                bail!("{n} must be a finite number >= 0, got {v}");
            }
        }
    }
    let mut params = PlannerParams::default();
    params.sampling = match args.sampling.as_str() {
        "systematic" => Sampling::Systematic,
        "random" => Sampling::Random,
        other => bail!("--sampling must be systematic or random, got {other}"),
    };
    let mut team = TeamModel::default();
    team.planner = params;
    team.priority_map = args.priority_map;
    let o = &mut team.opponent;
    o.acc = args.opponent_acc.unwrap_or(o.acc);
    o.horizon = args.opponent_horizon.unwrap_or(o.horizon);
    o.moving_horizon = args.opponent_moving_horizon.unwrap_or(o.moving_horizon);
    o.speed_margin = args.opponent_speed_margin.unwrap_or(o.speed_margin);
    team.own_planned_margin = args.own_margin.unwrap_or(team.own_planned_margin);
    team.border_margin = args.border_margin.unwrap_or(team.border_margin);
    team.validate()
        .map_err(|e| anyhow::anyhow!("invalid team model: {e}"))?;
    let config = SimConfig {
        team,
        noise: (args.noise_pos > 0.0 || args.noise_vel > 0.0).then_some(Noise {
            pos_sigma: args.noise_pos,
            vel_sigma: args.noise_vel,
        }),
        execution_delay: args.delay,
        apply_safety: !args.no_safety,
        ..SimConfig::default()
    };
    let time_limit = args.time_limit;
    if let Some(t) = time_limit {
        if !(t.is_finite() && t > 0.0) {
            bail!("--time-limit must be a finite number > 0, got {t}");
        }
    }
    let make_final = move |seed: u64| {
        let mut s = make(seed);
        if let Some(t) = time_limit {
            s.time_limit_s = t;
        }
        s
    };
    // Check every scenario before anything runs (files are checked on loading).
    make_final(args.seed)
        .validate()
        .map_err(|e| anyhow::anyhow!("scenario {name}: {e}"))?;
    if let Some(dir) = &args.figures {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create figure directory {}", dir.display()))?;
    }
    let mut trace_file = match &args.trace {
        Some(p) => Some(BufWriter::new(
            std::fs::File::create(p)
                .with_context(|| format!("cannot create trace file {}", p.display()))?,
        )),
        None => None,
    };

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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let ev = Evaluation {
        name: name.clone(),
        scenario: &make_final,
        runs,
        seed: args.seed,
        config,
    };
    let tick = || bar.inc(1);
    let (summary, results) = pool.install(|| {
        evaluate(
            &ev,
            threads,
            trace_file.as_mut().map(|f| f as &mut (dyn Write + Send)),
            &tick,
        )
    })?;
    bar.finish_and_clear();
    print!("{}", table(&summary));
    if let Some(p) = &args.json {
        let text = serde_json::to_string_pretty(&summary)?;
        std::fs::write(p, text).with_context(|| format!("cannot write {}", p.display()))?;
    }
    if let Some(dir) = &args.figures {
        let files = sslplan_sim::figures::write_figures(dir, &name, &ev, &results)
            .with_context(|| format!("cannot write figures into {}", dir.display()))?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
    }
    Ok(())
}
