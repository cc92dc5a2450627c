// C++ test of libsslplan through include/sslplan.hpp: the results equal the Rust API's
// for the same inputs (the fixture), errors are exceptions with the library's message,
// and operator<< prints. Usage: test_capi_cpp FIXTURE_FILE
#include "sslplan.hpp"

#include "fixture.h"

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

int passed = 0;
int failed = 0;

void check(bool ok, const char *what, int line) {
    if (ok) {
        ++passed;
    } else {
        ++failed;
        std::cerr << __FILE__ << ":" << line << ": check failed: " << what << "\n";
    }
}

#define CHECK(cond) check((cond), #cond, __LINE__)

// Bit-for-bit the Rust API's value.
void check_eq(double got, double want, const char *what, int line) {
    if (got == want) {
        ++passed;
    } else {
        ++failed;
        std::cerr.precision(17);
        std::cerr << __FILE__ << ":" << line << ": " << what << " = " << got
                  << ", the Rust API gives " << want << "\n";
    }
}

#define CHECK_EQ(got, want) check_eq((got), (want), #got, __LINE__)

// Runs `f`, which must throw sslplan::Error with `status` and a message containing `part`.
template <class F> void check_throws(F f, sslplan_status status, const char *part, int line) {
    try {
        f();
        check(false, "expected an sslplan::Error", line);
    } catch (const sslplan::Error &e) {
        check(e.status() == status, sslplan_status_name(e.status()), line);
        check(std::string(e.what()).find(part) != std::string::npos, e.what(), line);
    }
}

#define CHECK_THROWS(expr, status, part) check_throws([&] { expr; }, status, part, __LINE__)

sslplan::Vec2 read_vec(fixture &fx) {
    const double x = fixture_number(&fx);
    return {x, fixture_number(&fx)};
}

sslplan::Limits read_limits(fixture &fx) {
    const double v = fixture_number(&fx);
    return {v, fixture_number(&fx)};
}

void check_state(fixture &fx, const sslplan::State2d &s) {
    for (double got : {s.pos.x, s.pos.y, s.vel.x, s.vel.y, s.acc.x, s.acc.y}) {
        CHECK_EQ(got, fixture_number(&fx));
    }
}

void check_state(fixture &fx, const sslplan::State1d &s) {
    for (double got : {s.pos, s.vel, s.acc}) {
        CHECK_EQ(got, fixture_number(&fx));
    }
}

// The samples of a trajectory: each line is a time and the state there.
template <class Traj> void check_samples(fixture &fx, const Traj &traj, std::size_t k) {
    for (std::size_t j = 0; j < k; ++j) {
        check_state(fx, traj.state(fixture_number(&fx)));
    }
}

void test_trajectories(fixture &fx) {
    fixture_section(&fx, "traj2d");
    std::size_t n = fixture_count(&fx), k = fixture_count(&fx);
    for (std::size_t i = 0; i < n && !fx.broken; ++i) {
        const sslplan::Vec2 s0 = read_vec(fx), v0 = read_vec(fx), s1 = read_vec(fx);
        const sslplan::Traj2d traj(s0, v0, s1, read_limits(fx));
        CHECK_EQ(traj.total_time(), fixture_number(&fx));
        const sslplan::Traj2d copy = traj; // value semantics
        check_samples(fx, copy, k);
    }
    for (const char *section : {"traj1d", "orientation"}) {
        const bool orientation = std::strcmp(section, "orientation") == 0;
        fixture_section(&fx, section);
        n = fixture_count(&fx);
        k = fixture_count(&fx);
        for (std::size_t i = 0; i < n && !fx.broken; ++i) {
            const double s0 = fixture_number(&fx), v0 = fixture_number(&fx);
            const double s1 = fixture_number(&fx);
            const sslplan::Limits l = read_limits(fx);
            if (orientation) {
                const sslplan::TrajOrientation traj(s0, v0, s1, l);
                CHECK_EQ(traj.total_time(), fixture_number(&fx));
                check_samples(fx, traj, k);
            } else {
                const sslplan::Traj1d traj(s0, v0, s1, l);
                CHECK_EQ(traj.total_time(), fixture_number(&fx));
                check_samples(fx, traj, k);
            }
        }
    }
    fixture_section(&fx, "composed");
    n = fixture_count(&fx);
    k = fixture_count(&fx);
    for (std::size_t i = 0; i < n && !fx.broken; ++i) {
        const sslplan::Vec2 s0 = read_vec(fx), v0 = read_vec(fx), s1 = read_vec(fx);
        const sslplan::Traj2d first(s0, v0, s1, read_limits(fx));
        const double t_switch = fixture_number(&fx);
        const sslplan::Vec2 dest = read_vec(fx);
        const sslplan::Composed2d traj(first, t_switch, dest, read_limits(fx));
        CHECK_EQ(traj.total_time(), fixture_number(&fx));
        CHECK_EQ(traj.switch_time(), fixture_number(&fx));
        check_samples(fx, traj, k);
    }
}

