/*
 * Reader of the fixture written by `cargo run -p sslplan-capi --example fixture -- FILE`:
 * whitespace-separated tokens (section names, counts, numbers in Rust's shortest
 * round-trip form, which strtod reads back exactly). Shared by the C and C++ tests.
 */
#ifndef SSLPLAN_TEST_FIXTURE_H
#define SSLPLAN_TEST_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct fixture {
    FILE *file;
    int broken; /* set once a token was missing or malformed */
} fixture;

static inline int fixture_open(fixture *fx, const char *path) {
    fx->file = fopen(path, "r");
    fx->broken = fx->file == NULL;
    if (fx->broken) {
        fprintf(stderr, "cannot open fixture %s\n", path);
    }
    return !fx->broken;
}

static inline void fixture_close(fixture *fx) {
    if (fx->file != NULL) {
        fclose(fx->file);
        fx->file = NULL;
    }
}

/* Reads the next token, which must be `word`. */
static inline int fixture_section(fixture *fx, const char *word) {
    char token[64];
    if (fx->broken || fscanf(fx->file, "%63s", token) != 1 || strcmp(token, word) != 0) {
        if (!fx->broken) {
            fprintf(stderr, "fixture: expected section %s\n", word);
        }
        fx->broken = 1;
        return 0;
    }
    return 1;
}

static inline double fixture_number(fixture *fx) {
    double x = 0.0;
    if (fx->broken || fscanf(fx->file, "%lf", &x) != 1) {
        fx->broken = 1;
        return 0.0;
    }
    return x;
}

static inline size_t fixture_count(fixture *fx) {
    unsigned long n = 0;
    if (fx->broken || fscanf(fx->file, "%lu", &n) != 1) {
        fx->broken = 1;
        return 0;
    }
    return (size_t)n;
}

/* Reads the next token into `buf` (at most 63 characters). */
static inline int fixture_word(fixture *fx, char buf[64]) {
    buf[0] = '\0';
    if (fx->broken || fscanf(fx->file, "%63s", buf) != 1) {
        fx->broken = 1;
        return 0;
    }
    return 1;
}

/* Reads an optional number: "-" (absent, returns 0) or a number (into *x, returns 1). */
static inline int fixture_optional(fixture *fx, double *x) {
    char buf[64];
    char *end = NULL;
    if (!fixture_word(fx, buf) || strcmp(buf, "-") == 0) {
        return 0;
    }
    *x = strtod(buf, &end);
    if (end == buf || *end != '\0') {
        fx->broken = 1;
        return 0;
    }
    return 1;
}

#endif
