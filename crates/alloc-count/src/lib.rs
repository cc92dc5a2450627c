//! A global allocator that forwards every call to the system allocator and counts the
//! allocations (alloc, alloc_zeroed, realloc) made while counting is on: the proof of the
//! "nothing allocates per call" claims. A test binary installs it with
//!
//! ```
//! #[global_allocator]
//! static GLOBAL: sslplan_alloc_count::Counting = sslplan_alloc_count::Counting;
//!
//! fn main() {
//!     sslplan_alloc_count::start_this_thread();
//!     let v: Vec<u64> = Vec::with_capacity(8);
//!     assert!(sslplan_alloc_count::stop() >= 1);
//!     drop(v);
//! }
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The counting allocator (install it as the test binary's `#[global_allocator]`).
pub struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static ALL_THREADS: AtomicBool = AtomicBool::new(false);

thread_local! {
    static THIS_THREAD: Cell<bool> = const { Cell::new(false) };
    // This thread's own count, so that tests counting on other threads of the same binary
    // (the test harness runs them in parallel) never add to it.
    static THIS_COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: a thread being torn down has no thread-locals left.
    let here = THIS_THREAD.try_with(|c| c.get()).unwrap_or(false);
    if here {
        let _ = THIS_COUNT.try_with(|c| c.set(c.get() + 1));
    } else if ALL_THREADS.load(Ordering::Relaxed) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards every call unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Resets the count and counts the calling thread's allocations (other tests of the same
/// binary may run on other threads meanwhile).
pub fn start_this_thread() {
    THIS_COUNT.with(|c| c.set(0));
    THIS_THREAD.with(|c| c.set(true));
}

/// Resets the count and counts every thread's allocations (for code that runs on a thread
/// pool; the binary should hold one test only).
pub fn start_all_threads() {
    ALLOCATIONS.store(0, Ordering::Relaxed);
    ALL_THREADS.store(true, Ordering::Relaxed);
}

/// Stops counting and returns the allocations counted since the last start.
pub fn stop() -> usize {
    if THIS_THREAD.with(|c| c.replace(false)) {
        return THIS_COUNT.with(|c| c.get());
    }
    ALL_THREADS.store(false, Ordering::Relaxed);
    ALLOCATIONS.load(Ordering::Relaxed)
}
