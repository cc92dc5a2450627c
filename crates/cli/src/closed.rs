//! `sslplan evaluate --loop closed`: every run of the scenario through the control stack
//! that plays ([`sslplan_ssl::closed_loop`]), runs in parallel on rayon.

use crate::evaluate::{table, Args};
use crate::output::{self, OutputFile};
use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use sslplan_sim::options::Prepared;
use sslplan_sim::realism::Realism;
use sslplan_ssl::closed_loop::{run_closed, summarize_closed, ClosedRun, ClosedSummary};
use std::time::Instant;

/// Runs the closed-loop evaluation of `prepared` with the options of `args`.
pub fn run(args: &Args, prepared: &Prepared) -> Result<()> {
    anyhow::ensure!(
        args.trace.is_none() && args.figures.is_none() && args.view.is_none(),
        "--trace, --figures and --view are for the ideal loop (--loop ideal)"
    );
    anyhow::ensure!(
        args.noise_pos == 0.0 && args.noise_vel == 0.0 && !args.delay,
        "--noise-pos, --noise-vel and --delay are the ideal loop's; the closed loop takes \
         noise and delay from --realism"
    );
    let realism_name = args.realism.clone().unwrap_or_else(|| "ideal".into());
    let realism = Realism::load(&realism_name)?;
    let json_file = match &args.json {
        Some(p) => Some(OutputFile::create(p, "--json file")?),
        None => None,
    };
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(prepared.runs as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:40}] {pos}/{len} runs, {elapsed_precise} elapsed, eta {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b.set_prefix(format!("evaluate {} (closed loop)", prepared.name));
        b
    };
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(prepared.threads)
        .build()?;
    let runs: Vec<ClosedRun> = pool.install(|| {
        (0..prepared.runs)
            .into_par_iter()
            .map(|r| {
                let seed = prepared.seed.wrapping_add(r as u64);
                let out = run_closed(&prepared.scenario(r), &prepared.config, realism, seed);
                bar.inc(1);
                out
            })
            .collect()
    });
    bar.finish_and_clear();
    let summary = summarize_closed(
        &prepared.evaluation(),
        prepared.threads,
        &runs,
        start.elapsed().as_secs_f64(),
        (&realism_name, realism),
    );
    if let Some(f) = json_file {
        let text = serde_json::to_string_pretty(&summary)? + "\n";
        f.write_all(text.as_bytes())?;
    }
    output::print(&closed_table(&summary))?;
    Ok(())
}

/// The ideal loop's table and the closed loop's own figures.
fn closed_table(s: &ClosedSummary) -> String {
    let mut out = format!(
        "closed loop, realism {}: the control stack of `sslplan run` on the simulator\n",
        s.realism_name
    );
    out.push_str(&table(&s.summary));
    let mm = |v: f64| format!("{:.1}", v * 1000.0);
    let (t, f) = (s.tracking_error_m, s.filter_error_m);
    out.push_str(&format!(
        "tracking error: median / p99 / max (mm)                  {} / {} / {}\n",
        mm(t.median),
        mm(t.p99),
        mm(t.max)
    ));
    out.push_str(&format!(
        "filter error: median / p99 / max (mm)                    {} / {} / {}\n",
        mm(f.median),
        mm(f.p99),
        mm(f.max)
    ));
    out.push_str(&format!(
        "commands sent / lost                                     {} / {}\n",
        s.commands, s.commands_lost
    ));
    out
}
