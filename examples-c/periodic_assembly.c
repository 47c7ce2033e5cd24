/*
 * A sheared periodic assembly through the scene handle, twice: once in
 * library memory (dem2d_scene_new) and once in caller memory
 * (dem2d_scene_init_in, no allocation by the library); the two runs must
 * agree bit for bit, and their final positions are printed as hexadecimal
 * floats for a test to compare with the Rust API. Then the stateless
 * kernels and the handle are given bad input, which must be refused with a
 * status code and leave every output untouched. Exit status 0 = all good.
 */
#include "dem2d.h"
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NX 7
#define NY 7
#define N (NX * NY)
#define STEPS 1500

/* The same generator as the Rust test: uniform in [-1, 1). */
static uint64_t seed = 99;
static double rnd(void) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static void configure(struct dem2d_scene_config *cfg) {
    dem2d_scene_config_default(cfg);
    cfg->max_particles = N;
    cfg->cell[0] = NX * 1.0;
    cfg->cell[3] = NY * 1.0;
    cfg->kn = 1.0e4;
    cfg->kt = 1.0e4;
    cfg->mu = 0.3;
    cfg->damping_ratio = 0.1;
    cfg->skin = 0.1;
}

/* Fills a scene with the assembly and runs it, step by step or (`many`)
 * in one dem2d_scene_run call; positions into xy. */
static int run(struct dem2d_scene *s, int many, double xy[2 * N]) {
    const double shear[4] = {0.0, 0.05, 0.0, 0.0};
    int k;
    seed = 99;
    for (k = 0; k < N; ++k) {
        const double x = (k % NX + 0.5) + 0.02 * rnd();
        const double y = (k / NX + 0.5) + 0.02 * rnd();
        const double r = 0.5 * (1.0 + 0.04 * rnd());
        uint32_t id;
        CHECK(dem2d_scene_add_disk(s, x, y, r, 1.0, &id));
        /* Separate statements: C leaves the order of arguments open. */
        const double vx = 0.05 * rnd();
        const double vy = 0.05 * rnd();
        CHECK(dem2d_scene_set_motion(s, id, vx, vy, 0.0));
    }
    CHECK(dem2d_scene_set_velocity_gradient(s, shear));
    double dt;
    CHECK(dem2d_scene_critical_time_step(s, &dt));
    dt *= 0.1;
    size_t contacts = 0;
    if (many) {
        struct dem2d_step_stats st;
        size_t done = 0;
        CHECK(dem2d_scene_run(s, dt, STEPS, &done, &st));
        if (done != STEPS) {
            fprintf(stderr, "run: %zu of %d steps\n", done, STEPS);
            return 1;
        }
        contacts = st.contacts;
    } else {
        for (k = 0; k < STEPS; ++k) {
            struct dem2d_step_stats st;
            CHECK(dem2d_scene_step(s, dt, &st));
            contacts = st.contacts;
        }
    }
    if (contacts == 0) {
        fprintf(stderr, "no contacts at the end\n");
        return 1;
    }
    CHECK(dem2d_scene_get_positions(s, xy, 2 * N));
    return 0;
}

static int untouched(const double *v, size_t n) {
    size_t k;
    for (k = 0; k < n; ++k)
        if (v[k] != 7.0) return 0;
    return 1;
}

static void fill(double *v, size_t n) {
    size_t k;
    for (k = 0; k < n; ++k) v[k] = 7.0;
}

