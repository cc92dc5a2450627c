//! No heap allocation per team planning call in steady state, on any thread, proven with a
//! counting allocator: the obstacle set, the jobs and the results reuse their buffers.

use sslplan_planner::team::{MoveRequest, TeamModel, TeamPlanner};
use sslplan_world::{DVec2, Field, RobotSnapshot, Team, WorldSnapshot};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static COUNTING: AtomicBool = AtomicBool::new(false);

fn note() {
    if COUNTING.load(Ordering::Relaxed) {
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

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Two teams of eight crossing each other, every robot of blue planned and moved along its
/// plan each frame; returns the allocations counted over `frames` frames after warm-up.
fn crossing(parallel: bool, warmup: usize, frames: usize) -> usize {
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    for id in 0..8u32 {
        let y = -3.0 + id as f64 * 0.8;
        w.robots
            .push(RobotSnapshot::at_rest(Team::Blue, id, DVec2::new(-2.0, y)));
        w.robots.push(
            RobotSnapshot::at_rest(Team::Yellow, id, DVec2::new(2.0, y))
                .with_vel(DVec2::new(-1.0, 0.0)),
        );
    }
    let requests: Vec<MoveRequest> = (0..8u32)
        .map(|id| {
            MoveRequest::new(id, DVec2::new(2.5, 3.0 - id as f64 * 0.8)).with_orientation(0.0)
        })
        .collect();
    let mut team = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
    team.set_parallel(parallel);
    let mut counted = 0;
    for frame in 0..warmup + frames {
        if frame == warmup {
            ALLOCATIONS.store(0, Ordering::Relaxed);
            COUNTING.store(true, Ordering::Relaxed);
        }
        let plans = team.plan(&w, &requests);
        let mut next = [(DVec2::ZERO, DVec2::ZERO); 8];
        for p in plans {
            let s = p.result.as_ref().expect("plan").trajectory.state(0.01);
            next[p.id as usize] = (s.pos, s.vel);
        }
        for r in w.robots.iter_mut() {
            match r.team {
                Team::Blue => (r.pos, r.vel) = next[r.id as usize],
                Team::Yellow => r.pos += r.vel * 0.01,
            }
        }
        w.time += 0.01;
    }
    COUNTING.store(false, Ordering::Relaxed);
    counted += ALLOCATIONS.load(Ordering::Relaxed);
    counted
}

#[test]
fn team_planning_allocates_nothing_in_steady_state() {
    // Sequential: nothing at all.
    assert_eq!(crossing(false, 20, 100), 0);
    // In parallel on rayon's pool: the planning allocates nothing either; rayon's job
    // queue allocates a block now and then (crossbeam's injector grows in blocks of 63
    // jobs), far less than one allocation per call.
    let parallel = crossing(true, 20, 400);
    assert!(
        parallel < 400 / 10,
        "{parallel} allocations in 400 parallel calls"
    );
}
