//! Generation, sampling and composition allocate nothing: a counting global allocator sees
//! no allocation while they run. (The crate has no `alloc` dependency at all; this checks
//! the std build too.)

use sslplan_trajectory::{
    Composed2d, DVec2, Limits, Request2d, Sampler1d, Sampler2d, Traj1d, Traj2d, TrajError,
    TrajOrientation,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls on this thread.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCS.with(Cell::get);
    f();
    ALLOCS.with(Cell::get) - before
}

#[test]
fn hot_paths_allocate_nothing() {
    let l = Limits::new(3.0, 3.0).unwrap();
    // Inputs cover every case, including overshoot, overspeed and degenerate axes.
    let cases = [
        (DVec2::ZERO, DVec2::ZERO, DVec2::new(3.0, 1.0)),
        (
            DVec2::new(1.0, -2.0),
            DVec2::new(2.9, 0.3),
            DVec2::new(1.2, 4.0),
        ),
        (
            DVec2::new(-5.0, 0.0),
            DVec2::new(-4.0, 3.0),
            DVec2::new(5.0, 0.0),
        ),
        (DVec2::new(0.0, 1.0), DVec2::ZERO, DVec2::new(0.0, -3.0)),
        (DVec2::ZERO, DVec2::new(0.0, 2.0), DVec2::ZERO),
    ];
    // Sampling many times into buffers the caller owns: sorted, then out of order.
    let mut ts = [0.0; 32];
    let (mut p, mut v, mut a) = ([0.0; 64], [0.0; 64], [0.0; 64]);
    let n = allocations(|| {
        for _ in 0..100 {
            for &(s0, v0, s1) in &cases {
                let t = Traj2d::new(s0, v0, s1, l).unwrap();
                for (i, slot) in ts.iter_mut().enumerate() {
                    *slot = t.total_time() * (i as f64 / 20.0 - 0.2);
                }
                Sampler2d::new(&t).sample_into(&ts, &mut p, &mut v, &mut a);
                ts.reverse();
                Sampler2d::new(&t).sample_into(&ts, &mut p, &mut v, &mut a);
                Sampler1d::new(t.x()).sample_into(&ts, &mut p, &mut v, &mut a);
                let o = TrajOrientation::new(s0.x, v0.y, s1.y, l).unwrap();
                Sampler1d::orientation(&o).sample_into(&ts, &mut p, &mut v, &mut a);
                std::hint::black_box((&p, &v, &a));
            }
        }
    });
    assert_eq!(n, 0, "{n} allocations sampling many times");
    let n = allocations(|| {
        for _ in 0..100 {
            for &(s0, v0, s1) in &cases {
                let t = Traj2d::new(s0, v0, s1, l).unwrap();
                for i in 0..20 {
                    std::hint::black_box(t.state(t.total_time() * i as f64 / 19.0));
                }
                let c = Composed2d::new(t, 0.4 * t.total_time(), s0, l).unwrap();
                std::hint::black_box(c.state(0.7 * c.total_time()));
                let x = Traj1d::new(s0.x, v0.x, s1.x, l).unwrap();
                std::hint::black_box(x.state(0.5 * x.total_time()));
                let o = TrajOrientation::new(s0.x, v0.y, s1.y, l).unwrap();
                std::hint::black_box(o.state(0.5 * o.total_time()));
                // Errors allocate nothing either.
                std::hint::black_box(Traj2d::new(DVec2::NAN, v0, s1, l).is_err());
            }
        }
    });
    assert_eq!(n, 0, "{n} allocations on the hot paths");
    // The batched path, into a buffer the caller owns (a bad request among them).
    let mut reqs: Vec<Request2d> = cases
        .iter()
        .map(|&(s0, v0, s1)| Request2d {
            s0,
            v0,
            s1,
            limits: l,
        })
        .collect();
    reqs.push(Request2d {
        s0: DVec2::NAN,
        ..reqs[1]
    });
    let mut out = vec![
        Err(TrajError::NonFinite {
            name: "",
            value: 0.0
        });
        reqs.len()
    ];
    let n = allocations(|| {
        for _ in 0..100 {
            std::hint::black_box(Traj2d::new_batch(&reqs, &mut out));
        }
    });
    assert_eq!(n, 0, "{n} allocations in the batched path");
    assert!(out[..cases.len()].iter().all(Result::is_ok) && out[cases.len()].is_err());
    // The counter works: a Vec allocates.
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))) > 0);
}
