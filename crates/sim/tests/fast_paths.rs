//! The fast paths ([`PlannerParams::batched_stepping`]: circles tested several at a time,
//! obstacles sampled once per team call) plan exactly what the baseline plans: over the
//! workloads of `sslplan bench plan` (cut short to keep the test quick), every robot
//! drives the same path bit for bit, with the same trajectories generated per call and the
//! same events.
//!
//! [`PlannerParams::batched_stepping`]: sslplan_planner::PlannerParams::batched_stepping

use sslplan_sim::bench::{random, rows, run_with, same_outcome, variants};
use sslplan_sim::{Scenario, ScenarioFile};

fn assert_same(name: &str, s: &Scenario) {
    let [(_, baseline), (_, current)] = variants();
    assert!(!baseline.planner.batched_stepping && current.planner.batched_stepping);
    let (a, b) = (run_with(s, baseline), run_with(s, current));
    assert!(
        a.calls.planning_cpu_ms.len() > 1,
        "{name}: no planning calls"
    );
    assert!(
        same_outcome(&a, &b),
        "{name}: the fast paths planned differently"
    );
    // Independent of `same_outcome`: the final positions agree to the bit.
    let last = |r: &sslplan_sim::RunResult| -> Vec<(u64, u64)> {
        r.paths
            .iter()
            .map(|p| p.last().map_or((0, 0), |q| (q.x.to_bits(), q.y.to_bits())))
            .collect()
    };
    assert_eq!(last(&a), last(&b), "{name}");
}

#[test]
fn random_constellations_plan_the_same() {
    for (i, mut s) in random(6).into_iter().enumerate() {
        s.time_limit_s = s.time_limit_s.min(4.0);
        assert_same(&format!("random {i}"), &s);
    }
}

#[test]
fn rows_plans_the_same_with_32_robots() {
    let mut s = rows(1).remove(0);
    s.time_limit_s = 1.5;
    assert_same("rows 0", &s);
}

#[test]
fn the_scenario_files_plan_the_same() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let mut s = ScenarioFile::load(&p).unwrap();
            s.time_limit_s = s.time_limit_s.min(6.0);
            assert_same(&p.display().to_string(), &s);
            n += 1;
        }
    }
    assert!(n >= 5, "only {n} scenario files");
}
