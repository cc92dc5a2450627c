//! Tests of the fast search: the pinned evaluation count and the branch-free twins.

use super::*;
use sslplan_traj_testkit::{requests, Workload};

/// Evaluations of the two axis times that [`Synchronization::solve_fast`] takes for one
/// request (0 for an axis at rest on its target), counted on a copy of its loop.
fn evaluations(r: &sslplan_traj_testkit::Request) -> usize {
    let (vmax, amax) = (r.limits.vmax, r.limits.amax);
    let v0 = crate::two_d::clamp_overspeed_2d(r.v0, vmax);
    let x = Axis::new(r.s0.x, v0.x, r.s1.x);
    let y = Axis::new(r.s0.y, v0.y, r.s1.y);
    if at_rest_tan(&x, &y).is_some() {
        return 0;
    }
    let sync = Synchronization {
        x,
        y,
        l: InvLimits::new(vmax, amax),
    };
    let mut search = FastSearch::new(first_guess(&x, &y, &sync.l));
    let mut n = 0;
    loop {
        n += 1;
        if search.step(&sync.eval(search.tan)).is_some() {
            return n;
        }
    }
}

/// The branch-free twins of the batched lanes against the single search, bit for
/// bit: the first guess, and every step (its stop, result and next `tan`) of whole
/// searches, on the field and the wide workloads.
#[test]
fn selected_twins_are_bit_identical() {
    let mut reqs = requests(20_000, 7, Workload::Field);
    reqs.extend(requests(20_000, 8, Workload::Wide));
    for r in &reqs {
        let (vmax, amax) = (r.limits.vmax, r.limits.amax);
        let v0 = crate::two_d::clamp_overspeed_2d(r.v0, vmax);
        let x = Axis::new(r.s0.x, v0.x, r.s1.x);
        let y = Axis::new(r.s0.y, v0.y, r.s1.y);
        if at_rest_tan(&x, &y).is_some() {
            continue;
        }
        let sync = Synchronization {
            x,
            y,
            l: InvLimits::new(vmax, amax),
        };
        let guess = first_guess(&x, &y, &sync.l);
        assert_eq!(
            guess.to_bits(),
            first_guess_selected(&x, &y, &sync.l).to_bits()
        );
        let mut single = FastSearch::new(guess);
        let mut selected = single;
        loop {
            let e = sync.eval(single.tan);
            let es = sync.eval_selected(selected.tan);
            assert_eq!(
                (
                    e.tx.to_bits(),
                    e.ty.to_bits(),
                    e.nz.to_bits(),
                    e.nd.to_bits()
                ),
                (
                    es.tx.to_bits(),
                    es.ty.to_bits(),
                    es.nz.to_bits(),
                    es.nd.to_bits()
                )
            );
            let (stops, tan) = selected.step_selected(&es);
            match single.step(&e) {
                Some(t) => {
                    assert!(stops);
                    assert_eq!(t.to_bits(), tan.to_bits());
                    break;
                }
                None => {
                    assert!(!stops);
                    assert_eq!(single.tan.to_bits(), selected.tan.to_bits());
                }
            }
        }
    }
}

/// The first guess's claim in the module docs, on the workload of `sslplan bench
/// traj`: about 2.5 evaluations per request on average, median 2, over a third need
/// one. Fails when a change of the guess or the stopping rule costs iterations.
#[test]
fn field_requests_need_few_evaluations() {
    let reqs = requests(100_000, 2019, Workload::Field);
    let mut histogram = [0usize; MAX_ITER + 1];
    for r in &reqs {
        histogram[evaluations(r)] += 1;
    }
    let n = reqs.len() as f64;
    let mean = histogram
        .iter()
        .enumerate()
        .map(|(k, &c)| (k * c) as f64)
        .sum::<f64>()
        / n;
    let share = |k: usize| histogram[k] as f64 / n;
    #[cfg(feature = "std")]
    std::println!(
        "evaluations per request: mean {mean:.3}; histogram {:?}",
        &histogram[..12]
    );
    assert!(mean <= 2.6, "mean {mean}");
    assert!(share(1) >= 0.33, "one evaluation: {}", share(1));
    assert!(share(1) + share(2) >= 0.5, "median above 2");
    assert_eq!(histogram[MAX_ITER], 0, "a search hit MAX_ITER");
}
