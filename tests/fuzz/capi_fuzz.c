/*
 * A randomized campaign over the C entry points, with a fixed seed.
 *
 *   capi_fuzz [SEED [CALLS]]
 *
 * Every call is checked against the library's promises:
 *   - it returns (no abort; the sanitizers report no error);
 *   - an error status leaves every output and the scene as they were;
 *   - an OK status gives finite outputs.
 * Inputs are drawn from a palette of edge values (signed zeros,
 * subnormals, the largest floats, infinities, NaN) mixed with ordinary
 * ones, and indices and lengths slightly out of range. Prints the number
 * of calls and of each status; exits with 1 at the first violation.
 */
#include "dem2d.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state;
static unsigned long long seed_given;

static uint64_t next(void) {
    /* xorshift64* */
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 0x2545F4914F6CDD1DULL;
}

static size_t below(size_t n) { return n == 0 ? 0 : (size_t)(next() % n); }

static double uniform(double a, double b) {
    return a + (b - a) * ((double)(next() >> 11) / 9007199254740992.0);
}

/* An edge value one time in `rare`, otherwise uniform in [a, b]. */
static double value(double a, double b, unsigned rare) {
    static const double edges[] = {0.0,     -0.0,     1.0,      -1.0,    1e-320,
                                   -1e-320, 1e-300,   1e300,    -1e300,  1e308,
                                   -1e308,  DBL_MAX,  -DBL_MAX, 1e-8,    1e8};
    if (below(rare) == 0) {
        size_t k = below(sizeof edges / sizeof edges[0] + 3);
        if (k == sizeof edges / sizeof edges[0]) return INFINITY;
        if (k == sizeof edges / sizeof edges[0] + 1) return -INFINITY;
        if (k == sizeof edges / sizeof edges[0] + 2) return NAN;
        return edges[k];
    }
    return uniform(a, b);
}

static void fill(double *v, size_t n, double a, double b, unsigned rare) {
    for (size_t k = 0; k < n; k++) v[k] = value(a, b, rare);
}

static int all_finite(const double *v, size_t n) {
    for (size_t k = 0; k < n; k++)
        if (!isfinite(v[k])) return 0;
    return 1;
}

static unsigned long calls, by_status[64];
static const char *where;

static int violation(const char *what, dem2d_status s) {
    fprintf(stderr, "violation in %s at call %lu of seed %llu: %s (status %s)\n", where,
            calls, seed_given, what, dem2d_status_str(s));
    return 1;
}

static void count(dem2d_status s) {
    calls++;
    by_status[(unsigned)s < 64 ? (unsigned)s : 63]++;
}

#define N_MAX 8
#define P_MAX 16

static dem2d_contact_law law(void) {
    dem2d_contact_law l;
    l.kind = (int32_t)below(3) == 2 ? 7 : (int32_t)below(2);
    l.kn = value(1.0, 1e5, 12);
    l.kt = value(0.0, 1e5, 12);
    l.mu = value(0.0, 1.0, 12);
    l.damping_ratio = value(0.0, 0.9, 12);
    return l;
}

static dem2d_slice_f64 cs(const double *p, size_t n) {
    dem2d_slice_f64 s;
    s.data = n ? p : NULL;
    s.len = n;
    return s;
}

static dem2d_slice_mut_f64 ms(double *p, size_t n) {
    dem2d_slice_mut_f64 s;
    s.data = n ? p : NULL;
    s.len = n;
    return s;
}

/* Bodies on a small lattice (so that some pairs touch), with a few edge
 * values. */
static void bodies(size_t n, double *x, double *v, double *w, double *r, double *im,
                   unsigned rare) {
    for (size_t k = 0; k < n; k++) {
        x[2 * k] = (double)(k % 3) * 0.9 + value(0.0, 0.1, rare);
        x[2 * k + 1] = (double)(k / 3) * 0.9 + value(0.0, 0.1, rare);
    }
    fill(v, 2 * n, -1.0, 1.0, rare);
    fill(w, n, -1.0, 1.0, rare);
    fill(r, n, 0.45, 0.55, rare);
    fill(im, n, 0.5, 2.0, rare);
}

