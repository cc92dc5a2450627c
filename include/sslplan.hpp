// sslplan.hpp: the C++17 wrapper of libsslplan (header-only, over include/sslplan.h).
//
// * Errors are exceptions: every failing call throws sslplan::Error, which carries the
//   status and the library's message (what()).
// * Values are the C structs themselves (sslplan::Vec2 is sslplan_vec2, ...), so arrays
//   pass to the library without copies; operator<< prints each of them.
// * Trajectories are value types holding the C struct (copy freely). The team planner is
//   an RAII handle (move-only), freed in its destructor.
// * Units are SI (m, s, rad); the field center is the origin, x towards the opponent goal.
// * Thread safety as in sslplan.h: trajectories are plain data; one TeamPlanner per
//   thread (or per team), never the same one from two threads at once.
#ifndef SSLPLAN_HPP
#define SSLPLAN_HPP

#include "sslplan.h"

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// The C structs live in the global namespace, so their operator<< does too (found by
// argument-dependent lookup).
inline std::ostream &operator<<(std::ostream &os, const sslplan_vec2 &v) {
    return os << "(" << v.x << ", " << v.y << ")";
}

inline std::ostream &operator<<(std::ostream &os, const sslplan_limits &l) {
    return os << "{vmax " << l.vmax << ", amax " << l.amax << "}";
}

inline std::ostream &operator<<(std::ostream &os, const sslplan_state1d &s) {
    return os << "{pos " << s.pos << ", vel " << s.vel << ", acc " << s.acc << "}";
}

inline std::ostream &operator<<(std::ostream &os, const sslplan_state2d &s) {
    return os << "{pos " << s.pos << ", vel " << s.vel << ", acc " << s.acc << "}";
}

inline std::ostream &operator<<(std::ostream &os, const sslplan_rating &r) {
    return os << "{p_angle " << r.p_angle << ", p_dist_goal " << r.p_dist_goal
              << ", p_dist_pass " << r.p_dist_pass << ", p_pass " << r.p_pass << ", p_goal "
              << r.p_goal << ", s_rgoal " << r.s_rgoal << ", s_pass " << r.s_pass << "}";
}

inline std::ostream &operator<<(std::ostream &os, const sslplan_plan &p) {
    os << "{id " << p.id << ", ";
    if (p.status != SSLPLAN_OK) {
        return os << sslplan_status_name(p.status) << ": " << p.message << "}";
    }
    double total = 0.0, t_switch = 0.0;
    sslplan_state2d end{};
    sslplan_composed2d_total_time(&p.trajectory, &total);
    sslplan_composed2d_switch_time(&p.trajectory, &t_switch);
    sslplan_composed2d_sample(&p.trajectory, total, &end);
    os << "total_time " << total << " s, switch " << t_switch << " s, end " << end.pos;
    if (p.safety != SSLPLAN_SAFETY_FREE) {
        os << ", safety " << (p.safety == SSLPLAN_SAFETY_REDUCE_SPEED ? "reduce speed" : "brake");
    }
    return os << "}";
}

namespace sslplan {

using Vec2 = sslplan_vec2;
using Limits = sslplan_limits;
using State1d = sslplan_state1d;
using State2d = sslplan_state2d;
using Opponent = sslplan_opponent;
using RatingParams = sslplan_rating_params;
using Rating = sslplan_rating;
using PassGrid = sslplan_pass_grid;
using Field = sslplan_field;
using Robot = sslplan_robot;
using Ball = sslplan_ball;
using MoveRequest = sslplan_move_request;
using Plan = sslplan_plan;
using TeamModel = sslplan_team_model;

/// A failed library call: its status and message.
class Error : public std::runtime_error {
public:
    Error(sslplan_status status, const std::string &message)
        : std::runtime_error(message), status_(status) {}

