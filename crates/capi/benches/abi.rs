//! Cost of the C ABI over the Rust call, in the same run: each pair of benches does the
//! same work once through the Rust API and once through the exported `extern "C"`
//! functions (as a C caller links them: outputs through pointers, status checks, the
//! panic guard). The difference of the pair's medians per call is the ABI's overhead.
//!
//! Times are this thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), which other processes on
//! a shared machine inflate less than wall-clock time.
//!
//! Batches of 1024 random requests (positions uniform in the 12 x 9 m field, start speed
//! up to 3 m/s, vmax 3 m/s, amax 3 m/s^2, fixed seed); throughput in calls.
//! Short run: `cargo bench -p sslplan-capi --bench abi -- --warm-up-time 1 --measurement-time 3`.

use ::sslplan_world::{Field, GameState, RobotSnapshot, Team, WorldSnapshot};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan::*;
use sslplan_planner::{MoveRequest, TeamModel, TeamPlanner};
use sslplan_trajectory::{DVec2, Limits, Traj2d};
use std::hint::black_box;
use std::mem::MaybeUninit;
use std::time::Duration;

const BATCH: usize = 1024;

struct Request {
    s0: DVec2,
    v0: DVec2,
    s1: DVec2,
    frac: f64,
}

fn requests() -> Vec<Request> {
    let mut rng = ChaCha8Rng::seed_from_u64(2019);
    let field =
        |rng: &mut ChaCha8Rng| DVec2::new(rng.random_range(-6.0..6.0), rng.random_range(-4.5..4.5));
    (0..BATCH)
        .map(|_| {
            let s0 = field(&mut rng);
            let s1 = field(&mut rng);
            let v0 = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU))
                * rng.random_range(0.0..3.0);
            Request {
                s0,
                v0,
                s1,
                frac: rng.random_range(0.0..1.0),
            }
        })
        .collect()
}

/// CPU time consumed by the calling thread.
fn thread_cpu() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid timespec to write; the clock exists on Linux.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// Runs `f` `iters` times and returns the thread CPU time it took.
fn cpu_time(iters: u64, mut f: impl FnMut()) -> Duration {
    let start = thread_cpu();
    for _ in 0..iters {
        f();
    }
    thread_cpu().saturating_sub(start)
}

fn trajectories(c: &mut Criterion) {
    let l = Limits::new(3.0, 3.0).unwrap();
    let cl: sslplan_limits = l.into();
    let reqs = requests();
    let rust: Vec<Traj2d> = reqs
        .iter()
        .map(|r| Traj2d::new(r.s0, r.v0, r.s1, l).unwrap())
        .collect();
    let mut abi: Vec<MaybeUninit<sslplan_traj2d>> =
        (0..BATCH).map(|_| MaybeUninit::uninit()).collect();
    for (out, r) in abi.iter_mut().zip(&reqs) {
        let st = unsafe {
            sslplan_traj2d_new(r.s0.into(), r.v0.into(), r.s1.into(), cl, out.as_mut_ptr())
        };
        assert_eq!(st, SSLPLAN_OK);
    }

    let mut g = c.benchmark_group("abi");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("traj2d_new_rust", |b| {
        let mut out: Vec<Option<Traj2d>> = vec![None; BATCH];
        b.iter_custom(|n| {
            cpu_time(n, || {
                for (o, r) in out.iter_mut().zip(&reqs) {
                    *o = Traj2d::new(black_box(r.s0), r.v0, r.s1, l).ok();
                }
                black_box(&out);
            })
        })
    });
    g.bench_function("traj2d_new_abi", |b| {
        b.iter_custom(|n| {
            cpu_time(n, || {
                for (o, r) in abi.iter_mut().zip(&reqs) {
                    let st = unsafe {
                        sslplan_traj2d_new(
                            black_box(r.s0).into(),
                            r.v0.into(),
                            r.s1.into(),
                            cl,
                            o.as_mut_ptr(),
                        )
                    };
                    black_box(st);
                }
                black_box(&abi);
            })
        })
    });
    g.bench_function("traj2d_sample_rust", |b| {
        b.iter_custom(|n| {
            cpu_time(n, || {
                for (t, r) in rust.iter().zip(&reqs) {
                    black_box(t.state(black_box(r.frac * 2.0)));
                }
            })
        })
    });
    g.bench_function("traj2d_sample_abi", |b| {
        b.iter_custom(|n| {
            cpu_time(n, || {
                for (t, r) in abi.iter().zip(&reqs) {
                    let mut s = sslplan_state2d::default();
                    let st = unsafe {
                        sslplan_traj2d_sample(t.as_ptr(), black_box(r.frac * 2.0), &mut s)
                    };
                    black_box((st, s));
                }
            })
        })
    });
    g.finish();
}

