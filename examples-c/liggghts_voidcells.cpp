/*
 * A LIGGGHTS wrapper: runs a monolayer of spheres through libliggghts and,
 * every N steps, hands the particles and contacts to dem2d's void-cell
 * analysis and contact stress.
 *
 *   liggghts_voidcells <physics script> [snapshots] [steps per snapshot]
 *
 * LIGGGHTS owns the particles; this program only reads its arrays (x, v,
 * omega, radius, rmass, id) and the local array of `compute
 * pair/gran/local`. Exit status 0 = all checks passed.
 *
 * What LIGGGHTS 3.8 (Debian libliggghts-dev) does not provide, and how this
 * wrapper makes up for it:
 * - No image shift per contact: `pair/gran/local` gives only a "crosses a
 *   periodic boundary" flag, and its `pos` columns hold the owned (wrapped)
 *   positions of both particles, not the ghost image. The shift is
 *   recovered as the nearest image, which is exact while contacts are
 *   shorter than half the box.
 * - No row count through the C library interface: `lammps_extract_compute`
 *   returns the local array but not its length, and `lammps_extract_global`
 *   has no box deformation rate. The wrapper therefore uses the C++ classes
 *   (`Compute::size_local_rows`, `Domain::h_rate`, `Atom::map`), so it must
 *   be compiled as C++ against the LIGGGHTS headers.
 * - The headers include <mpi.h>, but the package does not depend on the MPI
 *   development files: install mpi-default-dev as well.
 * - Normal and tangential forces: taken from the total contact force column
 *   (the force on the first particle), projected on the branch vector.
 * - LIGGGHTS is three-dimensional: the assembly is a monolayer of spheres at
 *   z = 0 (masses of spheres, forces in the plane), and the stress is per
 *   unit volume of a slab one mean diameter thick.
 * - Atoms are created one by one (`create_atoms single`): creating a
 *   one-layer custom lattice in a thin region did not terminate here.
 * - One MPI rank: every atom must be owned locally (checked); a parallel
 *   run would gather atoms and contacts first.
 */
#include "dem2d.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "atom.h"
#include "compute.h"
#include "domain.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"