    /// The status the library returned (never SSLPLAN_OK).
    sslplan_status status() const noexcept { return status_; }

private:
    sslplan_status status_;
};

namespace detail {

/// The message of the last failed call on this thread.
inline std::string last_error() {
    const std::size_t n = sslplan_last_error(nullptr, 0);
    std::string message(n + 1, '\0');
    sslplan_last_error(&message[0], message.size());
    message.resize(n);
    return message;
}

/// Throws sslplan::Error unless `status` is SSLPLAN_OK.
inline void check(sslplan_status status) {
    if (status != SSLPLAN_OK) {
        throw Error(status, last_error());
    }
}

} // namespace detail

/// A 1D time-optimal trajectory from (s0 m, v0 m/s) to rest at s1 m.
class Traj1d {
public:
    Traj1d(double s0, double v0, double s1, Limits limits) {
        detail::check(sslplan_traj1d_new(s0, v0, s1, limits, &raw_));
    }
    /// State at t (s); clamped to the start before 0 and to the target after the end.
    State1d state(double t) const {
        State1d s{};
        detail::check(sslplan_traj1d_sample(&raw_, t, &s));
        return s;
    }
    /// Duration (s).
    double total_time() const {
        double t = 0.0;
        detail::check(sslplan_traj1d_total_time(&raw_, &t));
        return t;
    }
    const sslplan_traj1d &raw() const noexcept { return raw_; }

private:
    sslplan_traj1d raw_;
};

/// A synchronized 2D time-optimal trajectory from (s0 m, v0 m/s) to rest at s1 m.
class Traj2d {
public:
    Traj2d(Vec2 s0, Vec2 v0, Vec2 s1, Limits limits) {
        detail::check(sslplan_traj2d_new(s0, v0, s1, limits, &raw_));
    }
    /// State at t (s); clamped to the start before 0 and to the target after the end.
    State2d state(double t) const {
        State2d s{};
        detail::check(sslplan_traj2d_sample(&raw_, t, &s));
        return s;
    }
    /// Duration (s).
    double total_time() const {
        double t = 0.0;
        detail::check(sslplan_traj2d_total_time(&raw_, &t));
        return t;
    }
    const sslplan_traj2d &raw() const noexcept { return raw_; }

private:
    sslplan_traj2d raw_;
};

/// An orientation trajectory from (s0 rad, v0 rad/s) to rest at s1 rad, the short way.
class TrajOrientation {
public:
    TrajOrientation(double s0, double v0, double s1, Limits limits) {
        detail::check(sslplan_traj_orientation_new(s0, v0, s1, limits, &raw_));
    }
    /// State at t (s), the angle wrapped to (-pi, pi].
    State1d state(double t) const {
        State1d s{};
        detail::check(sslplan_traj_orientation_sample(&raw_, t, &s));
        return s;
    }
    /// Duration (s).
    double total_time() const {
        double t = 0.0;
        detail::check(sslplan_traj_orientation_total_time(&raw_, &t));
        return t;
    }
    const sslplan_traj_orientation &raw() const noexcept { return raw_; }

private:
    sslplan_traj_orientation raw_;
};

/// A two-part trajectory: `first` until the switch time, then on to rest at a
/// destination. Plans hold one.
class Composed2d {
public:
    /// Follows `first` until `t_switch` (s), then to rest at `dest` (m) under `limits`.
    Composed2d(const Traj2d &first, double t_switch, Vec2 dest, Limits limits) {
        detail::check(sslplan_composed2d_new(&first.raw(), t_switch, dest, limits, &raw_));
    }
    /// Wraps a trajectory the library filled (checked on first use).
    explicit Composed2d(const sslplan_composed2d &raw) : raw_(raw) {}
    /// State at t (s from the start).
    State2d state(double t) const {
        State2d s{};
        detail::check(sslplan_composed2d_sample(&raw_, t, &s));
        return s;
    }
    /// Duration (s).
    double total_time() const {
        double t = 0.0;
        detail::check(sslplan_composed2d_total_time(&raw_, &t));
        return t;
    }
    /// Switch time (s; the total time without a second part).
    double switch_time() const {
        double t = 0.0;
        detail::check(sslplan_composed2d_switch_time(&raw_, &t));
        return t;
    }
    const sslplan_composed2d &raw() const noexcept { return raw_; }

private:
    sslplan_composed2d raw_;
};

/// The default parameters of the pass rating.
inline RatingParams default_rating_params() {
    RatingParams p{};
    detail::check(sslplan_rating_params_default(&p));
    return p;
}

/// A situation to rate (we attack the goal at positive x).
struct PassSituation {
    /// SSLPLAN_DIVISION_A or SSLPLAN_DIVISION_B.
    std::uint32_t division = SSLPLAN_DIVISION_A;
    /// The pass origin, normally the ball (m).
    Vec2 origin{0.0, 0.0};
    /// The opponents (m, m/s).
    std::vector<Opponent> opponents;
    /// The rating parameters.
    RatingParams params = default_rating_params();

