/*
 * The forces of a scene before its first step, and the contact fabric of
 * its contacts, through the C API.
 *
 * A perturbed 6 x 6 lattice of overlapping disks in a periodic cell:
 * dem2d_scene_stress reads zeros until dem2d_scene_compute_forces evaluates
 * the forces (nothing moves); the touching contacts then go to
 * dem2d_contact_fabric. Prints the stress and the fabric as hexadecimal
 * floats, so a test can compare them bit for bit with the Rust API.
 * Exit status 0 = all good.
 */
#include "dem2d.h"
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#if DEM2D_VERSION_NUMBER < 300
#error "dem2d_scene_compute_forces and dem2d_contact_fabric need dem2d 0.3.0"
#endif

#define SIDE 6
#define N (SIDE * SIDE)

int main(void) {
    struct dem2d_scene_config cfg;
    CHECK(dem2d_scene_config_default(&cfg));
    cfg.max_particles = N;
    cfg.cell[0] = SIDE;
    cfg.cell[3] = SIDE;
    cfg.periodic = DEM2D_CELL_PERIODIC;
    cfg.integrator = DEM2D_INTEGRATOR_VELOCITY_VERLET;
    cfg.skin = 0.1;
    dem2d_scene *sc = NULL;
    CHECK(dem2d_scene_new(&cfg, &sc));
    for (int i = 0; i < SIDE; ++i) {
        for (int j = 0; j < SIDE; ++j) {
            double k = (double)(i * SIDE + j);
            double x = i + 0.5 + 0.02 * sin(1.7 * k);
            double y = j + 0.5 + 0.015 * cos(2.3 * k);
            CHECK(dem2d_scene_add_disk(sc, x, y, 0.52 + 0.01 * sin(k), 1.0, NULL));
        }
    }

    double sigma[4];
    CHECK(dem2d_scene_stress(sc, 0, sigma));
    if (sigma[0] != 0.0 || sigma[3] != 0.0) {
        fprintf(stderr, "stress before any evaluation should read zeros\n");
        return 1;
    }
    double before[2 * N], after[2 * N];
    CHECK(dem2d_scene_get_positions(sc, before, 2 * N));
    struct dem2d_step_stats st;
    CHECK(dem2d_scene_compute_forces(sc, &st));
    /* Read-only queries take a const handle. */
    const struct dem2d_scene *view = sc;
    CHECK(dem2d_scene_get_positions(view, after, 2 * N));
    for (int k = 0; k < 2 * N; ++k) {
        if (before[k] != after[k]) {
            fprintf(stderr, "compute_forces moved disk %d\n", k / 2);
            return 1;
        }
    }
    CHECK(dem2d_scene_stress(view, 0, sigma));
    if (!(sigma[0] < 0.0 && sigma[3] < 0.0)) {
        fprintf(stderr, "the lattice is compressed: the stress must be negative\n");
        return 1;
    }
    printf("stress %a %a %a %a\n", sigma[0], sigma[1], sigma[2], sigma[3]);

    /* The touching contacts, sized by a query, into the fabric. */
    size_t nc = 0;
    EXPECT(dem2d_scene_get_contacts(sc, NULL, NULL, NULL, 0, &nc), DEM2D_STATUS_BUFFER_TOO_SMALL);
    uint32_t *pairs = malloc(2 * nc * sizeof *pairs);
    int32_t *shifts = malloc(2 * nc * sizeof *shifts);
    double *forces = malloc(2 * nc * sizeof *forces);
    if (!pairs || !shifts || !forces) {
        return 1;
    }
    CHECK(dem2d_scene_get_contacts(sc, pairs, shifts, forces, nc, &nc));
    double h[4];
    CHECK(dem2d_scene_get_cell(sc, h));
    struct dem2d_pair_list pl = {{pairs, 2 * nc}, {shifts, 2 * nc}};
    struct dem2d_slice_f64 x = {after, 2 * N};
    struct dem2d_slice_f64 f = {forces, 2 * nc};
    struct dem2d_fabric fab;
    CHECK(dem2d_contact_fabric(x, &pl, f, h, &fab));
    if (fab.contacts != nc || fabs(fab.moment[0] + fab.moment[3] - 1.0) > 1e-15) {
        fprintf(stderr, "fabric: %zu contacts of %zu, trace %g\n", fab.contacts, nc,
                fab.moment[0] + fab.moment[3]);
        return 1;
    }
    printf("fabric %zu %a %a %a %a %a %a %a %a %a %a\n", fab.contacts, fab.moment[0],
           fab.moment[1], fab.moment[2], fab.moment[3], fab.anisotropy[0], fab.anisotropy[1],
           fab.anisotropy[2], fab.anisotropy[3], fab.magnitude, fab.direction);

    /* Refusals: a NULL scene, and an open plane with shifts across it. */
    EXPECT(dem2d_scene_compute_forces(NULL, NULL), DEM2D_STATUS_NULL_POINTER);
    int across = 0;
    for (size_t c = 0; c < 2 * nc; ++c) {
        across |= shifts[c] != 0;
    }
    if (across) {
        EXPECT(dem2d_contact_fabric(x, &pl, f, NULL, &fab), DEM2D_STATUS_INVALID_ARGUMENT);
    }
    free(pairs);
    free(shifts);
    free(forces);
    CHECK(dem2d_scene_free(sc));
    printf("bad input refused\n");
    return 0;
}
