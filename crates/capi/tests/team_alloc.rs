//! Planning through `sslplan_team_planner_plan` allocates nothing per call in steady
//! state (counting global allocator): the handle reuses its snapshot and request buffers,
//! the plans go to the caller's array.

use sslplan::*;
use std::mem::MaybeUninit;

#[global_allocator]
static GLOBAL: sslplan_alloc_count::Counting = sslplan_alloc_count::Counting;

fn v(x: f64, y: f64) -> sslplan_vec2 {
    sslplan_vec2 { x, y }
}

/// Eight blue robots crossing eight yellow ones, blue planned through the C ABI and moved
/// along its plans every 10 ms; the allocations counted over `frames` after `warmup`.
fn crossing(parallel: bool, warmup: usize, frames: usize) -> usize {
    let mut robots = Vec::new();
    for id in 0..8u32 {
        let y = -3.0 + id as f64 * 0.8;
        let robot = |team, x, vx| sslplan_robot {
            team,
            id,
            pos: v(x, y),
            vel: v(vx, 0.0),
            orientation: 0.0,
            angular_vel: 0.0,
        };
        robots.push(robot(SSLPLAN_TEAM_BLUE, -2.0, 0.0));
        robots.push(robot(SSLPLAN_TEAM_YELLOW, 2.0, -1.0));
    }
    let requests: Vec<sslplan_move_request> = (0..8u32)
        .map(|id| sslplan_move_request {
            id,
            options: SSLPLAN_MOVE_ORIENTATION,
            dest: v(2.5, 3.0 - id as f64 * 0.8),
            ..Default::default()
        })
        .collect();
    let mut field = sslplan_field::default();
    let mut model = MaybeUninit::<sslplan_team_model>::uninit();
    let mut planner = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            sslplan_field_default(SSLPLAN_DIVISION_A, &mut field),
            SSLPLAN_OK
        );
        assert_eq!(sslplan_team_model_default(model.as_mut_ptr()), SSLPLAN_OK);
        assert_eq!(
            sslplan_team_planner_new(SSLPLAN_TEAM_BLUE, model.as_ptr(), &mut planner),
            SSLPLAN_OK
        );
        assert_eq!(
            sslplan_team_planner_set_parallel(planner, parallel.into()),
            SSLPLAN_OK
        );
    }
    let mut plans: Vec<MaybeUninit<sslplan_plan>> = (0..8).map(|_| MaybeUninit::uninit()).collect();
    let mut time = 0.0;
    for frame in 0..warmup + frames {
        if frame == warmup {
            sslplan_alloc_count::start_all_threads();
        }
        let world = sslplan_world {
            time,
            field,
            robots: robots.as_ptr(),
            num_robots: robots.len(),
            has_ball: 0,
            ball: sslplan_ball::default(),
            game: SSLPLAN_GAME_PLAY,
        };
        let st = unsafe {
            sslplan_team_planner_plan(
                planner,
                &world,
                requests.as_ptr(),
                8,
                plans.as_mut_ptr().cast(),
            )
        };
        assert_eq!(st, SSLPLAN_OK);
        for (i, p) in plans.iter().enumerate() {
            let p = unsafe { p.assume_init_ref() };
            assert_eq!(p.status, SSLPLAN_OK);
            let mut s = sslplan_state2d::default();
            assert_eq!(
                unsafe { sslplan_composed2d_sample(&p.trajectory, 0.01, &mut s) },
                SSLPLAN_OK
            );
            robots[2 * i].pos = s.pos;
            robots[2 * i].vel = s.vel;
            robots[2 * i + 1].pos.x += robots[2 * i + 1].vel.x * 0.01;
        }
        time += 0.01;
    }
    let counted = sslplan_alloc_count::stop();
    unsafe { sslplan_team_planner_free(planner) };
    counted
}

#[test]
fn planning_through_the_abi_allocates_nothing_in_steady_state() {
    assert_eq!(crossing(false, 20, 100), 0);
    // On rayon's pool the job queue allocates a block now and then (see the planner's
    // team_alloc test), far less than once per call.
    let parallel = crossing(true, 20, 400);
    assert!(
        parallel < 400 / 10,
        "{parallel} allocations in 400 parallel calls"
    );
}