/// Eleven blue and eleven yellow robots at seeded places in Division A, all blue robots
/// requested to seeded destinations; the C world and requests of the same.
struct Team11 {
    snapshot: WorldSnapshot,
    requests: Vec<MoveRequest>,
    robots: Vec<sslplan_robot>,
    c_requests: Vec<sslplan_move_request>,
}

fn team11() -> Team11 {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut field_point = || DVec2::new(rng.random_range(-5.5..5.5), rng.random_range(-4.0..4.0));
    let mut snapshot = WorldSnapshot::new(0.0, Field::DIVISION_A);
    let mut requests = Vec::new();
    for id in 0..11 {
        snapshot
            .robots
            .push(RobotSnapshot::at_rest(Team::Blue, id, field_point()));
        snapshot
            .robots
            .push(RobotSnapshot::at_rest(Team::Yellow, id, field_point()));
        requests.push(MoveRequest::new(id, field_point()));
    }
    let robots = snapshot
        .robots
        .iter()
        .map(|r| sslplan_robot {
            team: (r.team == Team::Yellow).into(),
            id: r.id,
            pos: r.pos.into(),
            vel: r.vel.into(),
            orientation: r.orientation,
            angular_vel: r.angular_vel,
        })
        .collect();
    let c_requests = requests
        .iter()
        .map(|q| sslplan_move_request {
            id: q.id,
            dest: q.dest.into(),
            ..Default::default()
        })
        .collect();
    Team11 {
        snapshot,
        requests,
        robots,
        c_requests,
    }
}

/// Plans team 11 once per iteration through the Rust API and through the C ABI (both on
/// one thread), in play (the whole planning) and halted (the planner's work is nil, so
/// the pair's difference is the ABI's conversion of the world, requests and plans).
fn team(c: &mut Criterion) {
    let t = team11();
    let mut g = c.benchmark_group("abi_team11");
    for (name, game, state) in [
        ("play", SSLPLAN_GAME_PLAY, GameState::Play),
        ("halt", SSLPLAN_GAME_HALT, GameState::Halt),
    ] {
        let mut snapshot = t.snapshot.clone();
        snapshot.game = state;
        let mut rust = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
        rust.set_parallel(false);
        g.bench_function(format!("{name}_rust"), |b| {
            b.iter_custom(|n| {
                cpu_time(n, || {
                    black_box(rust.plan(black_box(&snapshot), &t.requests));
                })
            })
        });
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
            assert_eq!(sslplan_team_planner_set_parallel(planner, 0), SSLPLAN_OK);
        }
        let world = sslplan_world {
            time: 0.0,
            field,
            robots: t.robots.as_ptr(),
            num_robots: t.robots.len(),
            has_ball: 0,
            ball: sslplan_ball::default(),
            game,
        };
        let mut plans: Vec<MaybeUninit<sslplan_plan>> =
            (0..11).map(|_| MaybeUninit::uninit()).collect();
        g.bench_function(format!("{name}_abi"), |b| {
            b.iter_custom(|n| {
                cpu_time(n, || {
                    let st = unsafe {
                        sslplan_team_planner_plan(
                            planner,
                            black_box(&world),
                            t.c_requests.as_ptr(),
                            11,
                            plans.as_mut_ptr().cast(),
                        )
                    };
                    black_box((st, &plans));
                })
            })
        });
        unsafe { sslplan_team_planner_free(planner) };
    }
    g.finish();
}

criterion_group!(abi, trajectories, team);
criterion_main!(abi);