void test_rating(fixture &fx) {
    fixture_section(&fx, "rating");
    const std::size_t n_opp = fixture_count(&fx), n = fixture_count(&fx);
    sslplan::PassSituation situation;
    situation.origin = read_vec(fx);
    for (std::size_t i = 0; i < n_opp && !fx.broken; ++i) {
        const sslplan::Vec2 pos = read_vec(fx);
        situation.opponents.push_back({pos, read_vec(fx)});
    }
    std::vector<sslplan::Vec2> targets;
    std::vector<double> want;
    for (std::size_t i = 0; i < n && !fx.broken; ++i) {
        targets.push_back(read_vec(fx));
        for (int s = 0; s < 7; ++s) {
            want.push_back(fixture_number(&fx));
        }
    }
    const std::vector<sslplan::Rating> got = sslplan::rate_targets(situation, targets);
    CHECK(got.size() == targets.size());
    for (std::size_t i = 0; i < got.size() && want.size() == 7 * got.size(); ++i) {
        const sslplan::Rating &r = got[i];
        const double values[7] = {r.p_angle, r.p_dist_goal, r.p_dist_pass, r.p_pass,
                                  r.p_goal,  r.s_rgoal,     r.s_pass};
        for (int s = 0; s < 7; ++s) {
            CHECK_EQ(values[s], want[7 * i + s]);
        }
    }
    for (int g = 0; g < 2 && !fx.broken; ++g) {
        fixture_section(&fx, "grid");
        const double cell = fixture_number(&fx);
        const auto score = static_cast<std::uint32_t>(fixture_count(&fx));
        const std::size_t nx = fixture_count(&fx), ny = fixture_count(&fx);
        const sslplan::PassGrid grid = sslplan::pass_grid(SSLPLAN_DIVISION_A, cell);
        CHECK(grid.nx == nx && grid.ny == ny);
        const std::vector<double> values = sslplan::rate_grid(situation, cell, score);
        CHECK(values.size() == nx * ny);
        for (std::size_t c = 0; c < nx * ny && c < values.size(); ++c) {
            CHECK_EQ(values[c], fixture_number(&fx));
        }
    }
}

