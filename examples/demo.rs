//! A first look at dem2d: a periodic assembly of polydisperse disks
//! (diameters 0.45-1.40 D50, the papers' range) is compacted isotropically,
//! then compressed vertically by a small strain; the void cells of the
//! load-bearing network and their velocity gradients are measured from the
//! particle displacements over that increment.
//!
//! `cargo run --release --example demo [n_disks]` (default 2000).

use dem2d::cell::Cell;
use dem2d::contact::LinearCoulomb;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::{Assembly, Domain};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use dem2d::voidcell::{self, Motion, Options};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let t0 = Instant::now();
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        rng ^= rng >> 12;
        rng ^= rng << 25;
        rng ^= rng >> 27;
        (rng.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as Real / (1u64 << 53) as Real
    };
    let radii: Vec<Real> = (0..n).map(|_| 0.5 * (0.45 + 0.95 * uniform())).collect();
    let solid: Real = radii.iter().map(|r| core::f64::consts::PI * r * r).sum();
    // A loose square grid (pitch >= the largest diameter) at packing fraction 0.35.
    let side = (solid / 0.35).sqrt();
    let m = (n as Real).sqrt().ceil() as usize;
    let pitch = side / m as Real;
    // Frictionless compaction (friction off to reach a dense state), then mu = 0.5.
    let law = LinearCoulomb {
        kn: 1e5,
        kt: 1e5,
        mu: 0.0,
        damping_ratio: 0.1,
    };
    let mut p = StepParams::new(ContactModel::LinearCoulomb(law));
    p.skin = 0.1;
    p.damping.local = 0.7;
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        p,
        Cell::periodic_rect(side, side),
    )
    .unwrap();
    for (k, r) in radii.iter().enumerate() {
        let room = (pitch - 2.0 * r).max(0.0);
        let x = Vec2::new(
            ((k % m) as Real + 0.5) * pitch + (uniform() - 0.5) * room,
            ((k / m) as Real + 0.5) * pitch + (uniform() - 0.5) * room,
        );
        sc.add_disk(&Disk::at_rest(x, *r, 1.0)).unwrap();
    }
    let dt = sc.default_time_step();
    println!(
        "{n} disks, D50 ~ 1, kn = kt = 1e5, dt = {dt:.3e} ({:.2} of the pair critical step)",
        dt / sc.critical_time_step()
    );
    sc.set_velocity_gradient(Mat2::identity() * -0.2).unwrap();
    let mut steps = 0u64;
    while solid / sc.cell().area() < 0.845 {
        sc.step(dt).unwrap();
        steps += 1;
    }
    sc.set_velocity_gradient(Mat2::zeros()).unwrap();
    for _ in 0..20_000 {
        steps += 1;
        if sc.step(dt).unwrap().unbalanced_ratio < 1e-4 {
            break;
        }
    }
    let st = *sc.last_stats();
    let s = sc.stress(false);
    println!(
        "compacted in {steps} steps: packing fraction {:.4}, coordination {:.2}, unbalanced ratio {:.1e}, p = {:.4e}",
        solid / sc.cell().area(),
        2.0 * st.contacts as Real / n as Real,
        st.unbalanced_ratio,
        -0.5 * (s[(0, 0)] + s[(1, 1)])
    );
    // Friction on, a vertical compression increment of 0.02 %.
    let mut p = *sc.params();
    p.model = ContactModel::LinearCoulomb(LinearCoulomb { mu: 0.5, ..law });
    sc.set_params(p).unwrap();
    let before = by_id(&sc, sc.positions());
    let h0 = sc.cell().h;
    let rate = -0.01;
    let l = Mat2::new(0.0, 0.0, 0.0, rate);
    sc.set_velocity_gradient(l).unwrap();
    let increment_steps = (2e-4 / (-rate * dt)).ceil() as usize;
    for _ in 0..increment_steps {
        sc.step(dt).unwrap();
    }
    sc.set_velocity_gradient(Mat2::zeros()).unwrap();
    let after = by_id(&sc, sc.positions());
    // Displacements, unwrapped to the nearest image of the affine map.
    let h1 = sc.cell().h;
    let f = h1 * h0.try_inverse().unwrap();
    let hinv = h1.try_inverse().unwrap();
    let disp: Vec<Vec2> = before
        .iter()
        .zip(&after)
        .map(|(x0, x1)| {
            let mut d = x1 - f * x0;
            let s = hinv * d;
            d -= h1 * Vec2::new(s.x.round(), s.y.round());
            d + (f - Mat2::identity()) * x0
        })
        .collect();
    let spins = vec![0.0; n];
    // The analysis of the final state's contacts.
    let (pairs, shifts) = sc.pairs();
    let fn_: Vec<Real> = sc.pair_forces().iter().map(|f| f[0]).collect();
    let pos = sc.positions().to_vec();
    let perm_disp: Vec<Vec2> = sc.ids().iter().map(|&id| disp[id as usize]).collect();
    let assembly = Assembly {
        positions: &pos,
        radii: sc.radii(),
        pairs,
        shifts,
        forces: &fn_,
        domain: Domain::Periodic(h1),
    };
    let motion = Motion {
        motion: &perm_disp,
        spins: &spins,
        cell_gradient: f - Mat2::identity(),
    };
    let mut ws = vec![0u64; voidcell::workspace_size(n, pairs.len()).div_ceil(8)];
    let bytes =
        unsafe { core::slice::from_raw_parts_mut(ws.as_mut_ptr() as *mut u8, ws.len() * 8) };
    let t1 = Instant::now();
    let cells = voidcell::analyse(&assembly, &motion, &Options::default(), bytes).unwrap();
    let ta = t1.elapsed();
    let r = cells.graph.report;
    let area_sum: Real = cells.area.iter().sum();
    println!(
        "void cells: {} load-bearing particles ({} rattlers), {} branch vectors, {} cells; V - E + F = {}",
        r.nodes, r.rattlers, r.edges, r.cells,
        r.nodes as i64 - r.edges as i64 + r.cells as i64
    );
    println!(
        "cell areas sum to {:.6} of det h; analysis took {:.1} ms",
        area_sum / h1.determinant(),
        ta.as_secs_f64() * 1e3
    );
    let g = cells.means.gradient;
    println!(
        "area-weighted mean displacement gradient [[{:.3e}, {:.3e}], [{:.3e}, {:.3e}]] (imposed e22 = {:.3e})",
        g[(0, 0)], g[(0, 1)], g[(1, 0)], g[(1, 1)], f[(1, 1)] - 1.0
    );
    let mean_valence: Real =
        cells.valence.iter().map(|&v| v as Real).sum::<Real>() / r.cells as Real;
    println!(
        "mean valence {mean_valence:.3}; total time {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}

fn by_id(sc: &Scene, v: &[Vec2]) -> Vec<Vec2> {
    let mut out = vec![Vec2::zeros(); v.len()];
    for (id, x) in sc.ids().iter().zip(v) {
        out[*id as usize] = *x;
    }
    out
}
