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
    test_errors();
    CHECK(!fx.broken);
    fixture_close(&fx);
    printf("test_capi: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