static size_t pairs(size_t n, size_t np, uint32_t *p, int32_t *sh, int with_shifts) {
    for (size_t k = 0; k < np; k++) {
        p[2 * k] = (uint32_t)below(n + (below(20) == 0));
        p[2 * k + 1] = (uint32_t)below(n + (below(20) == 0));
        if (p[2 * k] == p[2 * k + 1] && below(4) != 0) p[2 * k + 1] = (p[2 * k] + 1) % (uint32_t)n;
        sh[2 * k] = with_shifts ? (int32_t)below(3) - 1 : 0;
        sh[2 * k + 1] = with_shifts ? (int32_t)below(3) - 1 : 0;
    }
    return np;
}

static int fuzz_contact_forces(void) {
    double x[2 * N_MAX] = {0}, v[2 * N_MAX] = {0}, w[N_MAX] = {0}, r[N_MAX] = {0};
    double im[N_MAX] = {0};
    uint32_t p[2 * P_MAX] = {0};
    int32_t sh[2 * P_MAX] = {0};
    double hist[P_MAX] = {0}, pf[2 * P_MAX] = {0}, f[2 * N_MAX] = {0}, t[N_MAX] = {0};
    double hist0[P_MAX], pf0[2 * P_MAX], f0[2 * N_MAX], t0[N_MAX];
    unsigned rare = 2 + (unsigned)below(40);
    size_t n = 1 + below(N_MAX), np = below(P_MAX + 1);
    int with_shifts = (int)below(2);
    dem2d_contact_law l = law();
    dem2d_frame fr;
    dem2d_bodies b;
    dem2d_pair_list pl;
    size_t hl = 0;
    dem2d_status s;
    where = "dem2d_contact_forces";
    bodies(n, x, v, w, r, im, rare);
    pairs(n, np, p, sh, with_shifts);
    fr.h[0] = value(3.0, 4.0, rare);
    fr.h[1] = 0.0;
    fr.h[2] = 0.0;
    fr.h[3] = value(3.0, 4.0, rare);
    fill(fr.l, 4, -0.1, 0.1, rare);
    fr.dt = value(0.0, 1e-3, rare);
    fr.max_overlap_fraction = value(0.1, 0.5, rare);
    b.x = cs(x, 2 * n);
    b.v = cs(v, 2 * n);
    b.omega = cs(w, n);
    b.radius = cs(r, n);
    b.inv_mass = cs(im, n);
    pl.pairs.data = p;
    pl.pairs.len = 2 * np;
    pl.shifts.data = with_shifts ? sh : NULL;
    pl.shifts.len = with_shifts ? 2 * np : 0;
    if (dem2d_contact_law_history_len(&l, &hl) != DEM2D_STATUS_OK) hl = below(2);
    if (below(30) == 0) hl = 1 - hl;
    fill(hist, np * hl, -1e-3, 1e-3, rare);
    fill(pf, 2 * np, -5.0, 5.0, 1000);
    fill(f, 2 * n, -5.0, 5.0, rare);
    fill(t, n, -5.0, 5.0, rare);
    memcpy(hist0, hist, sizeof hist);
    memcpy(pf0, pf, sizeof pf);
    memcpy(f0, f, sizeof f);
    memcpy(t0, t, sizeof t);
    s = dem2d_contact_forces(&l, &fr, &b, &pl, ms(hist, np * hl), ms(pf, 2 * np), ms(f, 2 * n),
                             ms(t, n), NULL);
    count(s);
    if (s != DEM2D_STATUS_OK) {
        if (memcmp(hist, hist0, sizeof hist) || memcmp(pf, pf0, sizeof pf) ||
            memcmp(f, f0, sizeof f) || memcmp(t, t0, sizeof t))
            return violation("an output was written on an error", s);
    } else if (!all_finite(hist, np * hl) || !all_finite(pf, 2 * np) ||
               !all_finite(f, 2 * n) || !all_finite(t, n)) {
        return violation("OK with a non-finite output", s);
    }
    return 0;
}

