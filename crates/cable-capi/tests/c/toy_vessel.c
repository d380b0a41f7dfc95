/* A toy vessel coupled to cable: a mass on springs in surge, sway and heave,
 * stepped with the force the cable returns, one predictor and one corrector
 * call of cable_step per step (the second repeats the step from its start).
 * Prints every step's results as the bits of the doubles, for the Rust test
 * (tests/c_program.rs) to compare with the same loop run on the Rust stepper.
 *
 * Usage: toy_vessel SCENARIO.toml
 * Exit status 0 when every check here passed. Compile with
 * -ffp-contract=off: the comparison is bit for bit. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cable.h"

#define STEPS 40
#define CHECKPOINT 20
#define ERRLEN 512

static const double DT = 0.05;
static const double MASS = 2.0e4;
static const double SPRING[3] = {2.0e3, 2.0e3, 5.0e4};
static const double DAMPER[3] = {1.0e3, 1.0e3, 4.0e3};

static char err[ERRLEN];

static void bits(const char *name, const double *v, size_t n) {
    printf(" %s", name);
    for (size_t i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &v[i], sizeof b);
        printf(" %016" PRIx64, b);
    }
}

static void check(int32_t code, const char *what) {
    if (code != CABLE_OK) {
        fprintf(stderr, "%s failed with %d: %s\n", what, (int)code, err);
        exit(1);
    }
}

/* The vessel's acceleration under the springs, the dampers and the cable. */
static void accel(const double *f, const double *x, const double *v, double *a) {
    for (int i = 0; i < 3; i++) {
        a[i] = (f[i] - SPRING[i] * x[i] - DAMPER[i] * v[i]) / MASS;
    }
}

/* One step from t: predictor, cable, corrector, cable again (same t). */
static void step(CableCoupled *c, double t, double t1, double *x, double *v, double *f) {
    double a[3], x1[3], v1[3], a1[3], ac[3];
    accel(f, x, v, a);
    for (int i = 0; i < 3; i++) {
        v1[i] = v[i] + DT * a[i];
        x1[i] = x[i] + DT * v1[i];
    }
    accel(f, x1, v1, a1);
    double guess[3];
    check(cable_step(c, t, t1 - t, x1, v1, a1, guess, 3, err, ERRLEN), "predictor step");
    accel(guess, x1, v1, ac);
    for (int i = 0; i < 3; i++) {
        v1[i] = v[i] + DT * 0.5 * (a[i] + ac[i]);
        x1[i] = x[i] + DT * 0.5 * (v[i] + v1[i]);
    }
    accel(guess, x1, v1, a1);
    check(cable_step(c, t, t1 - t, x1, v1, a1, f, 3, err, ERRLEN), "corrector step");
    memcpy(x, x1, sizeof x1);
    memcpy(v, v1, sizeof v1);
}

static char *read_file(const char *path) {
    FILE *file = fopen(path, "rb");
    if (!file) {
        perror(path);
        exit(1);
    }
    fseek(file, 0, SEEK_END);
    long n = ftell(file);
    fseek(file, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    if (!text || fread(text, 1, (size_t)n, file) != (size_t)n) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(1);
    }
    text[n] = 0;
    fclose(file);
    return text;
}