    /// The C view of this situation (valid while `*this` is unchanged).
    sslplan_pass_situation c_view() const noexcept {
        sslplan_pass_situation s{};
        s.division = division;
        s.origin = origin;
        s.opponents = opponents.data();
        s.num_opponents = opponents.size();
        s.params = params;
        return s;
    }
};

/// Rates each target (m) of the situation.
inline std::vector<Rating> rate_targets(const PassSituation &situation,
                                        const std::vector<Vec2> &targets) {
    std::vector<Rating> out(targets.size());
    const sslplan_pass_situation s = situation.c_view();
    detail::check(
        sslplan_rate_targets(&s, targets.data(), targets.size(), out.data(), out.size()));
    return out;
}

/// The grid of `cell`-metre cells over the playing area of `division`.
inline PassGrid pass_grid(std::uint32_t division, double cell) {
    PassGrid g{};
    detail::check(sslplan_pass_grid_new(division, cell, &g));
    return g;
}

/// The score `score` (an SSLPLAN_SCORE_* code) of every cell of the grid of `cell`-metre
/// cells (index iy * nx + ix; see pass_grid).
inline std::vector<double> rate_grid(const PassSituation &situation, double cell,
                                     std::uint32_t score) {
    const PassGrid g = pass_grid(situation.division, cell);
    std::vector<double> out(g.nx * g.ny);
    const sslplan_pass_situation s = situation.c_view();
    detail::check(sslplan_rate_grid(&s, cell, score, out.data(), out.size()));
    return out;
}

/// The field geometry of a division (SSLPLAN_DIVISION_A or _B).
inline Field default_field(std::uint32_t division) {
    Field f{};
    detail::check(sslplan_field_default(division, &f));
    return f;
}

/// The default team model.
inline TeamModel default_team_model() {
    TeamModel m;
    detail::check(sslplan_team_model_default(&m));
    return m;
}

/// A request to move robot `id` to `dest` (m) with the model's limits; set `options`
/// (SSLPLAN_MOVE_*) and the matching fields for more.
inline MoveRequest move_to(std::uint32_t id, Vec2 dest) {
    MoveRequest r{};
    r.id = id;
    r.dest = dest;
    return r;
}

/// One frame of the world (both teams' robots, the ball, the game state).
struct World {
    /// Time of the snapshot (s, monotonic).
    double time = 0.0;
    /// Field geometry (m).
    Field field = default_field(SSLPLAN_DIVISION_A);
    /// Robots of both teams.
    std::vector<Robot> robots;
    /// Whether the ball is seen.
    bool has_ball = false;
    /// The ball, when seen (m, m/s).
    Ball ball{};
    /// SSLPLAN_GAME_HALT, SSLPLAN_GAME_STOP or SSLPLAN_GAME_PLAY.
    std::uint32_t game = SSLPLAN_GAME_PLAY;

    /// The C view of this world (valid while `*this` is unchanged).
    sslplan_world c_view() const noexcept {
        sslplan_world w{};
        w.time = time;
        w.field = field;
        w.robots = robots.data();
        w.num_robots = robots.size();
        w.has_ball = has_ball ? 1u : 0u;
        w.ball = ball;
        w.game = game;
        return w;
    }
};

/// One team's planner (RAII; move-only). Use it from one thread at a time.
class TeamPlanner {
public:
    /// The planner of `team` (SSLPLAN_TEAM_BLUE or _YELLOW).
    explicit TeamPlanner(std::uint32_t team, const TeamModel &model = default_team_model()) {
        detail::check(sslplan_team_planner_new(team, &model, &handle_));
    }
    ~TeamPlanner() { sslplan_team_planner_free(handle_); }
    TeamPlanner(const TeamPlanner &) = delete;
    TeamPlanner &operator=(const TeamPlanner &) = delete;
    TeamPlanner(TeamPlanner &&other) noexcept
        : handle_(std::exchange(other.handle_, nullptr)), plans_(std::move(other.plans_)) {}
    TeamPlanner &operator=(TeamPlanner &&other) noexcept {
        if (this != &other) {
            sslplan_team_planner_free(handle_);
            handle_ = std::exchange(other.handle_, nullptr);
            plans_ = std::move(other.plans_);
        }
        return *this;
    }

    /// Plan robots in parallel on a thread pool (the default) or on the calling thread.
    void set_parallel(bool parallel) {
        detail::check(sslplan_team_planner_set_parallel(handle_, parallel ? 1u : 0u));
    }

    /// One plan per request, in request order; a plan whose status is not SSLPLAN_OK
    /// means "stop this robot". The vector is reused by the next call (no allocation once
    /// it has grown).
    const std::vector<Plan> &plan(const World &world, const std::vector<MoveRequest> &requests) {
        plans_.resize(requests.size());
        const sslplan_world w = world.c_view();
        detail::check(sslplan_team_planner_plan(handle_, &w, requests.data(), requests.size(),
                                                plans_.data()));
        return plans_;
    }

    sslplan_team_planner *raw() const noexcept { return handle_; }

private:
    sslplan_team_planner *handle_ = nullptr;
    std::vector<Plan> plans_;
};

/// The planned trajectory of a plan with status SSLPLAN_OK.
inline Composed2d trajectory(const Plan &plan) { return Composed2d(plan.trajectory); }

inline std::ostream &operator<<(std::ostream &os, const Traj1d &t) {
    return os << "Traj1d{total_time " << t.total_time() << " s, end " << t.state(t.total_time())
              << "}";
}

inline std::ostream &operator<<(std::ostream &os, const Traj2d &t) {
    return os << "Traj2d{total_time " << t.total_time() << " s, end "
              << t.state(t.total_time()).pos << "}";
}

inline std::ostream &operator<<(std::ostream &os, const TrajOrientation &t) {
    return os << "TrajOrientation{total_time " << t.total_time() << " s, end "
              << t.state(t.total_time()).pos << " rad}";
}

inline std::ostream &operator<<(std::ostream &os, const Composed2d &t) {
    return os << "Composed2d{switch " << t.switch_time() << " s, total_time " << t.total_time()
              << " s, end " << t.state(t.total_time()).pos << "}";
}

inline std::ostream &operator<<(std::ostream &os, const Error &e) {
    return os << sslplan_status_name(e.status()) << ": " << e.what();
}

} // namespace sslplan

#endif // SSLPLAN_HPP
