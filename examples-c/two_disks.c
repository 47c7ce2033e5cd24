/*
 * Two equal disks colliding head-on, through the dem2d scene handle.
 *
 * Prints the contact duration against pi sqrt(m_eff / kn), the restitution
 * coefficient, and the final positions as hexadecimal floats (so a test can
 * compare them bit for bit with the same scene run through the Rust API).
 * Also exercises the error paths a C caller meets. Exit status 0 = all good.
 */
#include "dem2d.h"
#include "check.h"

#include <math.h>
#include <stdio.h>

/* What a program that needs this version's API checks at compile time. */
#if !defined(DEM2D_VERSION_NUMBER) || DEM2D_VERSION_NUMBER < 300
#error "dem2d 0.3.0 or later is required"
#endif

int main(void) {
    uint32_t major, minor, patch;
    CHECK(dem2d_version(&major, &minor, &patch));
    if (major != DEM2D_VERSION_MAJOR || minor != DEM2D_VERSION_MINOR ||
        patch != DEM2D_VERSION_PATCH) {
        fprintf(stderr, "header and library versions differ\n");
        return 1;
    }
    if (DEM2D_VERSION_NUMBER != major * 10000u + minor * 100u + patch) {
        fprintf(stderr, "DEM2D_VERSION_NUMBER disagrees with dem2d_version\n");
        return 1;
    }

    struct dem2d_scene_config cfg;
    CHECK(dem2d_scene_config_default(&cfg));
    cfg.max_particles = 2;
    cfg.cell[0] = 20.0;
    cfg.cell[3] = 20.0;
    cfg.kn = 1.0e5;
    cfg.mu = 0.0; /* frictionless: no tangential history is stored */
    cfg.skin = 0.05;

    struct dem2d_scene *scene = NULL;
    CHECK(dem2d_scene_new(&cfg, &scene));

    /* Bad input is refused with a code and changes nothing. */
    EXPECT(dem2d_scene_add_disk(scene, NAN, 1.0, 0.5, 1.0, NULL), DEM2D_STATUS_NON_FINITE_INPUT);
    EXPECT(dem2d_scene_add_disk(scene, 1.0, 1.0, -0.5, 1.0, NULL), DEM2D_STATUS_NON_POSITIVE_VALUE);
    EXPECT(dem2d_scene_add_disk(NULL, 1.0, 1.0, 0.5, 1.0, NULL), DEM2D_STATUS_NULL_POINTER);
    EXPECT(dem2d_scene_step(scene, -1.0, NULL), DEM2D_STATUS_INVALID_ARGUMENT);
    EXPECT(dem2d_scene_new(&cfg, NULL), DEM2D_STATUS_NULL_POINTER);

    uint32_t a, b;
    CHECK(dem2d_scene_add_disk(scene, 9.475, 10.0, 0.5, 1.0, &a));
    CHECK(dem2d_scene_add_disk(scene, 10.525, 10.0, 0.5, 1.0, &b));
    EXPECT(dem2d_scene_add_disk(scene, 5.0, 5.0, 0.5, 1.0, NULL), DEM2D_STATUS_CAPACITY_EXCEEDED);
    CHECK(dem2d_scene_set_motion(scene, a, 0.1, 0.0, 0.0));
    CHECK(dem2d_scene_set_motion(scene, b, -0.1, 0.0, 0.0));
    EXPECT(dem2d_scene_set_motion(scene, 7, 0.0, 0.0, 0.0), DEM2D_STATUS_INDEX_OUT_OF_RANGE);

    const double pi = 3.14159265358979323846;
    const double m = pi * 0.25;
    const double t_c = pi * sqrt(0.5 * m / cfg.kn);
    const double dt = t_c / 50.0;

    double xy[4];
    EXPECT(dem2d_scene_get_positions(scene, xy, 3), DEM2D_STATUS_LENGTH_MISMATCH);
    int touching = 0, steps_in_contact = 0;
    for (int k = 0; k < 4000; ++k) {
        struct dem2d_step_stats st;
        CHECK(dem2d_scene_step(scene, dt, &st));
        if (st.contacts > 0) {
            touching = 1;
            ++steps_in_contact;
        } else if (touching) {
            break;
        }
    }
    double v[4];
    CHECK(dem2d_scene_get_velocities(scene, v, 4));
    CHECK(dem2d_scene_get_positions(scene, xy, 4));
    double e = (v[2] - v[0]) / 0.2;
    double duration = steps_in_contact * dt;
    printf("contact duration %.6g (theory %.6g), restitution %.6f\n", duration, t_c, e);
    printf("positions %a %a %a %a\n", xy[0], xy[1], xy[2], xy[3]);
    CHECK(dem2d_scene_free(scene));
    CHECK(dem2d_scene_free(NULL));

    /* Step counting resolves the duration to one step (2 %). */
    if (fabs(duration - t_c) > 1.5 * dt || fabs(e - 1.0) > 5e-3) {
        fprintf(stderr, "collision off: duration %g vs %g, e %g\n", duration, t_c, e);
        return 1;
    }
    return 0;
}