static int fuzz_stress_and_step(void) {
    double x[2 * N_MAX] = {0}, v[2 * N_MAX] = {0}, w[N_MAX] = {0}, r[N_MAX] = {0};
    double im[N_MAX] = {0};
    uint32_t p[2 * P_MAX] = {0};
    int32_t sh[2 * P_MAX] = {0};
    double pf[2 * P_MAX] = {0}, cell[4], sigma[4], dt = 77.0;
    unsigned rare = 2 + (unsigned)below(40);
    size_t n = 1 + below(N_MAX), np = below(P_MAX + 1);
    int with_shifts = (int)below(2), kinetic = (int)below(2);
    dem2d_pair_list pl;
    dem2d_contact_law l = law();
    dem2d_status s;
    where = "dem2d_contact_stress";
    bodies(n, x, v, w, r, im, rare);
    pairs(n, np, p, sh, with_shifts);
    fill(pf, 2 * np, -5.0, 5.0, rare);
    fill(cell, 4, 3.0, 4.0, rare);
    cell[1] = cell[2] = 0.0;
    pl.pairs.data = p;
    pl.pairs.len = 2 * np;
    pl.shifts.data = with_shifts ? sh : NULL;
    pl.shifts.len = with_shifts ? 2 * np : 0;
    for (int k = 0; k < 4; k++) sigma[k] = 9.0;
    s = dem2d_contact_stress(cs(x, 2 * n), &pl, cs(pf, 2 * np), cell, value(1.0, 20.0, rare),
                             cs(v, kinetic ? 2 * n : 0), cs(im, kinetic ? n : 0), sigma);
    count(s);
    if (s != DEM2D_STATUS_OK) {
        for (int k = 0; k < 4; k++)
            if (sigma[k] != 9.0) return violation("sigma written on an error", s);
    } else if (!all_finite(sigma, 4)) {
        return violation("OK with a non-finite stress", s);
    }
    where = "dem2d_critical_time_step";
    s = dem2d_critical_time_step(&l, cs(im, n), &dt);
    count(s);
    if (s != DEM2D_STATUS_OK ? dt != 77.0 : !(isfinite(dt) && dt > 0.0))
        return violation(s ? "dt written on an error" : "OK with a step not finite and positive",
                         s);
    return 0;
}

static int fuzz_integrate(void) {
    double x[2 * N_MAX] = {0}, v[2 * N_MAX] = {0}, th[N_MAX] = {0}, w[N_MAX] = {0};
    double f[2 * N_MAX] = {0}, t[N_MAX] = {0}, im[N_MAX] = {0}, ii[N_MAX] = {0};
    double keep[6][2 * N_MAX];
    unsigned rare = 2 + (unsigned)below(40);
    size_t n = 1 + below(N_MAX);
    dem2d_integrate_params p;
    dem2d_status s;
    p.integrator = (int32_t)below(4);
    p.dt = value(1e-4, 1e-2, rare);
    p.gravity[0] = value(-1.0, 1.0, rare);
    p.gravity[1] = value(-10.0, 0.0, rare);
    fill(p.l, 4, -0.1, 0.1, rare);
    fill(p.origin, 2, -1.0, 1.0, rare);
    p.local_damping = value(0.0, 0.9, rare);
    p.viscous_damping = value(0.0, 1.0, rare);
    fill(x, 2 * n, -5.0, 5.0, rare);
    fill(v, 2 * n, -1.0, 1.0, rare);
    fill(th, n, -3.0, 3.0, rare);
    fill(w, n, -1.0, 1.0, rare);
    fill(f, 2 * n, -10.0, 10.0, rare);
    fill(t, n, -10.0, 10.0, rare);
    fill(im, n, 0.5, 2.0, rare);
    fill(ii, n, 0.5, 2.0, rare);
    memcpy(keep[0], x, sizeof x);
    memcpy(keep[1], v, sizeof v);
    memcpy(keep[2], th, sizeof th);
    memcpy(keep[3], w, sizeof w);
    memcpy(keep[4], f, sizeof f);
    memcpy(keep[5], t, sizeof t);
    int drift = (int)below(2);
    if (drift) {
        where = "dem2d_integrate_drift";
        s = dem2d_integrate_drift(&p, ms(x, 2 * n), ms(v, 2 * n), ms(th, n), ms(w, n),
                                  cs(f, 2 * n), cs(t, n), cs(im, n), cs(ii, n));
    } else {
        where = "dem2d_integrate_kick";
        s = dem2d_integrate_kick(&p, ms(v, 2 * n), ms(w, n), ms(f, 2 * n), ms(t, n), cs(im, n),
                                 cs(ii, n));
    }
    count(s);
    if (s != DEM2D_STATUS_OK) {
        if (memcmp(keep[0], x, sizeof x) || memcmp(keep[1], v, sizeof v) ||
            memcmp(keep[2], th, sizeof th) || memcmp(keep[3], w, sizeof w) ||
            memcmp(keep[4], f, sizeof f) || memcmp(keep[5], t, sizeof t))
            return violation("an array was written on an error", s);
    } else if (drift ? !all_finite(x, 2 * n) || !all_finite(th, n)
                     : !all_finite(f, 2 * n) || !all_finite(t, n)) {
        return violation("OK with a non-finite state", s);
    } else if (!all_finite(v, 2 * n) || !all_finite(w, n)) {
        return violation("OK with a non-finite velocity", s);
    }
    return 0;
}

