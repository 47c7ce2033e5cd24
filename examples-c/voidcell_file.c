/*
 * The void-cell analysis of an assembly read from a text file (default
 * data/hex_patch.txt): positions, radii, velocities and spins, the contact
 * list with image shifts and normal forces, the periodic cell and its
 * velocity gradient.
 *
 * Prints the summary and every cell's area, valence and gradient as
 * hexadecimal floats (a test compares them bit for bit with the Rust API),
 * then checks that bad input is answered by a status code with every
 * output untouched. Exit status 0 = all good.
 */
#include "dem2d.h"
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct assembly {
    double h[4], l[4];
    size_t n, nc;
    double *x, *r, *u, *w, *f;
    uint32_t *pairs;
    int32_t *shifts;
};

/* Reads the next non-comment line into buf; 0 at end of file. */
static int next_line(FILE *fp, char *buf, int len) {
    while (fgets(buf, len, fp)) {
        if (buf[0] != '#' && buf[0] != '\n') return 1;
    }
    return 0;
}

static int read_assembly(const char *path, struct assembly *a) {
    char line[512];
    size_t k;
    FILE *fp = fopen(path, "r");
    if (!fp) return 0;
    if (!next_line(fp, line, sizeof line) ||
        sscanf(line, "cell %lf %lf %lf %lf", &a->h[0], &a->h[1], &a->h[2], &a->h[3]) != 4)
        goto bad;
    if (!next_line(fp, line, sizeof line) ||
        sscanf(line, "gradient %lf %lf %lf %lf", &a->l[0], &a->l[1], &a->l[2], &a->l[3]) != 4)
        goto bad;
    if (!next_line(fp, line, sizeof line) || sscanf(line, "particles %zu", &a->n) != 1) goto bad;
    a->x = malloc(2 * a->n * sizeof(double));
    a->u = malloc(2 * a->n * sizeof(double));
    a->r = malloc(a->n * sizeof(double));
    a->w = malloc(a->n * sizeof(double));
    for (k = 0; k < a->n; ++k) {
        if (!next_line(fp, line, sizeof line) ||
            sscanf(line, "%lf %lf %lf %lf %lf %lf", &a->x[2 * k], &a->x[2 * k + 1], &a->r[k],
                   &a->u[2 * k], &a->u[2 * k + 1], &a->w[k]) != 6)
            goto bad;
    }
    if (!next_line(fp, line, sizeof line) || sscanf(line, "contacts %zu", &a->nc) != 1) goto bad;
    a->pairs = malloc(2 * a->nc * sizeof(uint32_t));
    a->shifts = malloc(2 * a->nc * sizeof(int32_t));
    a->f = malloc(a->nc * sizeof(double));
    for (k = 0; k < a->nc; ++k) {
        unsigned i, j;
        int sx, sy;
        if (!next_line(fp, line, sizeof line) ||
            sscanf(line, "%u %u %d %d %lf", &i, &j, &sx, &sy, &a->f[k]) != 5)
            goto bad;
        a->pairs[2 * k] = i;
        a->pairs[2 * k + 1] = j;
        a->shifts[2 * k] = sx;
        a->shifts[2 * k + 1] = sy;
    }
    fclose(fp);
    return 1;
bad:
    fclose(fp);
    return 0;
}

static struct dem2d_voidcell_input input_of(const struct assembly *a) {
    struct dem2d_voidcell_input in;
    in.positions.data = a->x;
    in.positions.len = 2 * a->n;
    in.radii.data = a->r;
    in.radii.len = a->n;
    in.pairs.data = a->pairs;
    in.pairs.len = 2 * a->nc;
    in.shifts.data = a->shifts;
    in.shifts.len = 2 * a->nc;
    in.normal_forces.data = a->f;
    in.normal_forces.len = a->nc;
    in.periodic = DEM2D_CELL_PERIODIC;
    memcpy(in.h, a->h, sizeof in.h);
    memcpy(in.cell_gradient, a->l, sizeof in.cell_gradient);
    in.motion.data = a->u;
    in.motion.len = 2 * a->n;
    in.spins.data = a->w;
    in.spins.len = a->n;
    return in;
}

/* Output tables, with room for `cap` cells, filled with a sentinel. */
struct tables {
    size_t cap;
    double *area, *centroid, *grad, *dn, *spin, *slip;
    uint32_t *valence;
    struct dem2d_voidcell_cells cells;
};

static void tables_init(struct tables *t, size_t cap) {
    t->cap = cap;
    t->area = malloc(cap * sizeof(double));
    t->centroid = malloc(2 * cap * sizeof(double));
    t->grad = malloc(4 * cap * sizeof(double));
    t->dn = malloc(cap * sizeof(double));
    t->spin = malloc(cap * sizeof(double));
    t->slip = malloc(cap * sizeof(double));
    t->valence = malloc(cap * sizeof(uint32_t));
    t->cells.area.data = t->area;
    t->cells.area.len = cap;
    t->cells.valence.data = t->valence;
    t->cells.valence.len = cap;
    t->cells.centroid.data = t->centroid;
    t->cells.centroid.len = 2 * cap;
    t->cells.gradient.data = t->grad;
    t->cells.gradient.len = 4 * cap;
    t->cells.d_norm.data = t->dn;
    t->cells.d_norm.len = cap;
    t->cells.material_spin.data = t->spin;
    t->cells.material_spin.len = cap;
    t->cells.slip.data = t->slip;
    t->cells.slip.len = cap;
}