static int kernels_refuse_bad_input(void) {
    /* Three disks, two listed pairs. */
    double x[6] = {0.0, 0.0, 1.9, 0.0, 0.0, 1.9};
    double v[6] = {0.1, 0.0, -0.1, 0.0, 0.0, 0.0};
    double w[3] = {0.0, 0.0, 0.0}, r[3] = {1.0, 1.0, 1.0}, im[3] = {1.0, 1.0, 1.0};
    uint32_t pairs[4] = {0, 1, 0, 2};
    double hist[2], pf[4], f[6], t[3];
    struct dem2d_contact_law law = {DEM2D_LAW_LINEAR_COULOMB, 1.0e4, 1.0e4, 0.5, 0.0};
    struct dem2d_frame fr = {{10.0, 0.0, 0.0, 10.0}, {0.0, 0.0, 0.0, 0.0}, 1e-3, 0.5};
    struct dem2d_bodies b;
    struct dem2d_pair_list pl;
    struct dem2d_slice_mut_f64 sh = {hist, 2}, spf = {pf, 4}, sf = {f, 6}, st = {t, 3};
    size_t hl;
    b.x.data = x; b.x.len = 6;
    b.v.data = v; b.v.len = 6;
    b.omega.data = w; b.omega.len = 3;
    b.radius.data = r; b.radius.len = 3;
    b.inv_mass.data = im; b.inv_mass.len = 3;
    pl.pairs.data = pairs; pl.pairs.len = 4;
    pl.shifts.data = NULL; pl.shifts.len = 0;
    CHECK(dem2d_contact_law_history_len(&law, &hl));
    if (hl != 1) return 1;
#define ALL_UNTOUCHED (untouched(hist, 2) && untouched(pf, 4) && untouched(f, 6) && untouched(t, 3))
#define FORCES_REFUSED(call, code)                                          \
    do {                                                                    \
        fill(hist, 2); fill(pf, 4); fill(f, 6); fill(t, 3);                 \
        EXPECT(call, code);                                                 \
        if (!ALL_UNTOUCHED) {                                               \
            fprintf(stderr, "%s:%d: %s wrote output\n", __FILE__, __LINE__, #call); \
            return 1;                                                       \
        }                                                                   \
    } while (0)
    FORCES_REFUSED(dem2d_contact_forces(NULL, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_NULL_POINTER);
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, NULL, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_NULL_POINTER);
    {
        struct dem2d_slice_mut_f64 bad = {f, 5};
        FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, bad, st, NULL),
                       DEM2D_STATUS_LENGTH_MISMATCH);
        bad.data = NULL;
        bad.len = 6;
        FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, bad, st, NULL),
                       DEM2D_STATUS_NULL_POINTER);
        struct dem2d_slice_mut_f64 h0 = {hist, 1};
        FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, h0, spf, sf, st, NULL),
                       DEM2D_STATUS_LENGTH_MISMATCH);
    }
    pairs[3] = 3;
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_INDEX_OUT_OF_RANGE);
    pairs[3] = 2;
    r[1] = 0.0;
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_NON_POSITIVE_VALUE);
    r[1] = 1.0;
    im[2] = -1.0;
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_NON_POSITIVE_VALUE);
    im[2] = 1.0;
    {
        double *arrays[] = {x, v, w, r, im};
        int k;
        for (k = 0; k < 5; ++k) {
            double keep = arrays[k][1];
            arrays[k][1] = k % 2 ? INFINITY : NAN;
            FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                           DEM2D_STATUS_NON_FINITE_INPUT);
            arrays[k][1] = keep;
        }
    }
    fr.dt = -1.0;
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_INVALID_ARGUMENT);
    fr.dt = 1e-3;
    law.kind = 42;
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_INVALID_ARGUMENT);
    law.kind = DEM2D_LAW_LINEAR_COULOMB;
    fr.max_overlap_fraction = 0.01; /* disks 0 and 1 overlap by 0.1 radius */
    FORCES_REFUSED(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL),
                   DEM2D_STATUS_OVERLAP_TOO_LARGE);
    fr.max_overlap_fraction = 0.5;
    /* The output may not alias an input. */
    {
        struct dem2d_slice_mut_f64 alias = {x, 6};
        fill(hist, 2); fill(pf, 4); fill(t, 3);
        EXPECT(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, alias, st, NULL),
               DEM2D_STATUS_INVALID_ARGUMENT);
        if (x[2] != 1.9) return 1;
    }
    /* A good call writes. */
    fill(hist, 2);
    hist[0] = hist[1] = 0.0;
    memset(f, 0, sizeof f);
    memset(t, 0, sizeof t);
    CHECK(dem2d_contact_forces(&law, &fr, &b, &pl, sh, spf, sf, st, NULL));
    if (!(f[0] < 0.0 && f[2] > 0.0 && f[5] > 0.0 && pf[0] > 0.0 && pf[2] > 0.0)) {
        fprintf(stderr, "unexpected forces\n");
        return 1;
    }

    /* Integration: zero inverse mass, NaN, wrong length, bad integrator. */
    double ii[3] = {2.0, 2.0, 2.0}, th[3] = {0.0, 0.0, 0.0};
    struct dem2d_integrate_params ip;
    memset(&ip, 0, sizeof ip);
    ip.dt = 1e-3;
    struct dem2d_slice_mut_f64 mx = {x, 6}, mv = {v, 6}, mth = {th, 3}, mw = {w, 3};
    struct dem2d_slice_f64 cf = {f, 6}, ct = {t, 3}, cim = {im, 3}, cii = {ii, 3};
    double x0[6];
    memcpy(x0, x, sizeof x);
    im[0] = 0.0;
    EXPECT(dem2d_integrate_drift(&ip, mx, mv, mth, mw, cf, ct, cim, cii),
           DEM2D_STATUS_NON_POSITIVE_VALUE);
    im[0] = 1.0;
    t[1] = NAN;
    EXPECT(dem2d_integrate_drift(&ip, mx, mv, mth, mw, cf, ct, cim, cii),
           DEM2D_STATUS_NON_FINITE_INPUT);
    t[1] = 0.0;
    cii.len = 2;
    EXPECT(dem2d_integrate_drift(&ip, mx, mv, mth, mw, cf, ct, cim, cii),
           DEM2D_STATUS_LENGTH_MISMATCH);
    cii.len = 3;
    ip.integrator = 5;
    EXPECT(dem2d_integrate_drift(&ip, mx, mv, mth, mw, cf, ct, cim, cii),
           DEM2D_STATUS_INVALID_ARGUMENT);
    ip.integrator = DEM2D_INTEGRATOR_VELOCITY_VERLET;
    ip.dt = 0.0;
    EXPECT(dem2d_integrate_kick(&ip, mv, mw, sf, st, cim, cii), DEM2D_STATUS_INVALID_ARGUMENT);
    ip.dt = 1e-3;
    if (memcmp(x, x0, sizeof x) != 0) {
        fprintf(stderr, "a refused drift moved the particles\n");
        return 1;
    }
    CHECK(dem2d_integrate_drift(&ip, mx, mv, mth, mw, cf, ct, cim, cii));
    CHECK(dem2d_integrate_kick(&ip, mv, mw, sf, st, cim, cii));

    /* Critical step and stress. */
    double dt = 0.0, sigma[4] = {7.0, 7.0, 7.0, 7.0};
    struct dem2d_slice_f64 empty = {NULL, 0}, cx = {x, 6}, cpf = {pf, 4};
    EXPECT(dem2d_critical_time_step(&law, empty, &dt), DEM2D_STATUS_LENGTH_MISMATCH);
    CHECK(dem2d_critical_time_step(&law, cim, &dt));
    if (!(dt > 0.0) || dt != dt) return 1;
    EXPECT(dem2d_contact_stress(cx, &pl, cpf, NULL, 0.0, empty, empty, sigma),
           DEM2D_STATUS_NON_POSITIVE_VALUE);
    cpf.len = 3;
    EXPECT(dem2d_contact_stress(cx, &pl, cpf, NULL, 100.0, empty, empty, sigma),
           DEM2D_STATUS_LENGTH_MISMATCH);
    if (!untouched(sigma, 4)) return 1;
    cpf.len = 4;
    CHECK(dem2d_contact_stress(cx, &pl, cpf, NULL, 100.0, empty, empty, sigma));
    if (!(sigma[0] < 0.0)) {
        fprintf(stderr, "a compressed pair along x gives sigma_xx %g\n", sigma[0]);
        return 1;
    }
    return 0;
}

