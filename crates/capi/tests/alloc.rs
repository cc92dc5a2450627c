//! The trajectory functions of the C ABI allocate nothing, on success and on error
//! (counting global allocator; one test per binary so no other thread allocates).

use sslplan::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn v(x: f64, y: f64) -> sslplan_vec2 {
    sslplan_vec2 { x, y }
}

/// Every trajectory function once, successes and failures; returns a checksum.
fn calls(k: f64) -> f64 {
    let l = sslplan_limits {
        vmax: 3.0,
        amax: 2.5,
    };
    let mut sum = 0.0;
    let mut t2 = MaybeUninit::<sslplan_traj2d>::uninit();
    let mut t1 = MaybeUninit::<sslplan_traj1d>::uninit();
    let mut to = MaybeUninit::<sslplan_traj_orientation>::uninit();
    let mut tc = MaybeUninit::<sslplan_composed2d>::uninit();
    let (mut s2, mut s1, mut total) = (sslplan_state2d::default(), sslplan_state1d::default(), 0.0);
    let mut msg = [0u8; 64];
    unsafe {
        assert_eq!(
            sslplan_traj2d_new(v(k, 0.0), v(0.5, 0.0), v(-1.0, 2.0), l, t2.as_mut_ptr()),
            SSLPLAN_OK
        );
        assert_eq!(sslplan_traj2d_sample(t2.as_ptr(), 0.3, &mut s2), SSLPLAN_OK);
        assert_eq!(
            sslplan_traj2d_total_time(t2.as_ptr(), &mut total),
            SSLPLAN_OK
        );
        sum += s2.pos.x + total;
        assert_eq!(
            sslplan_composed2d_new(t2.as_ptr(), 0.4, v(2.0, 2.0), l, tc.as_mut_ptr()),
            SSLPLAN_OK
        );
        assert_eq!(
            sslplan_composed2d_sample(tc.as_ptr(), 0.9, &mut s2),
            SSLPLAN_OK
        );
        assert_eq!(
            sslplan_composed2d_total_time(tc.as_ptr(), &mut total),
            SSLPLAN_OK
        );
        sum += s2.pos.y + total;
        assert_eq!(
            sslplan_traj1d_new(k, 1.0, 2.0, l, t1.as_mut_ptr()),
            SSLPLAN_OK
        );
        assert_eq!(sslplan_traj1d_sample(t1.as_ptr(), 0.2, &mut s1), SSLPLAN_OK);
        assert_eq!(
            sslplan_traj1d_total_time(t1.as_ptr(), &mut total),
            SSLPLAN_OK
        );
        sum += s1.pos + total;
        assert_eq!(
            sslplan_traj_orientation_new(k, 0.0, -3.0, l, to.as_mut_ptr()),
            SSLPLAN_OK
        );
        assert_eq!(
            sslplan_traj_orientation_sample(to.as_ptr(), 0.2, &mut s1),
            SSLPLAN_OK
        );
        assert_eq!(
            sslplan_traj_orientation_total_time(to.as_ptr(), &mut total),
            SSLPLAN_OK
        );
        sum += s1.pos + total;
        // Errors write their message into the thread-local buffer: no allocation either.
        let bad = sslplan_limits {
            vmax: f64::NAN,
            amax: 1.0,
        };
        assert_eq!(
            sslplan_traj2d_new(v(k, 0.0), v(0.0, 0.0), v(1.0, 0.0), bad, t2.as_mut_ptr()),
            SSLPLAN_ERROR_INVALID_ARGUMENT
        );
        assert_eq!(
            sslplan_traj2d_sample(std::ptr::null(), 0.0, &mut s2),
            SSLPLAN_ERROR_NULL_POINTER
        );
        assert_eq!(
            sslplan_traj1d_sample(t1.as_ptr(), f64::NAN, &mut s1),
            SSLPLAN_ERROR_INVALID_ARGUMENT
        );
        sum += sslplan_last_error(msg.as_mut_ptr().cast(), msg.len()) as f64;
    }
    sum
}

#[test]
fn trajectory_calls_allocate_nothing() {
    // Warm up: the thread-local error buffer and anything lazily set up.
    let mut sum = calls(0.0);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for i in 0..1000 {
        sum += calls(i as f64 * 1e-3);
    }
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(sum.is_finite());
    assert_eq!(
        after - before,
        0,
        "allocations in 1000 rounds of trajectory calls"
    );
}