// The team section: three frames planned through sslplan::TeamPlanner.
void test_team(fixture &fx) {
    fixture_section(&fx, "team");
    const std::size_t frames = fixture_count(&fx), n_req = fixture_count(&fx);
    const std::size_t k = fixture_count(&fx);
    sslplan::TeamPlanner planner(SSLPLAN_TEAM_BLUE);
    planner.set_parallel(false);
    sslplan::World world;
    world.has_ball = true;
    for (std::size_t f = 0; f < frames && !fx.broken; ++f) {
        fixture_section(&fx, "frame");
        world.time = fixture_number(&fx);
        const std::size_t n_robots = fixture_count(&fx);
        world.ball.pos = read_vec(fx);
        world.ball.vel = read_vec(fx);
        world.robots.clear();
        for (std::size_t i = 0; i < n_robots && !fx.broken; ++i) {
            sslplan::Robot r{};
            r.team = fixture_count(&fx) ? SSLPLAN_TEAM_YELLOW : SSLPLAN_TEAM_BLUE;
            r.id = static_cast<std::uint32_t>(fixture_count(&fx));
            r.pos = read_vec(fx);
            r.vel = read_vec(fx);
            r.orientation = fixture_number(&fx);
            r.angular_vel = fixture_number(&fx);
            world.robots.push_back(r);
        }
        std::vector<sslplan::MoveRequest> requests;
        for (std::size_t i = 0; i < n_req && !fx.broken; ++i) {
            const auto id = static_cast<std::uint32_t>(fixture_count(&fx));
            sslplan::MoveRequest q = sslplan::move_to(id, read_vec(fx));
            double priority = 0.0;
            if (fixture_optional(&fx, &q.orientation)) {
                q.options |= SSLPLAN_MOVE_ORIENTATION;
            }
            if (fixture_optional(&fx, &q.limits.vmax)) {
                q.options |= SSLPLAN_MOVE_LIMITS;
            }
            fixture_optional(&fx, &q.limits.amax);
            if (fixture_optional(&fx, &priority)) {
                q.options |= SSLPLAN_MOVE_PRIORITY;
                q.priority = static_cast<std::uint32_t>(priority);
            }
            requests.push_back(q);
        }
        const std::vector<sslplan::Plan> &plans = planner.plan(world, requests);
        CHECK(plans.size() == requests.size());
        for (const sslplan::Plan &p : plans) {
            if (fx.broken) {
                break;
            }
            char word[64];
            CHECK(p.id == static_cast<std::uint32_t>(fixture_count(&fx)));
            fixture_word(&fx, word);
            if (std::strcmp(word, "ok") != 0) {
                CHECK(p.status != SSLPLAN_OK);
                std::ostringstream os;
                os << p;
                CHECK(os.str().find("SSLPLAN_ERROR") != std::string::npos);
                continue;
            }
            CHECK(p.status == SSLPLAN_OK);
            const sslplan::Composed2d traj = sslplan::trajectory(p);
            CHECK_EQ(traj.total_time(), fixture_number(&fx));
            CHECK_EQ(traj.switch_time(), fixture_number(&fx));
            check_samples(fx, traj, k);
            fixture_section(&fx, "orientation");
            double total = 0.0;
            if (fixture_optional(&fx, &total)) {
                CHECK(p.has_orientation != 0);
                double t = 0.0;
                CHECK(sslplan_traj_orientation_total_time(&p.orientation, &t) == SSLPLAN_OK);
                CHECK_EQ(t, total);
                sslplan::State1d s{};
                CHECK(sslplan_traj_orientation_sample(&p.orientation, 0.5 * t, &s) == SSLPLAN_OK);
                CHECK_EQ(s.pos, fixture_number(&fx));
                CHECK_EQ(s.vel, fixture_number(&fx));
            } else {
                CHECK(p.has_orientation == 0);
            }
        }
    }
    // Errors: an unknown team, a NaN in the world (every robot stops), moving the handle.
    CHECK_THROWS(sslplan::TeamPlanner(7), SSLPLAN_ERROR_INVALID_ARGUMENT, "team 7 is unknown");
    world.robots.at(0).vel.y = std::numeric_limits<double>::quiet_NaN();
    std::vector<sslplan::MoveRequest> one = {sslplan::move_to(0, {0.0, 0.0})};
    CHECK_THROWS(planner.plan(world, one), SSLPLAN_ERROR_INVALID_ARGUMENT,
                 "invalid world snapshot");
    world.robots.at(0).vel.y = 0.0;
    sslplan::TeamPlanner moved = std::move(planner);
    CHECK(moved.plan(world, one).at(0).status == SSLPLAN_OK);
}