static int same(const double *a, const double *b, size_t n) {
    return memcmp(a, b, n * sizeof(double)) == 0;
}

static int fuzz_scene(void) {
    dem2d_scene_config c;
    dem2d_scene *h = NULL;
    size_t bytes = 0, len = 0;
    unsigned rare = 3 + (unsigned)below(60);
    double before[3][2 * N_MAX] = {{0}}, after[3][2 * N_MAX] = {{0}}, sigma[4], dt;
    dem2d_status s;
    where = "dem2d_scene_config_default";
    if (dem2d_scene_config_default(&c) != DEM2D_STATUS_OK) return violation("defaults", 1);
    c.max_particles = below(12) == 0 ? (size_t)next() : 1 + below(N_MAX);
    c.max_pairs = below(6) == 0 ? (size_t)next() >> below(64) : 0;
    c.cell[0] = value(3.0, 6.0, rare);
    c.cell[3] = value(3.0, 6.0, rare);
    c.cell[1] = below(4) == 0 ? value(-1.0, 1.0, rare) : 0.0;
    c.origin[0] = value(-2.0, 2.0, rare);
    c.origin[1] = value(-2.0, 2.0, rare);
    c.periodic = (int32_t)below(2);
    c.kn = value(1e3, 1e5, rare);
    c.kt = value(0.0, 1e5, rare);
    c.mu = below(3) == 0 ? 0.0 : value(0.0, 1.0, rare);
    c.damping_ratio = value(0.0, 0.5, rare);
    c.gravity[1] = value(-10.0, 0.0, rare);
    c.skin = below(2) ? 0.0 : value(0.0, 0.3, rare);
    where = "dem2d_scene_size_bytes";
    s = dem2d_scene_size_bytes(&c, &bytes);
    count(s);
    if (s != DEM2D_STATUS_OK || bytes > ((size_t)64 << 20)) return 0;
    where = "dem2d_scene_new";
    s = dem2d_scene_new(&c, &h);
    count(s);
    if (s != DEM2D_STATUS_OK) {
        if (h != NULL) return violation("a handle written on an error", s);
        return 0;
    }
    for (size_t k = 0; k < c.max_particles + 1; k++) {
        where = "dem2d_scene_add_disk";
        s = dem2d_scene_add_disk(h, value(0.0, 6.0, rare), value(0.0, 6.0, rare),
                                 value(0.3, 0.6, rare), value(0.5, 2.0, rare), NULL);
        count(s);
    }
    dem2d_scene_len(h, &len);
    for (uint32_t k = 0; k < (uint32_t)len; k++) {
        where = "dem2d_scene_set_motion";
        count(dem2d_scene_set_motion(h, k + (below(30) == 0), value(-1.0, 1.0, rare),
                                     value(-1.0, 1.0, rare), value(-1.0, 1.0, rare)));
    }
    for (int step = 0; step < 6; step++) {
        dem2d_step_stats st;
        size_t done = 0;
        dem2d_scene_get_positions(h, before[0], 2 * len);
        dem2d_scene_get_velocities(h, before[1], 2 * len);
        dem2d_scene_get_spins(h, before[2], len);
        dt = value(1e-5, 1e-3, rare);
        if (below(2)) {
            where = "dem2d_scene_step";
            s = dem2d_scene_step(h, dt, &st);
        } else {
            where = "dem2d_scene_run";
            s = dem2d_scene_run(h, dt, 1 + below(4), &done, &st);
        }
        count(s);
        dem2d_scene_get_positions(h, after[0], 2 * len);
        dem2d_scene_get_velocities(h, after[1], 2 * len);
        dem2d_scene_get_spins(h, after[2], len);
        if (s != DEM2D_STATUS_OK && done == 0) {
            if (!same(before[0], after[0], 2 * len) || !same(before[1], after[1], 2 * len) ||
                !same(before[2], after[2], len))
                return violation("a refused step changed the motion", s);
        } else if (s == DEM2D_STATUS_OK) {
            if (!all_finite(after[0], 2 * len) || !all_finite(after[1], 2 * len) ||
                !all_finite(after[2], len))
                return violation("OK with a non-finite state", s);
        }
        for (int k = 0; k < 4; k++) sigma[k] = 9.0;
        where = "dem2d_scene_stress";
        s = dem2d_scene_stress(h, (int32_t)below(2), sigma);
        count(s);
        if (s != DEM2D_STATUS_OK) {
            for (int k = 0; k < 4; k++)
                if (sigma[k] != 9.0) return violation("sigma written on an error", s);
        } else if (!all_finite(sigma, 4)) {
            return violation("OK with a non-finite stress", s);
        }
        for (int k = 0; k < 4; k++) sigma[k] = 9.0;
        where = "dem2d_scene_stress_in_area";
        s = dem2d_scene_stress_in_area(h, value(1.0, 40.0, 4), sigma);
        count(s);
        if (s != DEM2D_STATUS_OK) {
            for (int k = 0; k < 4; k++)
                if (sigma[k] != 9.0) return violation("sigma written on an error", s);
        } else if (!all_finite(sigma, 4)) {
            return violation("OK with a non-finite stress", s);
        }
        dt = 77.0;
        where = "dem2d_scene_critical_time_step";
        s = dem2d_scene_critical_time_step(h, &dt);
        count(s);
        if (s != DEM2D_STATUS_OK && dt != 77.0) return violation("dt written on an error", s);
        if (s == DEM2D_STATUS_OK && len > 0 && !(isfinite(dt) && dt > 0.0))
            return violation("OK with a step not finite and positive", s);
    }
    where = "dem2d_scene_free";
    s = dem2d_scene_free(h);
    count(s);
    if (s != DEM2D_STATUS_OK) return violation("free", s);
    return 0;
}