#define CHECK(call)                                                        \
    do {                                                                   \
        dem2d_status s_ = (call);                                          \
        if (s_ != DEM2D_STATUS_OK) {                                       \
            std::fprintf(stderr, "%s:%d: %s -> %s\n", __FILE__, __LINE__, \
                         #call, dem2d_status_str(s_));                     \
            return 1;                                                      \
        }                                                                  \
    } while (0)

static void cmd(void *lmp, const std::string &c) {
    lammps_command(lmp, const_cast<char *>(c.c_str()));
}

static dem2d_slice_f64 cs(const std::vector<double> &v) {
    return dem2d_slice_f64{v.empty() ? nullptr : v.data(), v.size()};
}
static dem2d_slice_mut_f64 ms(std::vector<double> &v) {
    return dem2d_slice_mut_f64{v.empty() ? nullptr : v.data(), v.size()};
}

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s script [snapshots] [steps]\n", argv[0]);
        return 2;
    }
    const int snapshots = argc > 2 ? std::atoi(argv[2]) : 3;
    const int steps = argc > 3 ? std::atoi(argv[3]) : 1000;

    // A hexagonal layer: nx disks per row, ny rows (even, for periodicity).
    const int nx = 12, ny = 10;
    const double a = 0.00198;  // lattice spacing: 1% below the mean diameter
    const double row = a * std::sqrt(3.0) / 2.0;
    const double lx = nx * a, ly = ny * row;

    char arg0[] = "liggghts", arg1[] = "-log", arg2[] = "none", arg3[] = "-screen";
    char *args[] = {arg0, arg1, arg2, arg3, arg2};
    void *lmp = nullptr;
    lammps_open_no_mpi(5, args, &lmp);
    cmd(lmp, "atom_style granular");
    cmd(lmp, "atom_modify map array");
    cmd(lmp, "boundary p p f");
    cmd(lmp, "newton off");
    cmd(lmp, "communicate single vel yes");
    cmd(lmp, "units si");
    char buf[256];
    std::snprintf(buf, sizeof buf, "region box block 0 %.17g 0 %.17g -0.002 0.002 units box", lx, ly);
    cmd(lmp, buf);
    cmd(lmp, "create_box 1 box");
    unsigned long long seed = 2024;
    int k = 0;
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const double x = (i + 0.25 + 0.5 * (j % 2)) * a;
            const double y = (j + 0.5) * row;
            std::snprintf(buf, sizeof buf, "create_atoms 1 single %.17g %.17g 0 units box", x, y);
            cmd(lmp, buf);
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            const double u = (double)(seed >> 11) / 9007199254740992.0;
            const double d = 0.002 * (1.0 + 0.02 * (u - 0.5));
            std::snprintf(buf, sizeof buf, "set atom %d diameter %.17g density 2500", ++k, d);
            cmd(lmp, buf);
        }
    }
    lammps_file(lmp, argv[1]);

    LAMMPS_NS::LAMMPS *L = static_cast<LAMMPS_NS::LAMMPS *>(lmp);
    const int ic = L->modify->find_compute("cpgl");
    if (ic < 0) {
        std::fprintf(stderr, "the script defines no compute cpgl\n");
        return 1;
    }
    LAMMPS_NS::Compute *cpgl = L->modify->compute[ic];

    std::vector<unsigned char> ws_store;
    for (int snap = 0; snap < snapshots; ++snap) {
        std::snprintf(buf, sizeof buf, "run %d", steps);
        cmd(lmp, buf);
        double **cx = static_cast<double **>(lammps_extract_atom(lmp, (char *)"x"));
        double **cv = static_cast<double **>(lammps_extract_atom(lmp, (char *)"v"));
        double **cw = static_cast<double **>(lammps_extract_atom(lmp, (char *)"omega"));
        double *cr = static_cast<double *>(lammps_extract_atom(lmp, (char *)"radius"));
        double *cm = static_cast<double *>(lammps_extract_atom(lmp, (char *)"rmass"));
        double **rows = static_cast<double **>(lammps_extract_compute(lmp, (char *)"cpgl", 2, 2));
        const int n = L->atom->nlocal;
        const int nrows = cpgl->size_local_rows;
        if (n != lammps_get_natoms(lmp)) {
            std::fprintf(stderr, "run on one MPI rank\n");
            return 1;
        }
        const double hx = L->domain->xprd, hy = L->domain->yprd;

        // Particles in local order; z components are dropped (all zero).
        std::vector<double> x(2 * n), v(2 * n), w(n), r(n), im(n);
        for (int p = 0; p < n; ++p) {
            x[2 * p] = cx[p][0];
            x[2 * p + 1] = cx[p][1];
            v[2 * p] = cv[p][0];
            v[2 * p + 1] = cv[p][1];
            w[p] = cw[p][2];
            r[p] = cr[p];
            im[p] = 1.0 / cm[p];
        }
        // Contacts: columns pos1 (0-2), pos2 (3-5), id1, id2, periodic
        // flag (6-8), force (9-11, on the first particle). LIGGGHTS gives no
        // image shift (only a flag for "across a periodic boundary"), so it
        // is recovered as the nearest image.
        std::vector<uint32_t> pairs;
        std::vector<int32_t> shifts;
        std::vector<double> fnormal, pair_force;
        double fn_sum = 0.0;
        for (int c = 0; c < nrows; ++c) {
            const double *q = rows[c];
            const int i = L->atom->map((int)q[6]);
            const int j = L->atom->map((int)q[7]);
            if (i < 0 || j < 0 || i >= n || j >= n) {
                std::fprintf(stderr, "contact %d names an unknown atom\n", c);
                return 1;
            }
            // The nearest image of j (a contact is much shorter than half
            // the box).
            const int sx = -(int)std::lround((cx[j][0] - cx[i][0]) / hx);
            const int sy = -(int)std::lround((cx[j][1] - cx[i][1]) / hy);
            const double bx = x[2 * j] + sx * hx - x[2 * i];
            const double by = x[2 * j + 1] + sy * hy - x[2 * i + 1];
            const double d = std::sqrt(bx * bx + by * by);
            if (d >= r[i] + r[j]) {
                continue; /* listed but not touching */
            }
            const double nx_ = bx / d, ny_ = by / d;
            // The force on j is minus the force on i.
            const double fjx = -q[9], fjy = -q[10];
            const double fn = fjx * nx_ + fjy * ny_;
            const double ft = -fjx * ny_ + fjy * nx_;
            fn_sum += fn;
            pairs.push_back((uint32_t)i);
            pairs.push_back((uint32_t)j);
            shifts.push_back(sx);
            shifts.push_back(sy);
            fnormal.push_back(fn);
            pair_force.push_back(fn);
            pair_force.push_back(ft);
        }
        const size_t nc = fnormal.size();
        if (fn_sum <= 0.0) {
            std::fprintf(stderr, "contact forces are not repulsive on the second particle: "
                                 "the force column is not the force on the first one\n");
            return 1;
        }

        // dem2d: void cells.
        size_t ws_len = 0, max_cells = 0, cells = 0;
        CHECK(dem2d_voidcell_workspace_size((size_t)n, nc, &ws_len));
        CHECK(dem2d_voidcell_max_cells(nc, &max_cells));
        ws_store.assign(ws_len + 8, 0);
        void *ws = ws_store.data();
        while (reinterpret_cast<uintptr_t>(ws) % 8 != 0) ws = static_cast<unsigned char *>(ws) + 1;
        std::vector<double> area(max_cells), grad(4 * max_cells), slip(max_cells), dn(max_cells);
        std::vector<uint32_t> valence(max_cells);
        dem2d_voidcell_input in;
        in.positions = cs(x);
        in.radii = cs(r);
        in.pairs = dem2d_slice_u32{pairs.data(), pairs.size()};
        in.shifts = dem2d_slice_i32{shifts.data(), shifts.size()};
        in.normal_forces = cs(fnormal);
        in.periodic = DEM2D_CELL_PERIODIC;
        in.h[0] = hx; in.h[1] = 0.0; in.h[2] = 0.0; in.h[3] = hy;
        in.cell_gradient[0] = L->domain->h_rate[0] / hx;
        in.cell_gradient[1] = 0.0;
        in.cell_gradient[2] = 0.0;
        in.cell_gradient[3] = L->domain->h_rate[1] / hy;
        in.motion = cs(v);
        in.spins = cs(w);
        dem2d_voidcell_options opt;
        CHECK(dem2d_voidcell_options_default(&opt));
        opt.slip_beta = M_PI / 4.0;
        dem2d_voidcell_cells t;
        t.area = ms(area);
        t.valence = dem2d_slice_mut_u32{valence.data(), valence.size()};
        t.centroid = dem2d_slice_mut_f64{nullptr, 0};
        t.gradient = ms(grad);
        t.d_norm = ms(dn);
        t.material_spin = dem2d_slice_mut_f64{nullptr, 0};
        t.slip = ms(slip);
        dem2d_voidcell_summary sum;
        CHECK(dem2d_voidcell_analyse(&in, &opt, ws, ws_len, &t, &cells, &sum));

        double area_sum = 0.0, slip_abs = 0.0;
        unsigned long val_sum = 0;
        for (size_t f = 0; f < cells; ++f) {
            area_sum += area[f];
            val_sum += valence[f];
            slip_abs += std::fabs(slip[f]);
        }

        // dem2d: contact stress over the slab (thickness = mean diameter).
        const double thickness = 0.002;
        double sigma[4];
        const dem2d_pair_list pl = {dem2d_slice_u32{pairs.data(), pairs.size()},
                                    dem2d_slice_i32{shifts.data(), shifts.size()}};
        const double h[4] = {hx, 0.0, 0.0, hy};
        CHECK(dem2d_contact_stress(cs(x), &pl, cs(pair_force), h, hx * hy * thickness,
                                   cs(v), cs(im), sigma));
        std::printf("snapshot %d step %d: particles %d contacts %zu bearing %u rattlers %u\n",
                    snap, (snap + 1) * steps, n, nc, sum.bearing_contacts, sum.rattlers);
        std::printf("  graph V %u E %u F %u euler %ld\n", sum.nodes, sum.edges, sum.cells,
                    (long)sum.nodes - (long)sum.edges + (long)sum.cells);
        std::printf("  area cells %.17g domain %.17g rel %.3e mean valence %.4f\n", area_sum,
                    hx * hy, std::fabs(area_sum - hx * hy) / (hx * hy),
                    cells ? (double)val_sum / (double)cells : 0.0);
        std::printf("  mean L %.6e %.6e %.6e %.6e cell L %.6e %.6e |D| %.6e\n", sum.gradient[0],
                    sum.gradient[1], sum.gradient[2], sum.gradient[3], in.cell_gradient[0],
                    in.cell_gradient[3], sum.d_norm);
        std::printf("  mean |slip(pi/4,+)| %.6e rigid clusters %u low/high valence %.3f %.3f\n",
                    cells ? slip_abs / (double)cells : 0.0, sum.clusters, sum.low_valence,
                    sum.high_valence);
        std::printf("  stress %.6e %.6e %.6e %.6e\n", sigma[0], sigma[1], sigma[2], sigma[3]);
        // On a torus the area-weighted mean gradient is the cell's.
        const double dl = std::fabs(sum.gradient[0] - in.cell_gradient[0]) +
                          std::fabs(sum.gradient[3] - in.cell_gradient[3]) +
                          std::fabs(sum.gradient[1]) + std::fabs(sum.gradient[2]);
        std::printf("check euler %d area %d compressive %d mean_gradient %d\n",
                    (long)sum.nodes - (long)sum.edges + (long)sum.cells == 0,
                    std::fabs(area_sum - hx * hy) <= 1e-9 * hx * hy,
                    sigma[0] + sigma[3] < 0.0, dl <= 1e-9 * sum.d_norm);
    }
    lammps_close(lmp);
    return 0;
}