/* Errors are codes and messages, never a crash. */
static void misuse(CableCoupled *c, const char *toml) {
    double p[3] = {0, 0, 0}, f[3];
    CableCoupled *none = NULL;
    /* The scenario with no links. */
    char *bad = malloc(strlen(toml) + 1);
    strcpy(bad, toml);
    char *links = strstr(bad, "links = 10");
    if (!links) {
        fprintf(stderr, "the scenario has no `links = 10`\n");
        exit(1);
    }
    memcpy(links, "links =  0", 10);
    int32_t code = cable_create(bad, &none, err, ERRLEN);
    free(bad);
    if (code != CABLE_BAD_SCENARIO ||
        none != NULL || strstr(err, "cable.links") == NULL) {
        fprintf(stderr, "a bad scenario was not refused by name: %s\n", err);
        exit(1);
    }
    if (cable_create(NULL, &none, err, ERRLEN) != CABLE_NULL_POINTER) {
        fprintf(stderr, "a null scenario was not refused\n");
        exit(1);
    }
    if (cable_step(NULL, 0.0, DT, p, p, p, f, 3, err, ERRLEN) != CABLE_NULL_POINTER ||
        cable_step(c, 0.0, DT, p, p, p, f, 2, err, ERRLEN) != CABLE_BAD_ARGUMENT ||
        cable_step(c, 0.0, -DT, p, p, p, f, 3, err, ERRLEN) != CABLE_BAD_ARGUMENT ||
        cable_step(c, 0.0, DT, p, NULL, p, f, 3, err, ERRLEN) != CABLE_NULL_POINTER ||
        cable_step(c, 7.0, DT, p, p, p, f, 3, err, ERRLEN) != CABLE_BAD_ARGUMENT) {
        fprintf(stderr, "a bad step was not refused: %s\n", err);
        exit(1);
    }
    /* A message cut to a short buffer is still terminated. */
    char tiny[8];
    memset(tiny, 'x', sizeof tiny);
    cable_step(c, 0.0, -DT, p, p, p, f, 3, tiny, sizeof tiny);
    if (tiny[7] != 0 || strlen(tiny) != 7) {
        fprintf(stderr, "a cut message is not NUL-terminated\n");
        exit(1);
    }
    /* A call that succeeds leaves no earlier message behind. */
    size_t dims = 0;
    if (cable_dimensions(c, &dims, err, ERRLEN) != CABLE_OK || err[0] != 0) {
        fprintf(stderr, "a successful call left a message: %s\n", err);
        exit(1);
    }
    cable_destroy(NULL);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: toy_vessel SCENARIO.toml\n");
        return 2;
    }
    char *toml = read_file(argv[1]);
    CableCoupled *c = NULL;
    check(cable_create(toml, &c, err, ERRLEN), "cable_create");
    size_t dims = 0, len = 0;
    check(cable_dimensions(c, &dims, err, ERRLEN), "cable_dimensions");
    check(cable_state_len(c, &len, err, ERRLEN), "cable_state_len");
    if (dims != 3) {
        fprintf(stderr, "expected a 3D cable, got %zu dimensions\n", dims);
        return 1;
    }
    misuse(c, toml);
    free(toml);

    double x[3] = {0.0, 0.0, 0.0}, v[3] = {0.5, 0.2, 0.3}, f[3] = {0.0, 0.0, 0.0};
    double *saved = malloc(len * sizeof *saved);
    double xs[3], vs[3], fs[3], last[3];
    double t = 0.0;
    for (int k = 1; k <= STEPS; k++) {
        double t1 = k * DT;
        step(c, t, t1, x, v, f);
        t = t1;
        printf("step %d", k);
        bits("x", x, 3);
        bits("f", f, 3);
        printf("\n");
        if (k == CHECKPOINT) {
            check(cable_get_state(c, saved, len, err, ERRLEN), "cable_get_state");
            memcpy(xs, x, sizeof x);
            memcpy(vs, v, sizeof v);
            memcpy(fs, f, sizeof f);
        }
    }
    memcpy(last, f, sizeof f);
    double k3[9], b3[9];
    check(cable_stiffness(c, k3, 9, err, ERRLEN), "cable_stiffness");
    check(cable_damping(c, b3, 9, err, ERRLEN), "cable_damping");
    printf("stiffness");
    bits("K", k3, 9);
    printf("\n");

    /* Back to the checkpoint: the same steps give the same bits. */
    check(cable_set_state(c, saved, len, err, ERRLEN), "cable_set_state");
    memcpy(x, xs, sizeof x);
    memcpy(v, vs, sizeof v);
    memcpy(f, fs, sizeof f);
    t = CHECKPOINT * DT;
    for (int k = CHECKPOINT + 1; k <= STEPS; k++) {
        double t1 = k * DT;
        step(c, t, t1, x, v, f);
        t = t1;
    }
    if (memcmp(f, last, sizeof f) != 0) {
        fprintf(stderr, "the replay from the checkpoint differs\n");
        return 1;
    }
    printf("replayed from the checkpoint: identical\n");
    free(saved);
    cable_destroy(c);
    return 0;
}