/* A periodic 3 x 3 square lattice, perturbed. */
static int fuzz_voidcell(void) {
    enum { N = 9, C = 18, M = 16 };
    double x[2 * N], r[N], fn[C], u[2 * N], w[N];
    uint32_t p[2 * C];
    int32_t sh[2 * C];
    double area[M], cen[2 * M], grad[4 * M], dn[M], spin[M], slip[M];
    double copy[6][4 * M];
    uint32_t val[M];
    size_t bytes = 0, cells = 12345;
    unsigned rare = 3 + (unsigned)below(60);
    uint64_t *ws;
    dem2d_voidcell_input in;
    dem2d_voidcell_cells t;
    dem2d_voidcell_summary sum;
    dem2d_status s;
    size_t k = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++) {
            int a = 3 * j + i;
            x[2 * a] = i + value(-0.05, 0.05, rare);
            x[2 * a + 1] = j + value(-0.05, 0.05, rare);
            p[2 * k] = (uint32_t)a;
            p[2 * k + 1] = (uint32_t)(3 * j + (i + 1) % 3);
            sh[2 * k] = i == 2;
            sh[2 * k + 1] = 0;
            k++;
            p[2 * k] = (uint32_t)a;
            p[2 * k + 1] = (uint32_t)(3 * ((j + 1) % 3) + i);
            sh[2 * k] = 0;
            sh[2 * k + 1] = j == 2;
            k++;
        }
    if (below(10) == 0) p[below(2 * C)] = (uint32_t)below(N + 1);
    fill(r, N, 0.45, 0.55, rare);
    fill(fn, C, 0.0, 2.0, rare);
    fill(u, 2 * N, -1e-3, 1e-3, rare);
    fill(w, N, -1e-3, 1e-3, rare);
    in.positions = cs(x, 2 * N);
    in.radii = cs(r, N);
    in.pairs.data = p;
    in.pairs.len = 2 * C;
    in.shifts.data = sh;
    in.shifts.len = 2 * C;
    in.normal_forces = cs(fn, C);
    in.periodic = 1;
    in.h[0] = value(3.0, 3.0, rare);
    in.h[1] = in.h[2] = 0.0;
    in.h[3] = 3.0;
    fill(in.cell_gradient, 4, -1e-3, 1e-3, rare);
    in.motion = cs(u, 2 * N);
    in.spins = cs(w, N);
    t.area = ms(area, M);
    t.valence.data = val;
    t.valence.len = M;
    t.centroid = ms(cen, 2 * M);
    t.gradient = ms(grad, 4 * M);
    t.d_norm = ms(dn, M);
    t.material_spin = ms(spin, M);
    t.slip = ms(slip, M);
    fill(area, M, 1, 2, 1000);
    fill(cen, 2 * M, 1, 2, 1000);
    fill(grad, 4 * M, 1, 2, 1000);
    fill(dn, M, 1, 2, 1000);
    fill(spin, M, 1, 2, 1000);
    fill(slip, M, 1, 2, 1000);
    memset(val, 7, sizeof val);
    memcpy(copy[0], area, sizeof area);
    memcpy(copy[1], cen, sizeof cen);
    memcpy(copy[2], grad, sizeof grad);
    memcpy(copy[3], dn, sizeof dn);
    memcpy(copy[4], spin, sizeof spin);
    memcpy(copy[5], slip, sizeof slip);
    where = "dem2d_voidcell_workspace_size";
    s = dem2d_voidcell_workspace_size(N, C, &bytes);
    count(s);
    if (s != DEM2D_STATUS_OK) return violation("workspace size", s);
    ws = malloc(bytes + 8);
    if (!ws) return 0;
    where = "dem2d_voidcell_analyse";
    s = dem2d_voidcell_analyse(&in, NULL, ws, bytes, &t, &cells, &sum);
    count(s);
    free(ws);
    if (s != DEM2D_STATUS_OK && s != DEM2D_STATUS_BUFFER_TOO_SMALL) {
        if (cells != 12345 || memcmp(copy[0], area, sizeof area) ||
            memcmp(copy[1], cen, sizeof cen) || memcmp(copy[2], grad, sizeof grad) ||
            memcmp(copy[3], dn, sizeof dn) || memcmp(copy[4], spin, sizeof spin) ||
            memcmp(copy[5], slip, sizeof slip))
            return violation("a table written on an error", s);
    } else if (s == DEM2D_STATUS_OK) {
        if (!all_finite(area, cells) || !all_finite(grad, 4 * cells) ||
            !all_finite(slip, cells) || !isfinite(sum.d_norm))
            return violation("OK with a non-finite table", s);
    }
    return 0;
}