void test_errors() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const sslplan::Limits ok{3.0, 3.0};
    CHECK_THROWS(sslplan::Traj2d({0.0, 0.0}, {0.0, nan}, {1.0, 1.0}, ok),
                 SSLPLAN_ERROR_INVALID_ARGUMENT, "sslplan_traj2d_new: v0.y must be a finite");
    CHECK_THROWS(sslplan::Traj1d(0.0, 0.0, 1.0, {0.0, 1.0}), SSLPLAN_ERROR_INVALID_ARGUMENT,
                 "vmax must be greater than 0");
    CHECK_THROWS(sslplan::TrajOrientation(nan, 0.0, 1.0, ok), SSLPLAN_ERROR_INVALID_ARGUMENT,
                 "s0");
    const sslplan::Traj2d traj({0.0, 0.0}, {0.0, 0.0}, {1.0, 0.0}, ok);
    CHECK_THROWS(traj.state(nan), SSLPLAN_ERROR_INVALID_ARGUMENT, "NaN");
    CHECK_THROWS(sslplan::pass_grid(SSLPLAN_DIVISION_B, 0.0), SSLPLAN_ERROR_INVALID_ARGUMENT,
                 "grid cell");
    sslplan::PassSituation situation;
    situation.division = 5;
    CHECK_THROWS(sslplan::rate_targets(situation, {{1.0, 1.0}}), SSLPLAN_ERROR_INVALID_ARGUMENT,
                 "division 5 is unknown");
    situation.division = SSLPLAN_DIVISION_A;
    situation.opponents.assign(33, sslplan::Opponent{{1.0, 1.0}, {0.0, 0.0}});
    CHECK_THROWS(sslplan::rate_targets(situation, {{1.0, 1.0}}), SSLPLAN_ERROR_SIZE,
                 "33 opponents");
    // A wrapped trajectory the library never filled.
    const sslplan::Composed2d unfilled{sslplan_composed2d{}};
    CHECK_THROWS(unfilled.total_time(), SSLPLAN_ERROR_INVALID_ARGUMENT, "was not filled");
    // The C functions directly: a NULL pointer and a wrong size.
    CHECK(sslplan_traj2d_total_time(&traj.raw(), nullptr) == SSLPLAN_ERROR_NULL_POINTER);
    situation.opponents.clear();
    const sslplan_pass_situation s = situation.c_view();
    std::vector<double> out(10);
    CHECK(sslplan_rate_grid(&s, 0.5, SSLPLAN_SCORE_S_PASS, out.data(), out.size()) ==
          SSLPLAN_ERROR_SIZE);
    CHECK(sslplan::detail::last_error().find("the grid has 24 x 18 = 432 cells") !=
          std::string::npos);
}

void test_printing() {
    std::ostringstream os;
    const sslplan::Traj2d traj({0.0, 0.0}, {0.0, 0.0}, {3.0, 4.0}, {2.0, 1.0});
    os << traj << " " << traj.state(1.0);
    CHECK(os.str() == "Traj2d{total_time 4.5 s, end (3, 4)} "
                      "{pos (0.3, 0.4), vel (0.6, 0.8), acc (0.6, 0.8)}");
    std::ostringstream es;
    try {
        sslplan::Traj1d(0.0, 0.0, 1.0, {-1.0, 1.0});
    } catch (const sslplan::Error &e) {
        es << e;
    }
    CHECK(es.str().rfind("SSLPLAN_ERROR_INVALID_ARGUMENT: sslplan_traj1d_new: vmax", 0) == 0);
}

} // namespace

int main(int argc, char **argv) {
    fixture fx;
    if (argc != 2 || !fixture_open(&fx, argv[1])) {
        std::cerr << "usage: test_capi_cpp FIXTURE_FILE\n";
        return 2;
    }
    try {
        test_trajectories(fx);
        test_rating(fx);
        test_team(fx);
        test_errors();
        test_printing();
    } catch (const sslplan::Error &e) {
        std::cerr << "unexpected " << e << "\n";
        ++failed;
    }
    CHECK(!fx.broken);
    fixture_close(&fx);
    std::cout << "test_capi_cpp: " << passed << " passed, " << failed << " failed\n";
    return failed == 0 ? 0 : 1;
}