static void tables_fill(struct tables *t) {
    memset(t->area, 0x5a, t->cap * sizeof(double));
    memset(t->centroid, 0x5a, 2 * t->cap * sizeof(double));
    memset(t->grad, 0x5a, 4 * t->cap * sizeof(double));
    memset(t->dn, 0x5a, t->cap * sizeof(double));
    memset(t->spin, 0x5a, t->cap * sizeof(double));
    memset(t->slip, 0x5a, t->cap * sizeof(double));
    memset(t->valence, 0x5a, t->cap * sizeof(uint32_t));
}

/* 1 when every table still holds the sentinel. */
static int tables_untouched(const struct tables *t) {
    const unsigned char *ps[7];
    size_t lens[7], k, q;
    ps[0] = (const unsigned char *)t->area;     lens[0] = t->cap * sizeof(double);
    ps[1] = (const unsigned char *)t->centroid; lens[1] = 2 * t->cap * sizeof(double);
    ps[2] = (const unsigned char *)t->grad;     lens[2] = 4 * t->cap * sizeof(double);
    ps[3] = (const unsigned char *)t->dn;       lens[3] = t->cap * sizeof(double);
    ps[4] = (const unsigned char *)t->spin;     lens[4] = t->cap * sizeof(double);
    ps[5] = (const unsigned char *)t->slip;     lens[5] = t->cap * sizeof(double);
    ps[6] = (const unsigned char *)t->valence;  lens[6] = t->cap * sizeof(uint32_t);
    for (k = 0; k < 7; ++k)
        for (q = 0; q < lens[k]; ++q)
            if (ps[k][q] != 0x5a) return 0;
    return 1;
}

int main(int argc, char **argv) {
    const char *path = argc > 1 ? argv[1] : "data/hex_patch.txt";
    struct assembly a;
    if (!read_assembly(path, &a)) {
        fprintf(stderr, "cannot read %s\n", path);
        return 1;
    }
    size_t ws_len = 0, cap = 0, cells = 0, k;
    CHECK(dem2d_voidcell_workspace_size(a.n, a.nc, &ws_len));
    CHECK(dem2d_voidcell_max_cells(a.nc, &cap));
    /* malloc memory is aligned for any type, so 8-byte aligned. */
    unsigned char *ws = malloc(ws_len + 8);
    struct tables t;
    tables_init(&t, cap);
    struct dem2d_voidcell_input in = input_of(&a);
    struct dem2d_voidcell_options opt;
    CHECK(dem2d_voidcell_options_default(&opt));
    opt.slip_beta = 0.5;
    opt.slip_sense = DEM2D_SLIP_MINUS;
    struct dem2d_voidcell_summary sum, sum0;

    /* Size query: a one-row table is too small; *n_cells says how many. */
    struct dem2d_voidcell_cells small = t.cells;
    small.area.len = 1;
    tables_fill(&t);
    EXPECT(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &small, &cells, &sum),
           DEM2D_STATUS_BUFFER_TOO_SMALL);
    if (cells == 0 || cells > cap || !tables_untouched(&t)) {
        fprintf(stderr, "size query: %zu cells, tables touched %d\n", cells, !tables_untouched(&t));
        return 1;
    }
    printf("size query: %zu cells (bound %zu)\n", cells, cap);

    CHECK(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &t.cells, &cells, &sum));
    double area = 0.0;
    for (k = 0; k < cells; ++k) area += t.area[k];
    const double det = a.h[0] * a.h[3] - a.h[1] * a.h[2];
    printf("particles %zu contacts %zu V %u E %u F %u\n", a.n, a.nc, sum.nodes, sum.edges, sum.cells);
    printf("area sum %.17g det h %.17g\n", area, det);
    printf("mean L %a %a %a %a\n", sum.gradient[0], sum.gradient[1], sum.gradient[2], sum.gradient[3]);
    printf("means %a %a %a %a\n", sum.area, sum.d_norm, sum.material_spin, sum.particle_spin);
    for (k = 0; k < cells; ++k) {
        printf("cell %zu %u %a %a %a %a %a %a %a %a %a %a\n", k, t.valence[k], t.area[k],
               t.centroid[2 * k], t.centroid[2 * k + 1], t.grad[4 * k], t.grad[4 * k + 1],
               t.grad[4 * k + 2], t.grad[4 * k + 3], t.dn[k], t.spin[k], t.slip[k]);
    }
    if ((long)sum.nodes - (long)sum.edges + (long)sum.cells != 0 ||
        fabs(area - det) > 1e-12 * det) {
        fprintf(stderr, "Euler relation or area sum violated\n");
        return 1;
    }

    /* Bad input: each refused with its code, nothing written. */
