//! No heap allocation per team planning call in steady state, on any thread, proven with a
//! counting allocator: the obstacle set, the jobs and the results reuse their buffers.

use sslplan_planner::team::{MoveRequest, TeamModel, TeamPlanner};
use sslplan_world::{BallSnapshot, DVec2, Field, GameState, RobotSnapshot, Team, WorldSnapshot};

#[global_allocator]
static GLOBAL: sslplan_alloc_count::Counting = sslplan_alloc_count::Counting;

/// Two teams of eight crossing each other, every robot of blue planned and moved along its
/// plan each frame, in `game` (with a ball at (0, 0.5) unless in play); returns the
/// allocations counted over `frames` frames after warm-up.
fn crossing(parallel: bool, warmup: usize, frames: usize, game: GameState) -> usize {
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    w.game = game;
    if game != GameState::Play {
        w.ball = Some(BallSnapshot {
            pos: DVec2::new(0.0, 0.5),
            vel: DVec2::ZERO,
        });
    }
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
            sslplan_alloc_count::start_all_threads();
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
    counted += sslplan_alloc_count::stop();
    counted
}

#[test]
fn team_planning_allocates_nothing_in_steady_state() {
    // Sequential: nothing at all.
    assert_eq!(crossing(false, 20, 100, GameState::Play), 0);
    // Every game state with zones or limits: nothing either (one test, as the counter is
    // global and tests run in parallel).
    let target = DVec2::new(-1.0, -1.0);
    for game in [
        GameState::Stop,
        GameState::BallPlacement {
            by: Team::Yellow,
            target,
        },
        GameState::Kickoff { by: Team::Yellow },
        GameState::FreeKick { by: Team::Yellow },
        GameState::Penalty { by: Team::Blue },
    ] {
        assert_eq!(crossing(false, 20, 60, game), 0, "{game:?}");
    }
    // In parallel on rayon's pool: the planning allocates nothing either; rayon's job
    // queue allocates a block now and then (crossbeam's injector grows in blocks of 63
    // jobs), far less than one allocation per call.
    let parallel = crossing(true, 20, 400, GameState::Play);
    assert!(
        parallel < 400 / 10,
        "{parallel} allocations in 400 parallel calls"
    );
}
