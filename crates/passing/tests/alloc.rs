//! Rating allocates nothing per point: a counting allocator around the system one.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use sslplan_passing::{Grid, PassMode, Rater, Rating, RatingParams};
use sslplan_world::{DVec2, Field};

struct Counting;
thread_local! {
    // allocations made by this thread (the test harness's own threads do not count)
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocs() -> usize {
    ALLOCS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn rating_a_grid_allocates_nothing() {
    let opponents: Vec<(DVec2, DVec2)> = (0..11)
        .map(|i| {
            let i = f64::from(i);
            (
                DVec2::new(-5.0 + i, 3.0 * (i * 1.3).sin()),
                DVec2::new(0.5, -0.2),
            )
        })
        .collect();
    for mode in [PassMode::Corridor, PassMode::ReachTime] {
        let params = RatingParams {
            pass_mode: mode,
            ..RatingParams::default()
        };
        let rater = Rater::from_parts(Field::DIVISION_A, DVec2::new(-1.0, 0.0), &opponents, params)
            .unwrap();
        let grid = Grid::over(&Field::DIVISION_A, 0.25).unwrap();
        let mut out = vec![Rating::default(); grid.len()];
        let before = allocs();
        grid.rate_into(&rater, &mut out);
        let after = allocs();
        assert_eq!(after - before, 0, "{mode:?}");
        assert!(out.iter().any(|r| r.s_pass > 0.0));
    }
}
