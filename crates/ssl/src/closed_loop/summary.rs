//! The closed loop's summary: the ideal loop's keys ([`Summary`]) and what only the closed
//! loop measures (tracking and filter errors, lost commands), with the profile used.

use super::ClosedRun;
use serde::Serialize;
use sslplan_sim::eval::{summarize, Evaluation, Summary};
use sslplan_sim::realism::Realism;

/// Median, 99th percentile and maximum of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Spread {
    /// Median.
    pub median: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

impl Spread {
    /// Of `values` (sorted here); zeros when empty.
    pub fn of(mut values: Vec<f64>) -> Spread {
        values.sort_by(f64::total_cmp);
        let at = |q: f64| {
            values
                .get(((values.len().max(1) - 1) as f64 * q).round() as usize)
                .copied()
                .unwrap_or(0.0)
        };
        Spread {
            median: at(0.5),
            p99: at(0.99),
            max: values.last().copied().unwrap_or(0.0),
        }
    }
}

/// The summary of a closed-loop evaluation (the JSON of `evaluate --loop closed --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedSummary {
    /// `closed`.
    #[serde(rename = "loop")]
    pub loop_kind: &'static str,
    /// The realism profile's name (or file).
    pub realism_name: String,
    /// Its values.
    pub realism: Realism,
    /// Distance between where a robot's last plan said it would be at a control cycle and
    /// where it was (m), over every cycle of every planned robot.
    pub tracking_error_m: Spread,
    /// Distance between the filtered and the true position at every control cycle (m).
    pub filter_error_m: Spread,
    /// Robot commands sent.
    pub commands: u64,
    /// Of those, lost on the way to the robot.
    pub commands_lost: u64,
    /// Everything the ideal loop's summary has.
    #[serde(flatten)]
    pub summary: Summary,
}

/// The summary of finished closed-loop runs.
pub fn summarize_closed(
    ev: &Evaluation<'_>,
    threads: usize,
    runs: &[ClosedRun],
    wall_clock_s: f64,
    (realism_name, realism): (&str, Realism),
) -> ClosedSummary {
    let results: Vec<_> = runs.iter().map(|r| r.result.clone()).collect();
    ClosedSummary {
        loop_kind: "closed",
        realism_name: realism_name.to_string(),
        realism,
        tracking_error_m: Spread::of(
            runs.iter()
                .flat_map(|r| r.tracking_m.iter().copied())
                .collect(),
        ),
        filter_error_m: Spread::of(
            runs.iter()
                .flat_map(|r| r.filter_m.iter().copied())
                .collect(),
        ),
        commands: runs.iter().map(|r| r.commands).sum(),
        commands_lost: runs.iter().map(|r| r.commands_lost).sum(),
        summary: summarize(ev, threads, &results, wall_clock_s),
    }
}
