/*
 * Disks in a hexagon of segment walls, through the dem2d scene handle.
 *
 * A loose gas of disks fills a regular hexagon whose six sides are segment
 * walls listed counter-clockwise (so they face inward), with one line wall
 * below it that no disk reaches. The hexagon is squeezed: each side's two
 * ends move towards the centre at velocities proportional to their
 * positions (a homogeneous compression), then the walls are stopped and
 * the packing settles. The program prints, as hexadecimal floats for a
 * test to compare bit for bit with the same scene run through the Rust
 * API, the walls, the positions, the net force on each wall, the touching
 * wall contacts, the stress from the walls and the stress from every
 * contact over the hexagon's area; it checks that the two stresses agree
 * at equilibrium and that bad input is refused with the documented code
 * and nothing written. Exit status 0 = all good.
 */
#include "dem2d.h"
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAX_DISKS 40
#define SIDES 6
#define SQUEEZE_STEPS 3000
#define HOLD_STEPS 4000
#define RATE 0.13 /* compression rate of the hexagon (1 / time) */

/* The same generator as the Rust test: uniform in [-1, 1). */
static uint64_t seed = 7;
static double rnd(void) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static void fill(void *p, size_t bytes) { memset(p, 0x5a, bytes); }

static int untouched(const void *p, size_t bytes) {
    const unsigned char *c = (const unsigned char *)p;
    size_t k;
    for (k = 0; k < bytes; ++k)
        if (c[k] != 0x5a) return 0;
    return 1;
}

/* EXPECT, and that the output `p` (`bytes` long, filled before) is still
 * as it was. */
