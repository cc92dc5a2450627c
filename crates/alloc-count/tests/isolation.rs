//! Counting on one thread is not disturbed by another thread that allocates while it
//! counts too (the test harness runs a binary's tests in parallel).

#[global_allocator]
static GLOBAL: sslplan_alloc_count::Counting = sslplan_alloc_count::Counting;

use std::sync::{Arc, Barrier};

#[test]
fn a_thread_counts_only_its_own_allocations() {
    let started = Arc::new(Barrier::new(2));
    let done = Arc::new(Barrier::new(2));
    let (s, d) = (Arc::clone(&started), Arc::clone(&done));
    let busy = std::thread::spawn(move || {
        sslplan_alloc_count::start_this_thread();
        s.wait();
        let mut kept = Vec::new();
        for i in 0..1000u64 {
            kept.push(Box::new(i));
        }
        d.wait();
        let n = sslplan_alloc_count::stop();
        drop(kept);
        n
    });
    sslplan_alloc_count::start_this_thread();
    started.wait();
    // The other thread allocates now; this one does not.
    done.wait();
    let quiet = sslplan_alloc_count::stop();
    let busy = busy.join().expect("busy thread");
    assert_eq!(quiet, 0, "allocations of another thread were counted here");
    assert!(
        busy >= 1000,
        "the busy thread counted {busy} of its 1000 boxes"
    );
}