#define REFUSED(call, code)                                                   \
    do {                                                                      \
        size_t c_ = 777;                                                      \
        tables_fill(&t);                                                      \
        memset(&sum, 0x5a, sizeof sum);                                       \
        memcpy(&sum0, &sum, sizeof sum);                                      \
        EXPECT(call, code);                                                   \
        (void)c_;                                                             \
        if (!tables_untouched(&t) || memcmp(&sum, &sum0, sizeof sum) != 0) { \
            fprintf(stderr, "%s:%d: %s wrote output\n", __FILE__, __LINE__, #call); \
            return 1;                                                         \
        }                                                                     \
    } while (0)
    size_t nc_out = 12345;
    REFUSED(dem2d_voidcell_analyse(NULL, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
            DEM2D_STATUS_NULL_POINTER);
    REFUSED(dem2d_voidcell_analyse(&in, &opt, NULL, ws_len, &t.cells, &nc_out, &sum),
            DEM2D_STATUS_NULL_POINTER);
    REFUSED(dem2d_voidcell_analyse(&in, &opt, ws + 1, ws_len, &t.cells, &nc_out, &sum),
            DEM2D_STATUS_MISALIGNED_BUFFER);
    REFUSED(dem2d_voidcell_analyse(&in, &opt, ws, ws_len - 8, &t.cells, &nc_out, &sum),
            DEM2D_STATUS_BUFFER_TOO_SMALL);
    if (nc_out != 12345) {
        fprintf(stderr, "n_cells written on a refused call\n");
        return 1;
    }
    {
        struct dem2d_voidcell_input b = in;
        b.radii.len = a.n - 1;
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_LENGTH_MISMATCH);
        b = in;
        b.normal_forces.len = a.nc - 1;
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_LENGTH_MISMATCH);
        b = in;
        b.motion.data = NULL;
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_NULL_POINTER);
        b = in;
        b.h[0] = -b.h[0];
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_DEGENERATE_CELL);
        b = in;
        b.cell_gradient[1] = INFINITY;
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_NON_FINITE_INPUT);
        b = in;
        b.periodic = 7;
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_INVALID_ARGUMENT);
    }
    {
        /* Every input array in turn gets a NaN. */
        double *arrays[] = {a.x, a.r, a.u, a.w, a.f};
        for (k = 0; k < 5; ++k) {
            double keep = arrays[k][1];
            arrays[k][1] = NAN;
            REFUSED(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                    DEM2D_STATUS_NON_FINITE_INPUT);
            arrays[k][1] = keep;
        }
        double keep = a.r[3];
        a.r[3] = -0.5;
        REFUSED(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_NON_POSITIVE_VALUE);
        a.r[3] = keep;
        uint32_t kj = a.pairs[5];
        a.pairs[5] = (uint32_t)a.n;
        REFUSED(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_INDEX_OUT_OF_RANGE);
        a.pairs[5] = a.pairs[4];
        a.shifts[4] = 0;
        a.shifts[5] = 0;
        REFUSED(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_SELF_CONTACT);
        free(a.shifts);
        a.shifts = NULL;
        (void)kj;
    }
    {
        struct assembly d;
        if (!read_assembly(path, &d)) return 1;
        /* Contact 1 repeated as contact 0. */
        d.pairs[0] = d.pairs[2];
        d.pairs[1] = d.pairs[3];
        d.shifts[0] = d.shifts[2];
        d.shifts[1] = d.shifts[3];
        struct dem2d_voidcell_input b = input_of(&d);
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_DUPLICATE_CONTACT);
        struct dem2d_voidcell_options o = opt;
        o.slip_sense = 0;
        b = input_of(&d);
        REFUSED(dem2d_voidcell_analyse(&b, &o, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_INVALID_ARGUMENT);
        o = opt;
        o.rigid_fraction = 2.0;
        REFUSED(dem2d_voidcell_analyse(&b, &o, ws, ws_len, &t.cells, &nc_out, &sum),
                DEM2D_STATUS_INVALID_ARGUMENT);
        /* A table overlapping an input array. */
        struct dem2d_voidcell_cells alias = t.cells;
        alias.area.data = d.x;
        alias.area.len = 2;
        REFUSED(dem2d_voidcell_analyse(&b, &opt, ws, ws_len, &alias, &nc_out, &sum),
                DEM2D_STATUS_INVALID_ARGUMENT);
        free(d.x); free(d.u); free(d.r); free(d.w); free(d.pairs); free(d.shifts); free(d.f);
    }
    EXPECT(dem2d_voidcell_workspace_size(a.n, a.nc, NULL), DEM2D_STATUS_NULL_POINTER);
    EXPECT(dem2d_voidcell_workspace_size((size_t)-1, 1, &ws_len), DEM2D_STATUS_CAPACITY_EXCEEDED);
    EXPECT(dem2d_voidcell_options_default(NULL), DEM2D_STATUS_NULL_POINTER);
    printf("bad input refused\n");

    free(ws);
    free(a.x); free(a.u); free(a.r); free(a.w); free(a.pairs); free(a.f);
    free(t.area); free(t.centroid); free(t.grad); free(t.dn); free(t.spin); free(t.slip);
    free(t.valence);
    return 0;
}