int main(void) {
    struct dem2d_scene_config cfg;
    configure(&cfg);

    double xy_heap[2 * N], xy_caller[2 * N];
    struct dem2d_scene *a = NULL;
    CHECK(dem2d_scene_new(&cfg, &a));
    if (run(a, 0, xy_heap)) return 1;

    /* The same scene in caller memory, its steps taken in one call: the
     * same bits. */
    size_t bytes = 0;
    CHECK(dem2d_scene_size_bytes(&cfg, &bytes));
    uint64_t *mem = calloc(bytes / 8 + 2, 8);
    struct dem2d_scene *b = NULL;
    EXPECT(dem2d_scene_init_in(&cfg, mem, bytes - 1, &b), DEM2D_STATUS_BUFFER_TOO_SMALL);
    EXPECT(dem2d_scene_init_in(&cfg, (char *)mem + 4, bytes, &b), DEM2D_STATUS_MISALIGNED_BUFFER);
    EXPECT(dem2d_scene_init_in(&cfg, NULL, bytes, &b), DEM2D_STATUS_NULL_POINTER);
    if (b != NULL) return 1;
    /* Never-initialised memory is not a handle. */
    size_t len = 0;
    EXPECT(dem2d_scene_len((struct dem2d_scene *)mem, &len), DEM2D_STATUS_INVALID_HANDLE);
    CHECK(dem2d_scene_init_in(&cfg, mem, bytes, &b));
    if (run(b, 1, xy_caller)) return 1;
    if (memcmp(xy_heap, xy_caller, sizeof xy_heap) != 0) {
        fprintf(stderr, "library memory stepped and caller memory run differ\n");
        return 1;
    }

    /* Handle bad input. */
    double keep[2 * N];
    memcpy(keep, xy_caller, sizeof keep);
    const double bad_l[4] = {0.0, NAN, 0.0, 0.0};
    EXPECT(dem2d_scene_set_velocity_gradient(b, bad_l), DEM2D_STATUS_NON_FINITE_INPUT);
    EXPECT(dem2d_scene_set_velocity_gradient(b, NULL), DEM2D_STATUS_NULL_POINTER);
    struct dem2d_contact_law law = {DEM2D_LAW_FRICTIONLESS, -1.0, 0.0, 0.0, 0.0};
    EXPECT(dem2d_scene_set_contact_law(b, &law), DEM2D_STATUS_NON_POSITIVE_VALUE);
    law.kn = 1.0e4;
    law.kind = 3;
    EXPECT(dem2d_scene_set_contact_law(b, &law), DEM2D_STATUS_INVALID_ARGUMENT);
    EXPECT(dem2d_scene_get_positions(b, xy_caller, 2 * N - 1), DEM2D_STATUS_LENGTH_MISMATCH);
    EXPECT(dem2d_scene_get_spins(b, xy_caller, N + 1), DEM2D_STATUS_LENGTH_MISMATCH);
    EXPECT(dem2d_scene_add_disk(b, 1.0, 1.0, 0.5, 1.0, NULL), DEM2D_STATUS_CAPACITY_EXCEEDED);
    EXPECT(dem2d_scene_step(b, NAN, NULL), DEM2D_STATUS_NON_FINITE_INPUT);
    {
        size_t done = 7;
        EXPECT(dem2d_scene_run(b, NAN, 3, &done, NULL), DEM2D_STATUS_NON_FINITE_INPUT);
        if (done != 0) return 1;
        done = 7;
        EXPECT(dem2d_scene_run(NULL, 1e-3, 3, &done, NULL), DEM2D_STATUS_NULL_POINTER);
        if (done != 0) return 1;
    }
    if (memcmp(keep, xy_caller, sizeof keep) != 0) return 1;
    double h[4];
    CHECK(dem2d_scene_get_cell(b, h));
    /* A frictionless law is accepted (it stores less history). */
    law.kind = DEM2D_LAW_FRICTIONLESS;
    CHECK(dem2d_scene_set_contact_law(b, &law));

    CHECK(dem2d_scene_free(b));
    EXPECT(dem2d_scene_len(b, &len), DEM2D_STATUS_INVALID_HANDLE);
    EXPECT(dem2d_scene_free(b), DEM2D_STATUS_INVALID_HANDLE);
    CHECK(dem2d_scene_free(a));
    CHECK(dem2d_scene_free(NULL));
    free(mem);

    if (kernels_refuse_bad_input()) return 1;

    printf("cell %a %a %a %a\n", h[0], h[1], h[2], h[3]);
    printf("positions");
    for (int k = 0; k < 2 * N; ++k) printf(" %a", xy_heap[k]);
    printf("\n");
    return 0;
}
