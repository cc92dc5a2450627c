/*
 * C test of libsslplan: every result equals what the Rust API gives for the same input
 * (the fixture), and bad input gives an error status with a message. Built with
 * AddressSanitizer by scripts/test-c.sh. Usage: test_capi FIXTURE_FILE
 */
#include "sslplan.h"
#include "fixture.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int passed = 0;
static int failed = 0;

#define CHECK(cond)                                                                    \
    do {                                                                               \
        if (cond) {                                                                    \
            passed++;                                                                  \
        } else {                                                                       \
            failed++;                                                                  \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);  \
        }                                                                              \
    } while (0)

/* Values must be bit-for-bit those of the Rust API (same code, IEEE arithmetic). */
#define CHECK_EQ(got, want)                                                            \
    do {                                                                               \
        double got_ = (got), want_ = (want);                                           \
        if (got_ == want_) {                                                           \
            passed++;                                                                  \
        } else {                                                                       \
            failed++;                                                                  \
            fprintf(stderr, "%s:%d: %s = %.17g, the Rust API gives %.17g\n", __FILE__, \
                    __LINE__, #got, got_, want_);                                      \
        }                                                                              \
    } while (0)

static sslplan_vec2 read_vec(fixture *fx) {
    sslplan_vec2 v;
    v.x = fixture_number(fx);
    v.y = fixture_number(fx);
    return v;
}

static sslplan_limits read_limits(fixture *fx) {
    sslplan_limits l;
    l.vmax = fixture_number(fx);
    l.amax = fixture_number(fx);
    return l;
}

static void check_state2d(fixture *fx, sslplan_state2d s) {
    CHECK_EQ(s.pos.x, fixture_number(fx));
    CHECK_EQ(s.pos.y, fixture_number(fx));
    CHECK_EQ(s.vel.x, fixture_number(fx));
    CHECK_EQ(s.vel.y, fixture_number(fx));
    CHECK_EQ(s.acc.x, fixture_number(fx));
    CHECK_EQ(s.acc.y, fixture_number(fx));
}

static void check_state1d(fixture *fx, sslplan_state1d s) {
    CHECK_EQ(s.pos, fixture_number(fx));
    CHECK_EQ(s.vel, fixture_number(fx));
    CHECK_EQ(s.acc, fixture_number(fx));
}

static void test_traj2d(fixture *fx) {
    size_t n, k, i, j;
    fixture_section(fx, "traj2d");
    n = fixture_count(fx);
    k = fixture_count(fx);
    for (i = 0; i < n && !fx->broken; i++) {
        sslplan_traj2d traj;
        sslplan_vec2 s0 = read_vec(fx), v0 = read_vec(fx), s1 = read_vec(fx);
        sslplan_limits l = read_limits(fx);
        double total = -1.0;
        CHECK(sslplan_traj2d_new(s0, v0, s1, l, &traj) == SSLPLAN_OK);
        CHECK(sslplan_traj2d_total_time(&traj, &total) == SSLPLAN_OK);
        CHECK_EQ(total, fixture_number(fx));
        for (j = 0; j < k; j++) {
            sslplan_state2d s;
            memset(&s, 0, sizeof s);
            CHECK(sslplan_traj2d_sample(&traj, fixture_number(fx), &s) == SSLPLAN_OK);
            check_state2d(fx, s);
        }
    }
}

/* The 1D and orientation sections have the same shape. */
static void test_one_axis(fixture *fx, int orientation) {
    size_t n, k, i, j;
    fixture_section(fx, orientation ? "orientation" : "traj1d");
    n = fixture_count(fx);
    k = fixture_count(fx);
    for (i = 0; i < n && !fx->broken; i++) {
        sslplan_traj1d t1;
        sslplan_traj_orientation to;
        double s0 = fixture_number(fx), v0 = fixture_number(fx), s1 = fixture_number(fx);
        sslplan_limits l = read_limits(fx);
        double total = -1.0;
        if (orientation) {
            CHECK(sslplan_traj_orientation_new(s0, v0, s1, l, &to) == SSLPLAN_OK);
            CHECK(sslplan_traj_orientation_total_time(&to, &total) == SSLPLAN_OK);
        } else {
            CHECK(sslplan_traj1d_new(s0, v0, s1, l, &t1) == SSLPLAN_OK);
            CHECK(sslplan_traj1d_total_time(&t1, &total) == SSLPLAN_OK);
        }
        CHECK_EQ(total, fixture_number(fx));
        for (j = 0; j < k; j++) {
            sslplan_state1d s;
            double t = fixture_number(fx);
            memset(&s, 0, sizeof s);
            if (orientation) {
                CHECK(sslplan_traj_orientation_sample(&to, t, &s) == SSLPLAN_OK);
            } else {
                CHECK(sslplan_traj1d_sample(&t1, t, &s) == SSLPLAN_OK);
            }
            check_state1d(fx, s);
        }
    }
}

static void test_composed(fixture *fx) {
    size_t n, k, i, j;
    fixture_section(fx, "composed");
    n = fixture_count(fx);
    k = fixture_count(fx);
    for (i = 0; i < n && !fx->broken; i++) {
        sslplan_traj2d first;
        sslplan_composed2d c;
        sslplan_vec2 s0 = read_vec(fx), v0 = read_vec(fx), s1 = read_vec(fx);
        sslplan_limits l = read_limits(fx);
        double t_switch = fixture_number(fx);
        sslplan_vec2 dest = read_vec(fx);
        sslplan_limits l2 = read_limits(fx);
        double total = -1.0, sw = -1.0;
        CHECK(sslplan_traj2d_new(s0, v0, s1, l, &first) == SSLPLAN_OK);
        CHECK(sslplan_composed2d_new(&first, t_switch, dest, l2, &c) == SSLPLAN_OK);
        CHECK(sslplan_composed2d_total_time(&c, &total) == SSLPLAN_OK);
        CHECK(sslplan_composed2d_switch_time(&c, &sw) == SSLPLAN_OK);
        CHECK_EQ(total, fixture_number(fx));
        CHECK_EQ(sw, fixture_number(fx));
        for (j = 0; j < k; j++) {
            sslplan_state2d s;
            memset(&s, 0, sizeof s);
            CHECK(sslplan_composed2d_sample(&c, fixture_number(fx), &s) == SSLPLAN_OK);
            check_state2d(fx, s);
        }
    }
}

enum { MAX_TARGETS = 64, MAX_OPP = 16 };

static void test_rating(fixture *fx) {
    sslplan_opponent opponents[MAX_OPP];
    sslplan_vec2 targets[MAX_TARGETS];
    double want[MAX_TARGETS][7];
    sslplan_rating got[MAX_TARGETS];
    sslplan_pass_situation situation;
    size_t n_opp, n, i;
    memset(&situation, 0, sizeof situation);
    fixture_section(fx, "rating");
    n_opp = fixture_count(fx);
    n = fixture_count(fx);
    if (n_opp > MAX_OPP || n > MAX_TARGETS) {
        fx->broken = 1;
        return;
    }
    situation.division = SSLPLAN_DIVISION_A;
    situation.origin = read_vec(fx);
    for (i = 0; i < n_opp; i++) {
        opponents[i].pos = read_vec(fx);
        opponents[i].vel = read_vec(fx);
    }
    situation.opponents = opponents;
    situation.num_opponents = n_opp;
    CHECK(sslplan_rating_params_default(&situation.params) == SSLPLAN_OK);
    for (i = 0; i < n; i++) {
        size_t s;
        targets[i] = read_vec(fx);
        for (s = 0; s < 7; s++) {
            want[i][s] = fixture_number(fx);
        }
    }
    CHECK(sslplan_rate_targets(&situation, targets, n, got, MAX_TARGETS) == SSLPLAN_OK);
    for (i = 0; i < n; i++) {
        CHECK_EQ(got[i].p_angle, want[i][0]);
        CHECK_EQ(got[i].p_dist_goal, want[i][1]);
        CHECK_EQ(got[i].p_dist_pass, want[i][2]);
        CHECK_EQ(got[i].p_pass, want[i][3]);
        CHECK_EQ(got[i].p_goal, want[i][4]);
        CHECK_EQ(got[i].s_rgoal, want[i][5]);
        CHECK_EQ(got[i].s_pass, want[i][6]);
    }
    /* Wrong sizes. */
    CHECK(sslplan_rate_targets(&situation, targets, n, got, n - 1) == SSLPLAN_ERROR_SIZE);
    situation.num_opponents = 33;
    CHECK(sslplan_rate_targets(&situation, targets, n, got, n) == SSLPLAN_ERROR_SIZE);
    situation.num_opponents = n_opp;

    for (i = 0; i < 2 && !fx->broken; i++) {
        sslplan_pass_grid grid;
        double cell, *values;
        unsigned score;
        size_t nx, ny, c;
        fixture_section(fx, "grid");
        cell = fixture_number(fx);
        score = (unsigned)fixture_count(fx);
        nx = fixture_count(fx);
        ny = fixture_count(fx);
        CHECK(sslplan_pass_grid_new(SSLPLAN_DIVISION_A, cell, &grid) == SSLPLAN_OK);
        CHECK(grid.nx == nx && grid.ny == ny);
        values = (double *)malloc(nx * ny * sizeof(double));
        if (values == NULL) {
            fx->broken = 1;
            return;
        }
        CHECK(sslplan_rate_grid(&situation, cell, score, values, nx * ny) == SSLPLAN_OK);
        for (c = 0; c < nx * ny; c++) {
            CHECK_EQ(values[c], fixture_number(fx));
        }
        CHECK(sslplan_rate_grid(&situation, cell, score, values, nx * ny - 1) ==
              SSLPLAN_ERROR_SIZE);
        CHECK(sslplan_rate_grid(&situation, cell, 7, values, nx * ny) ==
              SSLPLAN_ERROR_INVALID_ARGUMENT);
        free(values);
    }
}

/* The message of the last error, which must start with `prefix`. */
static int last_error_starts_with(const char *prefix) {
    char buf[256];
    size_t n = sslplan_last_error(buf, sizeof buf);
    if (n == 0 || strncmp(buf, prefix, strlen(prefix)) != 0) {
        fprintf(stderr, "last error \"%s\" does not start with \"%s\"\n", buf, prefix);
        return 0;
    }
    return 1;
}

static void test_errors(void) {
    sslplan_traj2d traj;
    sslplan_traj1d zeroed;
    sslplan_state2d s;
    sslplan_vec2 zero = {0.0, 0.0}, one = {1.0, 1.0}, nan_vec = {0.0, 0.0};
    sslplan_limits ok = {3.0, 3.0}, bad = {3.0, -1.0};
    sslplan_pass_situation situation;
    sslplan_rating rating;
    double total;
    char small[8];
    size_t n;

    nan_vec.y = nan("");
    CHECK(sslplan_traj2d_new(zero, nan_vec, one, ok, &traj) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_traj2d_new: v0.y must be a finite number"));
    CHECK(sslplan_traj2d_new(zero, zero, one, bad, &traj) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_traj2d_new: amax must be greater than 0"));
    CHECK(sslplan_traj2d_new(zero, zero, one, ok, NULL) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(last_error_starts_with("sslplan_traj2d_new: out is a null pointer"));
    CHECK(sslplan_traj2d_new(zero, zero, one, ok, &traj) == SSLPLAN_OK);
    CHECK(sslplan_traj2d_sample(&traj, nan(""), &s) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(sslplan_traj2d_sample(NULL, 0.0, &s) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(sslplan_traj2d_total_time(&traj, NULL) == SSLPLAN_ERROR_NULL_POINTER);
    memset(&zeroed, 0, sizeof zeroed);
    CHECK(sslplan_traj1d_total_time(&zeroed, &total) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_traj1d_total_time: traj was not filled"));

    /* The message is cut to the buffer; the full length is returned. */
    CHECK(sslplan_traj2d_new(zero, zero, one, ok, NULL) == SSLPLAN_ERROR_NULL_POINTER);
    n = sslplan_last_error(small, sizeof small);
    CHECK(n == strlen("sslplan_traj2d_new: out is a null pointer"));
    CHECK(strcmp(small, "sslplan") == 0);
    CHECK(sslplan_last_error(NULL, 0) == n);
    CHECK(strcmp(sslplan_status_name(SSLPLAN_ERROR_SIZE), "SSLPLAN_ERROR_SIZE") == 0);
    CHECK(sslplan_abi_version() == SSLPLAN_ABI_VERSION);

    memset(&situation, 0, sizeof situation);
    CHECK(sslplan_rating_params_default(&situation.params) == SSLPLAN_OK);
    situation.division = 7;
    CHECK(sslplan_rate_targets(&situation, &one, 1, &rating, 1) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_rate_targets: division 7 is unknown"));
    situation.division = SSLPLAN_DIVISION_B;
    situation.origin.x = nan("");
    CHECK(sslplan_rate_targets(&situation, &one, 1, &rating, 1) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    situation.origin.x = 0.0;
    situation.num_opponents = 2; /* but no array */
    CHECK(sslplan_rate_targets(&situation, &one, 1, &rating, 1) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(last_error_starts_with("sslplan_rate_targets: situation->opponents is a null pointer"));
    situation.num_opponents = 0;
    situation.params.goal_floor = 2.0;
    CHECK(sslplan_rate_targets(&situation, &one, 1, &rating, 1) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_rate_targets: params.goal_floor"));
    CHECK(sslplan_rate_targets(NULL, &one, 1, &rating, 1) == SSLPLAN_ERROR_NULL_POINTER);
}

enum { MAX_ROBOTS = 16, MAX_REQUESTS = 8 };

/* Reads one frame's world and requests; returns the number of requests. */
static size_t read_frame(fixture *fx, size_t n_req, sslplan_world *world,
                         sslplan_robot robots[MAX_ROBOTS],
                         sslplan_move_request requests[MAX_REQUESTS]) {
    size_t i, n_robots;
    fixture_section(fx, "frame");
    world->time = fixture_number(fx);
    n_robots = fixture_count(fx);
    if (n_robots > MAX_ROBOTS || n_req > MAX_REQUESTS) {
        fx->broken = 1;
        return 0;
    }
    CHECK(sslplan_field_default(SSLPLAN_DIVISION_A, &world->field) == SSLPLAN_OK);
    world->has_ball = 1;
    world->ball.pos = read_vec(fx);
    world->ball.vel = read_vec(fx);
    world->game = SSLPLAN_GAME_PLAY;
    for (i = 0; i < n_robots; i++) {
        robots[i].team = (uint32_t)fixture_count(fx) ? SSLPLAN_TEAM_YELLOW : SSLPLAN_TEAM_BLUE;
        robots[i].id = (uint32_t)fixture_count(fx);
        robots[i].pos = read_vec(fx);
        robots[i].vel = read_vec(fx);
        robots[i].orientation = fixture_number(fx);
        robots[i].angular_vel = fixture_number(fx);
    }
    world->robots = robots;
    world->num_robots = n_robots;
    for (i = 0; i < n_req; i++) {
        sslplan_move_request *q = &requests[i];
        double priority = 0.0;
        memset(q, 0, sizeof *q);
        q->id = (uint32_t)fixture_count(fx);
        q->dest = read_vec(fx);
        if (fixture_optional(fx, &q->orientation)) {
            q->options |= SSLPLAN_MOVE_ORIENTATION;
        }
        if (fixture_optional(fx, &q->limits.vmax)) {
            q->options |= SSLPLAN_MOVE_LIMITS;
        }
        fixture_optional(fx, &q->limits.amax);
        if (fixture_optional(fx, &priority)) {
            q->options |= SSLPLAN_MOVE_PRIORITY;
            q->priority = (uint32_t)priority;
        }
    }
    return n_req;
}

static void check_plan(fixture *fx, const sslplan_plan *plan, size_t k) {
    char word[64];
    size_t j;
    CHECK(plan->id == (uint32_t)fixture_count(fx));
    fixture_word(fx, word);
    if (strcmp(word, "ok") != 0) {
        CHECK(plan->status != SSLPLAN_OK);
        CHECK(plan->message[0] != '\0');
        /* Robot 9 is not on the field: no plan, stop it. */
        CHECK(plan->id != 9 || plan->status == SSLPLAN_ERROR_NO_PLAN);
        return;
    }
    CHECK(plan->status == SSLPLAN_OK);
    {
        double total = -1.0, sw = -1.0, want_total = fixture_number(fx);
        CHECK(sslplan_composed2d_total_time(&plan->trajectory, &total) == SSLPLAN_OK);
        CHECK(sslplan_composed2d_switch_time(&plan->trajectory, &sw) == SSLPLAN_OK);
        CHECK_EQ(total, want_total);
        CHECK_EQ(sw, fixture_number(fx));
    }
    for (j = 0; j < k; j++) {
        sslplan_state2d s;
        memset(&s, 0, sizeof s);
        CHECK(sslplan_composed2d_sample(&plan->trajectory, fixture_number(fx), &s) == SSLPLAN_OK);
        check_state2d(fx, s);
    }
    fixture_section(fx, "orientation");
    {
        double total = 0.0;
        if (fixture_optional(fx, &total)) {
            double t = -1.0;
            sslplan_state1d s;
            CHECK(plan->has_orientation);
            CHECK(sslplan_traj_orientation_total_time(&plan->orientation, &t) == SSLPLAN_OK);
            CHECK_EQ(t, total);
            CHECK(sslplan_traj_orientation_sample(&plan->orientation, 0.5 * t, &s) == SSLPLAN_OK);
            CHECK_EQ(s.pos, fixture_number(fx));
            CHECK_EQ(s.vel, fixture_number(fx));
        } else {
            CHECK(!plan->has_orientation);
        }
    }
}

/* Bad input to the planner: error statuses, never a crash. */
static void test_team_errors(sslplan_team_planner *planner, sslplan_world world,
                             sslplan_robot *robots, const sslplan_move_request *requests,
                             size_t n) {
    sslplan_plan plans[MAX_REQUESTS];
    sslplan_move_request bad[MAX_REQUESTS];
    sslplan_team_model model;
    sslplan_team_planner *other = NULL;
    double saved = robots[0].pos.x;

    CHECK(sslplan_team_planner_plan(NULL, &world, requests, n, plans) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(sslplan_team_planner_plan(planner, NULL, requests, n, plans) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(sslplan_team_planner_plan(planner, &world, NULL, n, plans) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(sslplan_team_planner_plan(planner, &world, requests, n, NULL) == SSLPLAN_ERROR_NULL_POINTER);
    CHECK(sslplan_team_planner_plan(planner, &world, requests, SSLPLAN_MAX_REQUESTS + 1, plans) ==
          SSLPLAN_ERROR_SIZE);
    world.num_robots = SSLPLAN_MAX_ROBOTS + 1;
    CHECK(sslplan_team_planner_plan(planner, &world, requests, n, plans) == SSLPLAN_ERROR_SIZE);
    world.num_robots = 2;
    world.game = 9;
    CHECK(sslplan_team_planner_plan(planner, &world, requests, n, plans) ==
          SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_team_planner_plan: world->game 9 is unknown"));
    world.game = SSLPLAN_GAME_PLAY;
    robots[0].pos.x = nan("");
    CHECK(sslplan_team_planner_plan(planner, &world, requests, n, plans) ==
          SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_team_planner_plan: invalid world snapshot"));
    CHECK(plans[0].status == SSLPLAN_ERROR_INVALID_ARGUMENT);
    robots[0].pos.x = saved;
    memcpy(bad, requests, n * sizeof *requests);
    bad[0].options = 0x80;
    CHECK(sslplan_team_planner_plan(planner, &world, bad, n, plans) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    bad[0].options = SSLPLAN_MOVE_LIMITS;
    bad[0].limits.vmax = -1.0;
    CHECK(sslplan_team_planner_plan(planner, &world, bad, n, plans) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(last_error_starts_with("sslplan_team_planner_plan: requests[0].limits: vmax"));
    world.game = SSLPLAN_GAME_HALT;
    CHECK(sslplan_team_planner_plan(planner, &world, requests, n, plans) == SSLPLAN_OK);
    CHECK(plans[0].status == SSLPLAN_ERROR_NO_PLAN);

    CHECK(sslplan_team_model_default(&model) == SSLPLAN_OK);
    CHECK(sslplan_team_planner_new(3, &model, &other) == SSLPLAN_ERROR_INVALID_ARGUMENT);
    CHECK(other == NULL);
    CHECK(sslplan_team_planner_new(SSLPLAN_TEAM_BLUE, &model, NULL) == SSLPLAN_ERROR_NULL_POINTER);
    {
        sslplan_limits bad_limits = {0.0, 1.0}, ok = {3.0, 3.0};
        CHECK(sslplan_team_model_set_limits(&model, bad_limits, ok) ==
              SSLPLAN_ERROR_INVALID_ARGUMENT);
    }
    memset(&model, 0, sizeof model);
    CHECK(sslplan_team_planner_new(SSLPLAN_TEAM_BLUE, &model, &other) ==
          SSLPLAN_ERROR_INVALID_ARGUMENT);
    sslplan_team_planner_free(NULL);
}

static void test_team(fixture *fx) {
    sslplan_team_model model;
    sslplan_team_planner *planner = NULL;
    sslplan_world world;
    sslplan_robot robots[MAX_ROBOTS];
    sslplan_move_request requests[MAX_REQUESTS];
    sslplan_plan plans[MAX_REQUESTS];
    size_t frames, n_req, k, f, i;
    memset(&world, 0, sizeof world);
    fixture_section(fx, "team");
    frames = fixture_count(fx);
    n_req = fixture_count(fx);
    k = fixture_count(fx);
    CHECK(sslplan_team_model_default(&model) == SSLPLAN_OK);
    CHECK(sslplan_team_planner_new(SSLPLAN_TEAM_BLUE, &model, &planner) == SSLPLAN_OK);
    if (planner == NULL) {
        return;
    }
    CHECK(sslplan_team_planner_set_parallel(planner, 0) == SSLPLAN_OK);
    for (f = 0; f < frames && !fx->broken; f++) {
        size_t n = read_frame(fx, n_req, &world, robots, requests);
        CHECK(sslplan_team_planner_plan(planner, &world, requests, n, plans) == SSLPLAN_OK);
        for (i = 0; i < n && !fx->broken; i++) {
            check_plan(fx, &plans[i], k);
        }
    }
    test_team_errors(planner, world, robots, requests, n_req);
    sslplan_team_planner_free(planner);
}

int main(int argc, char **argv) {
    fixture fx;
    if (argc != 2 || !fixture_open(&fx, argv[1])) {
        fprintf(stderr, "usage: test_capi FIXTURE_FILE\n");
        return 2;
    }
    test_traj2d(&fx);
    test_one_axis(&fx, 0);
    test_one_axis(&fx, 1);
    test_composed(&fx);
    test_rating(&fx);
    test_team(&fx);
    test_errors();
    CHECK(!fx.broken);
    fixture_close(&fx);
    printf("test_capi: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
