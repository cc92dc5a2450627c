//! The batched 2D path against the single call (bit for bit) and against the plain
//! bisection baseline, over random batches that mix every kind of request.

use proptest::prelude::*;
use sslplan_traj_testkit::{bisection_total_time, requests, Workload};
use sslplan_trajectory::{DVec2, Limits, Request2d, Traj2d, TrajError, LANES};

/// Limits from tiny to huge, mostly planner-like.
fn limits() -> impl Strategy<Value = Limits> {
    let l = |(v, a)| Limits::new(v, a).unwrap();
    prop_oneof![
        6 => (0.1..8.0f64, 0.1..10.0f64).prop_map(l),
        1 => (1e-9..1e-3f64, 1e-9..1e-3f64).prop_map(l),
        1 => (1e3..1e9f64, 1e3..1e9f64).prop_map(l),
        1 => (1e-6..1e-3f64, 1e3..1e6f64).prop_map(l),
    ]
}

/// One request of a kind the synchronization treats differently: general, zero distance,
/// one axis at rest on its target, start speed far above vmax, or a bad input.
fn request() -> impl Strategy<Value = Request2d> {
    let p = || -20.0..20.0f64;
    let v = || -6.0..6.0f64;
    (0..6u8, p(), p(), v(), v(), p(), p(), limits(), 1.0..50.0f64).prop_map(
        |(kind, sx, sy, vx, vy, tx, ty, limits, over)| {
            let s0 = DVec2::new(sx, sy);
            let (v0, s1) = match kind {
                // Zero distance, moving or not.
                0 => (DVec2::new(vx, vy), s0),
                1 => (DVec2::ZERO, s0),
                // The x axis at rest on its target.
                2 => (DVec2::new(0.0, vy), DVec2::new(sx, ty)),
                // Faster than vmax by far.
                3 => (
                    DVec2::new(vx, vy).normalize_or(DVec2::X) * limits.vmax * over,
                    DVec2::new(tx, ty),
                ),
                // A NaN among the inputs.
                4 if over < 5.0 => (DVec2::new(f64::NAN, vy), DVec2::new(tx, ty)),
                _ => (DVec2::new(vx, vy), DVec2::new(tx, ty)),
            };
            Request2d { s0, v0, s1, limits }
        },
    )
}

/// Same trajectory, or the same error (errors compared by their text: they may hold a NaN).
fn same(a: &Result<Traj2d, TrajError>, b: &Result<Traj2d, TrajError>) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => a == b && a.alpha().to_bits() == b.alpha().to_bits(),
        (Err(a), Err(b)) => format!("{a:?}") == format!("{b:?}"),
        _ => false,
    }
}

/// `cases` per property, unless `PROPTEST_CASES` asks for another number (longer runs).
fn config(cases: u32) -> ProptestConfig {
    let base = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_some() {
        base
    } else {
        ProptestConfig { cases, ..base }
    }
}

fn placeholder(n: usize) -> Vec<Result<Traj2d, TrajError>> {
    vec![
        Err(TrajError::NonFinite {
            name: "",
            value: 0.0
        });
        n
    ]
}

proptest! {
    #![proptest_config(config(256))]

    /// Every request of a batch gets exactly the single call's result, whatever its lane
    /// neighbours are; and no synchronized trajectory is slower than the bisection's.
    #[test]
    fn batch_is_the_single_call(reqs in prop::collection::vec(request(), 0..3 * LANES + 2)) {
        let mut out = placeholder(reqs.len());
        prop_assert_eq!(Traj2d::new_batch(&reqs, &mut out), reqs.len());
        for (r, o) in reqs.iter().zip(&out) {
            let single = Traj2d::new(r.s0, r.v0, r.s1, r.limits);
            prop_assert!(same(o, &single), "{:?}: batch {:?} single {:?}", r, o, single);
            let planner_like = r.limits.vmax >= 0.1 && r.limits.vmax <= 8.0;
            if let (Ok(t), true) = (o, planner_like) {
                if let Some(bis) = bisection_total_time(r.s0, r.v0, r.s1, r.limits) {
                    // The bisection gets the unclamped velocity; compare only where the
                    // clamp does not apply.
                    let clamped = r.v0.length() > r.limits.vmax
                        && r.v0.length() < r.limits.vmax + sslplan_trajectory::OVERSPEED_CLAMP;
                    prop_assert!(clamped || t.total_time() <= bis + 1e-6 * (1.0 + bis),
                        "total {} > bisection {}", t.total_time(), bis);
                }
            }
        }
    }

    /// A shorter output handles only as many requests as it holds, and leaves nothing else.
    #[test]
    fn batch_stops_at_the_shorter_slice(reqs in prop::collection::vec(request(), 0..2 * LANES), cut in 0..2 * LANES) {
        let mut out = placeholder(cut);
        let n = Traj2d::new_batch(&reqs, &mut out);
        prop_assert_eq!(n, reqs.len().min(cut));
        for (r, o) in reqs.iter().zip(&out) {
            prop_assert!(same(o, &Traj2d::new(r.s0, r.v0, r.s1, r.limits)));
        }
        for o in &out[n..] {
            prop_assert!(same(o, &placeholder(1)[0]));
        }
    }
}

/// The benchmark workloads, batched, are the single calls bit for bit.
#[test]
fn benchmark_workloads_batched_are_the_single_calls() {
    for workload in [Workload::Field, Workload::Wide] {
        let reqs = requests(20_000, 7, workload);
        let batch: Vec<Request2d> = reqs.iter().map(|r| r.request2d()).collect();
        let mut out = placeholder(batch.len());
        Traj2d::new_batch(&batch, &mut out);
        for (r, o) in batch.iter().zip(&out) {
            assert!(
                same(o, &Traj2d::new(r.s0, r.v0, r.s1, r.limits)),
                "{workload:?} {r:?}"
            );
        }
    }
}