static int fuzz_sizes(void) {
    size_t cells = 5, bytes = 5, n = (size_t)next() >> below(64);
    dem2d_status s;
    where = "dem2d_voidcell_max_cells";
    s = dem2d_voidcell_max_cells(n, &cells);
    count(s);
    if (s != DEM2D_STATUS_OK || cells < n / 3 * 2) return violation("max cells", s);
    where = "dem2d_voidcell_workspace_size";
    s = dem2d_voidcell_workspace_size((size_t)next() >> below(64), n, &bytes);
    count(s);
    if (s != DEM2D_STATUS_OK && bytes != 5) return violation("bytes written on an error", s);
    return 0;
}

int main(int argc, char **argv) {
    unsigned long long seed = argc > 1 ? strtoull(argv[1], NULL, 10) : 1;
    unsigned long rounds = argc > 2 ? strtoul(argv[2], NULL, 10) : 20000;
    seed_given = seed;
    rng_state = seed * 0x9E3779B97F4A7C15ULL + 1;
    for (unsigned long k = 0; k < rounds; k++) {
        int bad;
        switch (below(6)) {
        case 0: bad = fuzz_contact_forces(); break;
        case 5: bad = fuzz_integrate(); break;
        case 1: bad = fuzz_stress_and_step(); break;
        case 2: bad = fuzz_scene(); break;
        case 3: bad = fuzz_voidcell(); break;
        default: bad = fuzz_sizes(); break;
        }
        if (bad) return 1;
    }
    printf("seed %llu: %lu calls, no violation\n", seed, calls);
    for (int s = 0; s < 64; s++)
        if (by_status[s]) printf("  %-58s %lu\n", dem2d_status_str(s), by_status[s]);
    return 0;
}