#define REFUSED(call, code, p, bytes)                                         \
    do {                                                                      \
        fill((p), (bytes));                                                   \
        EXPECT(call, code);                                                   \
        if (!untouched((p), (bytes))) {                                       \
            fprintf(stderr, "%s:%d: %s wrote output\n", __FILE__, __LINE__, #call); \
            return 1;                                                         \
        }                                                                     \
    } while (0)

/* Area of the polygon of the six segments (shoelace over their first
 * ends). */
static double hexagon_area(const struct dem2d_wall *w) {
    double a = 0.0;
    int k;
    for (k = 0; k < SIDES; ++k) {
        const double *p = w[k].point, *q = w[(k + 1) % SIDES].point;
        a += p[0] * q[1] - q[0] * p[1];
    }
    return 0.5 * a;
}

static int refusals(struct dem2d_scene *s, size_t n_contacts) {
    uint32_t index;
    size_t count;
    double sigma[4], f[2 * (SIDES + 1)];
    struct dem2d_wall walls[SIDES + 1];
    uint32_t disks[64], ws[64];
    double pts[128], nrm[128], frc[128];

    /* Adding: NaN, coincident ends, a zero normal, a NULL scene. */
    REFUSED(dem2d_scene_add_segment_wall(s, NAN, 0.0, 1.0, 0.0, &index),
            DEM2D_STATUS_NON_FINITE_INPUT, &index, sizeof index);
    REFUSED(dem2d_scene_add_segment_wall(s, 1.0, 1.0, 1.0, 1.0, &index),
            DEM2D_STATUS_INVALID_ARGUMENT, &index, sizeof index);
    REFUSED(dem2d_scene_add_line_wall(s, 0.0, 0.0, 0.0, 0.0, &index),
            DEM2D_STATUS_INVALID_ARGUMENT, &index, sizeof index);
    REFUSED(dem2d_scene_add_line_wall(s, 0.0, INFINITY, 0.0, 1.0, &index),
            DEM2D_STATUS_NON_FINITE_INPUT, &index, sizeof index);
    REFUSED(dem2d_scene_add_line_wall(NULL, 0.0, 0.0, 0.0, 1.0, &index),
            DEM2D_STATUS_NULL_POINTER, &index, sizeof index);

    /* Driving: a bad index, NaN, a line given two end velocities, NULL. */
    EXPECT(dem2d_scene_set_wall_velocity(s, SIDES + 1, 0.0, 0.0),
           DEM2D_STATUS_INDEX_OUT_OF_RANGE);
    EXPECT(dem2d_scene_set_wall_end_velocities(s, 99, 0.0, 0.0, 0.0, 0.0),
           DEM2D_STATUS_INDEX_OUT_OF_RANGE);
    EXPECT(dem2d_scene_set_wall_velocity(s, 0, NAN, 0.0), DEM2D_STATUS_NON_FINITE_INPUT);
    EXPECT(dem2d_scene_set_wall_end_velocities(s, 1, 0.0, 0.0, 0.0, -INFINITY),
           DEM2D_STATUS_NON_FINITE_INPUT);
    EXPECT(dem2d_scene_set_wall_end_velocities(s, SIDES, 0.0, 0.0, 0.1, 0.0),
           DEM2D_STATUS_INVALID_ARGUMENT);
    EXPECT(dem2d_scene_set_wall_velocity(NULL, 0, 0.0, 0.0), DEM2D_STATUS_NULL_POINTER);
    EXPECT(dem2d_scene_set_wall_end_velocities(NULL, 0, 0.0, 0.0, 0.0, 0.0),
           DEM2D_STATUS_NULL_POINTER);

    /* Reading: wrong lengths, NULL outputs, NULL scenes. */
    REFUSED(dem2d_scene_wall_count(NULL, &count), DEM2D_STATUS_NULL_POINTER, &count,
            sizeof count);
    EXPECT(dem2d_scene_wall_count(s, NULL), DEM2D_STATUS_NULL_POINTER);
    REFUSED(dem2d_scene_get_walls(s, walls, SIDES), DEM2D_STATUS_LENGTH_MISMATCH, walls,
            sizeof walls);
    EXPECT(dem2d_scene_get_walls(s, NULL, SIDES + 1), DEM2D_STATUS_NULL_POINTER);
    REFUSED(dem2d_scene_get_walls(NULL, walls, SIDES + 1), DEM2D_STATUS_NULL_POINTER, walls,
            sizeof walls);
    REFUSED(dem2d_scene_get_wall_forces(s, f, 2 * SIDES + 1), DEM2D_STATUS_LENGTH_MISMATCH, f,
            sizeof f);
    EXPECT(dem2d_scene_get_wall_forces(s, NULL, 2 * SIDES + 2), DEM2D_STATUS_NULL_POINTER);

    /* Contacts: the size query, a small buffer (the count is written,
     * nothing else), aliasing arrays, NULL arrays with a capacity. */
    fill(&count, sizeof count);
    EXPECT(dem2d_scene_get_wall_contacts(s, NULL, NULL, NULL, NULL, NULL, 0, &count),
           DEM2D_STATUS_BUFFER_TOO_SMALL);
    if (count != n_contacts || n_contacts < 2) {
        fprintf(stderr, "size query gave %zu contacts, expected %zu\n", count, n_contacts);
        return 1;
    }
    fill(disks, sizeof disks);
    REFUSED(dem2d_scene_get_wall_contacts(s, disks, ws, pts, nrm, frc, n_contacts - 1, &count),
            DEM2D_STATUS_BUFFER_TOO_SMALL, pts, sizeof pts);
    if (count != n_contacts || !untouched(disks, sizeof disks)) {
        fprintf(stderr, "a small buffer was written or the count not\n");
        return 1;
    }
    REFUSED(dem2d_scene_get_wall_contacts(s, disks, ws, pts, pts + 1, frc, n_contacts, &count),
            DEM2D_STATUS_INVALID_ARGUMENT, &count, sizeof count);
    REFUSED(dem2d_scene_get_wall_contacts(s, disks, ws, NULL, nrm, frc, n_contacts, &count),
            DEM2D_STATUS_NULL_POINTER, &count, sizeof count);
    EXPECT(dem2d_scene_get_wall_contacts(s, disks, ws, pts, nrm, frc, n_contacts, NULL),
           DEM2D_STATUS_NULL_POINTER);

    /* Stresses: a NaN origin, a zero, negative or infinite area, NULL. */
    REFUSED(dem2d_scene_wall_stress(s, NAN, 0.0, 1.0, sigma), DEM2D_STATUS_NON_FINITE_INPUT,
            sigma, sizeof sigma);
    REFUSED(dem2d_scene_wall_stress(s, 0.0, 0.0, 0.0, sigma), DEM2D_STATUS_NON_POSITIVE_VALUE,
            sigma, sizeof sigma);
    REFUSED(dem2d_scene_stress_in_area(s, -1.0, sigma), DEM2D_STATUS_NON_POSITIVE_VALUE, sigma,
            sizeof sigma);
    REFUSED(dem2d_scene_stress_in_area(s, INFINITY, sigma), DEM2D_STATUS_NON_FINITE_INPUT,
            sigma, sizeof sigma);
    REFUSED(dem2d_scene_stress_in_area(NULL, 1.0, sigma), DEM2D_STATUS_NULL_POINTER, sigma,
            sizeof sigma);
    EXPECT(dem2d_scene_wall_stress(s, 0.0, 0.0, 1.0, NULL), DEM2D_STATUS_NULL_POINTER);
    EXPECT(dem2d_scene_stress_in_area(s, 1.0, NULL), DEM2D_STATUS_NULL_POINTER);
    return 0;
}

/* A scene holds 8 walls: the ninth is refused. */
static int capacity(const struct dem2d_scene_config *base) {
    struct dem2d_scene_config cfg = *base;
    struct dem2d_scene *s = NULL;
    uint32_t index = 0;
    size_t n;
    int k;
    cfg.max_particles = 1;
    CHECK(dem2d_scene_new(&cfg, &s));
    for (k = 0; k < 8; ++k) {
        CHECK(dem2d_scene_add_line_wall(s, 0.0, -4.0 + k, 0.0, 2.0, &index));
        if (index != (uint32_t)k) return 1;
    }
    REFUSED(dem2d_scene_add_line_wall(s, 0.0, 5.0, 0.0, 1.0, &index),
            DEM2D_STATUS_CAPACITY_EXCEEDED, &index, sizeof index);
    CHECK(dem2d_scene_wall_count(s, &n));
    if (n != 8) return 1;
    {
        /* A line reads back with its normal normalised, an infinite
         * length, its end at its point and one velocity. */
        struct dem2d_wall w[8];
        CHECK(dem2d_scene_set_wall_end_velocities(s, 3, 0.5, -0.25, 0.5, -0.25));
        CHECK(dem2d_scene_get_walls(s, w, 8));
        if (!(isinf(w[3].length) && w[3].normal[0] == 0.0 && w[3].normal[1] == 1.0 &&
              w[3].end[0] == w[3].point[0] && w[3].end[1] == w[3].point[1] &&
              w[3].velocity[0] == 0.5 && w[3].end_velocity[1] == -0.25)) {
            fprintf(stderr, "line read back wrong\n");
            return 1;
        }
    }
    CHECK(dem2d_scene_free(s));
    return 0;
}

int main(void) {
    const double R = 4.0;
    const double h = 2.0 * sqrt(3.0);
    /* Counter-clockwise, so that every side's normal points inward. */
    const double vertex[SIDES][2] = {{R, 0.0},       {0.5 * R, h},  {-0.5 * R, h},
                                     {-R, 0.0},      {-0.5 * R, -h}, {0.5 * R, -h}};
    struct dem2d_scene_config cfg;
    struct dem2d_scene *scene = NULL;
    uint32_t index;
    int i, j, k;

    CHECK(dem2d_scene_config_default(&cfg));
    cfg.max_particles = MAX_DISKS;
    cfg.periodic = DEM2D_CELL_OPEN; /* the cell is only the box for binning */
    cfg.cell[0] = 10.0;
    cfg.cell[3] = 10.0;
    cfg.origin[0] = -5.0;
    cfg.origin[1] = -5.0;
    cfg.kn = 1.0e4;
    cfg.kt = 1.0e4;
    cfg.mu = 0.3;
    cfg.damping_ratio = 0.2;
    cfg.local_damping = 0.1;
    cfg.skin = 0.1;
    CHECK(dem2d_scene_new(&cfg, &scene));

    for (k = 0; k < SIDES; ++k) {
        const double *a = vertex[k], *b = vertex[(k + 1) % SIDES];
        CHECK(dem2d_scene_add_segment_wall(scene, a[0], a[1], b[0], b[1], &index));
        if (index != (uint32_t)k) return 1;
    }
    /* A floor below the hexagon, out of reach. */
    CHECK(dem2d_scene_add_line_wall(scene, 0.0, -4.5, 0.0, 3.0, &index));
    if (index != SIDES) return 1;

    /* Disks on a grid inside the hexagon, radii and velocities jittered. */
    for (j = 0; j < 5; ++j) {
        for (i = 0; i < 7; ++i) {
            const double x = -3.6 + 1.2 * i, y = -2.4 + 1.2 * j;
            const double r = 0.5 * (1.0 + 0.04 * rnd());
            const double vx = 0.05 * rnd();
            const double vy = 0.05 * rnd();
            uint32_t id;
            if (fabs(x) + 0.6 + 0.5774 * fabs(y) >= R) continue;
            CHECK(dem2d_scene_add_disk(scene, x, y, r, 1.0, &id));
            CHECK(dem2d_scene_set_motion(scene, id, vx, vy, 0.0));
        }
    }
    size_t n;
    CHECK(dem2d_scene_len(scene, &n));

    double dt;
    CHECK(dem2d_scene_critical_time_step(scene, &dt));
    dt *= 0.1;

    /* Squeeze: each end moves towards the centre at RATE times its
     * position. */
    for (k = 0; k < SIDES; ++k) {
        const double *a = vertex[k], *b = vertex[(k + 1) % SIDES];
        CHECK(dem2d_scene_set_wall_end_velocities(scene, (uint32_t)k, -RATE * a[0], -RATE * a[1],
                                                  -RATE * b[0], -RATE * b[1]));
    }
    size_t most = 0;
    for (k = 0; k < SQUEEZE_STEPS; ++k) {
        struct dem2d_step_stats st;
        CHECK(dem2d_scene_step(scene, dt, &st));
        if (st.wall_contacts > most) most = st.wall_contacts;
    }
    /* Hold: the walls stop; the packing settles. */
    for (k = 0; k < SIDES; ++k) CHECK(dem2d_scene_set_wall_velocity(scene, (uint32_t)k, 0.0, 0.0));
    struct dem2d_step_stats st;
    size_t done;
    CHECK(dem2d_scene_run(scene, dt, HOLD_STEPS, &done, &st));

    struct dem2d_wall walls[SIDES + 1];
    size_t n_walls;
    CHECK(dem2d_scene_wall_count(scene, &n_walls));
    if (n_walls != SIDES + 1) return 1;
    CHECK(dem2d_scene_get_walls(scene, walls, n_walls));
    const double area = hexagon_area(walls);
    printf("disks %zu, wall contacts %zu (at most %zu while squeezed), unbalanced %.3g\n", n,
           st.wall_contacts, most, st.unbalanced_ratio);
    printf("area %a\n", area);
    for (k = 0; k <= SIDES; ++k) {
        const struct dem2d_wall *w = &walls[k];
        printf("wall %d %a %a %a %a %a %a %a %a %a %a %a\n", k, w->point[0], w->point[1],
               w->end[0], w->end[1], w->normal[0], w->normal[1], w->velocity[0], w->velocity[1],
               w->end_velocity[0], w->end_velocity[1], w->length);
    }

    double xy[2 * MAX_DISKS];
    CHECK(dem2d_scene_get_positions(scene, xy, 2 * n));
    printf("positions");
    for (k = 0; k < (int)(2 * n); ++k) printf(" %a", xy[k]);
    printf("\n");

    double f[2 * (SIDES + 1)];
    CHECK(dem2d_scene_get_wall_forces(scene, f, 2 * n_walls));
    printf("wall_forces");
    for (k = 0; k < (int)(2 * n_walls); ++k) printf(" %a", f[k]);
    printf("\n");

    /* The size query: BUFFER_TOO_SMALL (and the count) when there are
     * contacts, OK when none. */
    size_t nc;
    dem2d_status q = dem2d_scene_get_wall_contacts(scene, NULL, NULL, NULL, NULL, NULL, 0, &nc);
    if (q != (nc > 0 ? DEM2D_STATUS_BUFFER_TOO_SMALL : DEM2D_STATUS_OK) || nc > 64) {
        fprintf(stderr, "size query: %s, %zu contacts\n", dem2d_status_str(q), nc);
        return 1;
    }
    uint32_t disks[64], ws[64];
    double pts[128], nrm[128], frc[128];
    CHECK(dem2d_scene_get_wall_contacts(scene, disks, ws, pts, nrm, frc, 64, &nc));
    for (k = 0; k < (int)nc; ++k) {
        /* The disk (by id) lies beyond its contact point along the normal,
         * within a radius (radii are 0.48 to 0.52). */
        const double dx = xy[2 * disks[k]] - pts[2 * k], dy = xy[2 * disks[k] + 1] - pts[2 * k + 1];
        const double along = dx * nrm[2 * k] + dy * nrm[2 * k + 1];
        const double across = dx * nrm[2 * k + 1] - dy * nrm[2 * k];
        if (disks[k] >= n || ws[k] >= SIDES || !(along > 0.4 && along < 0.52) ||
            fabs(across) > 1e-12) {
            fprintf(stderr, "wall contact %d: disk %u, wall %u, at %g / %g\n", k, disks[k],
                    ws[k], along, across);
            return 1;
        }
        printf("touch %u %u %a %a %a %a %a %a\n", disks[k], ws[k], pts[2 * k], pts[2 * k + 1],
               nrm[2 * k], nrm[2 * k + 1], frc[2 * k], frc[2 * k + 1]);
    }

    double sw[4], sc[4];
    CHECK(dem2d_scene_wall_stress(scene, 0.0, 0.0, area, sw));
    CHECK(dem2d_scene_stress_in_area(scene, area, sc));
    printf("wall_stress %a %a %a %a\n", sw[0], sw[1], sw[2], sw[3]);
    printf("contact_stress %a %a %a %a\n", sc[0], sc[1], sc[2], sc[3]);
    printf("pressure from the walls %.6g, from the contacts %.6g\n", -0.5 * (sw[0] + sw[3]),
           -0.5 * (sc[0] + sc[3]));

    if (refusals(scene, nc)) return 1;
    if (capacity(&cfg)) return 1;
    printf("bad input refused\n");

    /* In equilibrium the two stresses agree. */
    {
        const double p = -0.5 * (sc[0] + sc[3]);
        double worst = 0.0;
        for (k = 0; k < 4; ++k)
            if (fabs(sw[k] - sc[k]) > worst) worst = fabs(sw[k] - sc[k]);
        if (!(p > 0.0) || worst > 0.02 * p) {
            fprintf(stderr, "stresses differ by %g at a pressure of %g\n", worst, p);
            return 1;
        }
    }
    CHECK(dem2d_scene_free(scene));
    return 0;
}
