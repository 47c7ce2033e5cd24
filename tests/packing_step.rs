//! The critical step of a packing: the Gershgorin bound and the Lanczos
//! estimate of the contact network against the analytic limits of the
//! hexagonal and square lattices and against the limit measured by
//! bisection; the step's stability check firing above the limit and staying
//! quiet below it.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::integrate::Integrator;
use dem2d::scene::{Disk, Scene};
use dem2d::wall::Wall;
use dem2d::Status;

const R: Real = 0.5;
const KN: Real = 1.0e4;
/// Overlap of neighbours, as a fraction of the diameter: small, so that
/// the prestress (the geometric stiffness `fn / d`, about `OVERLAP kn`) and
/// the shortening of the lever arms shift the highest frequency by well
/// under 1 %.
const OVERLAP: Real = 0.002;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Packing {
    /// 10 x 10 disks on a periodic hexagonal lattice (z = 6).
    Hexagonal,
    /// 10 x 10 disks on a periodic square lattice (z = 4).
    Square,
    /// 10 x 10 disks on a square lattice in a box of four walls pressing on
    /// the outer rows.
    SquareInBox,
    /// 100 disks of radii 0.35-0.5, compressed to an area fraction of 0.85
    /// in a periodic cell and relaxed (z about 4).
    Polydisperse,
}

fn mass() -> Real {
    disk_mass(R, 1.0)
}

/// The packing with stiffness ratio `kt / kn` and friction `mu`, its disks
/// given small random velocities and spins (displacements about 1e-7 of
/// the diameter, far below the Coulomb limit of any contact), forces
/// evaluated, the stability check off.
fn packing(kind: Packing, kt_ratio: Real, mu: Real, integ: Integrator) -> Scene<'static> {
    let model = if kt_ratio > 0.0 {
        coulomb(KN, kt_ratio * KN, mu, 0.0)
    } else {
        frictionless(KN, 0.0)
    };
    let d = 2.0 * R * (1.0 - OVERLAP);
    let mut sc = match kind {
        Packing::Hexagonal => {
            let h = d * (3.0 as Real).sqrt() / 2.0;
            let mut sc = scene(100, model, Cell::periodic_rect(10.0 * d, 10.0 * h));
            for j in 0..10 {
                for i in 0..10 {
                    let x = Vec2::new(
                        (i as Real + 0.5 * (j % 2) as Real + 0.25) * d,
                        (j as Real + 0.5) * h,
                    );
                    sc.add_disk(&Disk::at_rest(x, R, 1.0)).unwrap();
                }
            }
            sc
        }
        Packing::Square | Packing::SquareInBox => {
            let cell = if kind == Packing::Square {
                Cell::periodic_rect(10.0 * d, 10.0 * d)
            } else {
                Cell::open_box(-1.0, -1.0, 10.0 * d + 1.0, 10.0 * d + 1.0)
            };
            let mut sc = scene(100, model, cell);
            for j in 0..10 {
                for i in 0..10 {
                    let x = Vec2::new((i as Real + 0.5) * d, (j as Real + 0.5) * d);
                    sc.add_disk(&Disk::at_rest(x, R, 1.0)).unwrap();
                }
            }
            if kind == Packing::SquareInBox {
                // The walls overlap the outer disks by the pair overlap
                // (the same force: the lattice is in equilibrium).
                let (lo, hi) = (R * OVERLAP, 10.0 * d - R * OVERLAP);
                for (pt, nrm) in [
                    (Vec2::new(0.0, lo), Vec2::new(0.0, 1.0)),
                    (Vec2::new(lo, 0.0), Vec2::new(1.0, 0.0)),
                    (Vec2::new(hi, 0.0), Vec2::new(-1.0, 0.0)),
                    (Vec2::new(0.0, hi), Vec2::new(0.0, -1.0)),
                ] {
                    sc.add_wall(Wall::new(pt, nrm).unwrap()).unwrap();
                }
            }
            sc
        }
        Packing::Polydisperse => polydisperse(model),
    };
    let mut p = *sc.params();
    p.integrator = integ;
    p.damping.local = 0.0;
    p.model = model;
    sc.set_params(p).unwrap();
    sc.set_stability_check(false);
    let mut rng = Rng(7);
    let v = 1e-4 * (KN / mass()).sqrt() * 2.0 * R * 1e-3;
    for k in 0..sc.len() {
        sc.set_motion(
            k,
            Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * v,
            (rng.uniform() - 0.5) * v / R,
        )
        .unwrap();
    }
    sc.compute_forces().unwrap();
    sc
}

/// The polydisperse packing: the gas of `common`, compressed with local
/// damping to an area fraction of 0.85 and relaxed, frictionless (`mu = 0`:
/// no tangential spring is stretched when the friction is switched on).
fn polydisperse(model: dem2d::scene::ContactModel) -> Scene<'static> {
    let prep = match model {
        dem2d::scene::ContactModel::LinearCoulomb(law) => coulomb(KN, law.kt, 0.0, 0.3),
        _ => frictionless(KN, 0.3),
    };
    let mut sc = gas(100, 0.35, 0.5, 0.5, prep, 5);
    let mut p = *sc.params();
    p.skin = 0.1;
    p.damping.local = 0.7;
    sc.set_params(p).unwrap();
    let dt = 0.1 * sc.critical_time_step();
    sc.set_velocity_gradient(dem2d::geom::Mat2::identity() * -0.05)
        .unwrap();
    let mut guard = 0;
    while sc.solid_area() / sc.cell().area() < 0.85 && guard < 100_000 {
        sc.step(dt).unwrap();
        guard += 1;
    }
    sc.set_velocity_gradient(dem2d::geom::Mat2::zeros())
        .unwrap();
    for _ in 0..50_000 {
        if sc.step(dt).unwrap().unbalanced_ratio < 1e-7 {
            break;
        }
    }
    let mut p = *sc.params();
    p.model = model;
    sc.set_params(p).unwrap();
    sc
}

/// Whether `steps` steps of `dt` blow up: a step error, or the kinetic
/// energy above 1000 times its start (a stable run stays within a factor
/// of a few: the highest mode holds a small share of the energy).
fn blows_up(sc: &mut Scene, dt: Real, steps: usize) -> bool {
    let ke = |sc: &Scene| {
        let (t, r) = sc.kinetic_energy();
        t + r
    };
    let e0 = ke(sc);
    for _ in 0..steps / 20 {
        if sc.run(dt, 20).is_err() || ke(sc).is_nan() || ke(sc) >= 1e3 * e0 {
            return true;
        }
    }
    false
}

/// The measured stability limit (time), by bisection between 0.7 and 1.3
/// times the Lanczos estimate to a relative width of 1e-4, each trial 3000
/// steps from the same start; `None` when even the lower end blows up (the
/// frictionless square lattice under compression buckles at any step: a
/// mechanical instability, not a numerical one).
fn try_measured_limit(kind: Packing, kt_ratio: Real, mu: Real) -> Option<Real> {
    let est = base_limit(kind, kt_ratio, mu);
    let (mut lo, mut hi) = (0.7 * est, 1.3 * est);
    let trial = |dt: Real| {
        let mut sc = packing(kind, kt_ratio, mu, Integrator::VelocityVerlet);
        blows_up(&mut sc, dt, 3000)
    };
    if trial(lo) {
        return None;
    }
    assert!(
        trial(hi),
        "{kind:?} {kt_ratio}: stable at 1.3 x the estimate"
    );
    while hi - lo > 1e-4 * hi {
        let mid = 0.5 * (lo + hi);
        if trial(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

fn measured_limit(kind: Packing, kt_ratio: Real, mu: Real) -> Real {
    try_measured_limit(kind, kt_ratio, mu).expect("a stable lower end")
}

/// `(pair, Gershgorin, Lanczos)` steps of the packing (time).
fn bounds(kind: Packing, kt_ratio: Real, mu: Real) -> (Real, Real, Real) {
    let mut sc = packing(kind, kt_ratio, mu, Integrator::VelocityVerlet);
    let mut rows = vec![0.0; 3 * sc.len()];
    let g_rows = sc.packing_critical_step(&mut rows);
    let g = sc.packing_critical_time_step().unwrap();
    assert_eq!(g.to_bits(), g_rows.to_bits(), "the two Gershgorin entries");
    (
        sc.critical_time_step(),
        g,
        sc.packing_stability_limit().unwrap(),
    )
}

fn base_limit(kind: Packing, kt_ratio: Real, mu: Real) -> Real {
    bounds(kind, kt_ratio, mu).2
}

/// Analytic highest squared frequency of the lattices (times m / kn), with
/// the lever arm `rho = r (1 - OVERLAP)` of the overlapping disks:
///
/// * the all-spinning mode (every disk turning the same way, no
///   translation), whose tangential springs each stretch by `2 rho theta`:
///   `w^2 = z kt (2 rho)^2 / (2 I) = 4 z kt rho^2 / (m r^2)`, 24 kt/m on the
///   hexagonal lattice (z = 6), 16 kt/m on the square one (z = 4);
/// * the translational mode at the zone boundary, neighbours in
///   anti-phase: `6 kn + 2 kt` (hexagonal, the M point: four of the six
///   neighbours in anti-phase) and `4 (kn + kt)` (square, the corner).
///
/// Rotation and translation decouple at both wave vectors (their coupling
/// goes with `sin(k a)`, zero there).
fn lattice_w2(kind: Packing, kt_ratio: Real) -> Real {
    let rho = R * (1.0 - OVERLAP);
    let spin = |z: Real| 4.0 * z * kt_ratio * rho * rho / (R * R);
    match kind {
        Packing::Hexagonal => spin(6.0).max(6.0 + 2.0 * kt_ratio),
        Packing::Square => spin(4.0).max(4.0 * (1.0 + kt_ratio)),
        _ => unreachable!(),
    }
}

#[test]
fn lattice_bounds_against_analytic_values() {
    let scale = (mass() / KN).sqrt();
    for kind in [Packing::Hexagonal, Packing::Square] {
        for kt in [0.0, 0.25, 0.5, 1.0] {
            let (pair, g, l) = bounds(kind, kt, 0.5);
            let exact = 2.0 / lattice_w2(kind, kt).sqrt() * scale;
            // The Lanczos estimate from above, within 1e-3 of the limit.
            assert!(
                l >= exact * (1.0 - 1e-9) && l <= exact * (1.0 + 1e-3),
                "{kind:?} kt/kn {kt}: Lanczos {l} vs {exact}"
            );
            // The Gershgorin bound below it; the pair bound above it.
            assert!(g <= exact, "{kind:?} kt/kn {kt}: Gershgorin {g} > {exact}");
            assert!(
                g >= 0.5 * exact,
                "{kind:?} kt/kn {kt}: Gershgorin {g} too loose"
            );
            assert!(pair > exact, "{kind:?} kt/kn {kt}: pair {pair} <= {exact}");
        }
    }
    // The reported numbers: on the hexagonal lattice with kt = kn the limit
    // is half the pair bound 2 / sqrt(6) sqrt(m / kn).
    let (pair, _, l) = bounds(Packing::Hexagonal, 1.0, 0.5);
    assert!((pair / scale - 2.0 / (6.0 as Real).sqrt()).abs() < 1e-12);
    assert!(
        (l / pair - 0.5 / (1.0 - OVERLAP)).abs() < 1e-3,
        "{}",
        l / pair
    );
}

#[test]
fn measured_limit_is_the_lanczos_estimate_and_above_gershgorin() {
    for (kind, kt) in [
        (Packing::Hexagonal, 1.0),
        (Packing::Hexagonal, 0.0),
        (Packing::SquareInBox, 0.5),
    ] {
        let (_, g, l) = bounds(kind, kt, 0.5);
        let measured = measured_limit(kind, kt, 0.5);
        assert!(g < measured, "{kind:?} {kt}: Gershgorin {g} >= {measured}");
        // The linear limit holds to the prestress (about OVERLAP) and the
        // bisection's width.
        assert!(
            (l / measured - 1.0).abs() < 5e-3,
            "{kind:?} {kt}: Lanczos {l} vs measured {measured}"
        );
    }
}

/// Steps `steps` times with the check on; the first error, with the state
/// checked unchanged by it.
fn checked_run(sc: &mut Scene, dt: Real, steps: usize) -> Result<(), Status> {
    sc.set_stability_check(true);
    for _ in 0..steps {
        let x: Vec<Vec2> = sc.positions().to_vec();
        let v: Vec<Vec2> = sc.velocities().to_vec();
        let w: Vec<Real> = sc.spins().to_vec();
        let (t, n) = (sc.time(), sc.steps());
        if let Err(e) = sc.step(dt) {
            assert_eq!(
                sc.positions(),
                &x[..],
                "positions written by a refused step"
            );
            assert_eq!(sc.velocities(), &v[..]);
            assert_eq!(sc.spins(), &w[..]);
            assert_eq!((sc.time(), sc.steps()), (t, n));
            return Err(e);
        }
    }
    Ok(())
}

#[test]
fn stability_check_fires_above_the_measured_limit_and_not_below() {
    // The reference lattice: hexagonal, kt = kn, mu = 0.5.
    let limit = measured_limit(Packing::Hexagonal, 1.0, 0.5);
    for integ in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
        for f in [1.03, 1.1, 1.8] {
            let mut sc = packing(Packing::Hexagonal, 1.0, 0.5, integ);
            let r = checked_run(&mut sc, f * limit, 10);
            assert_eq!(r, Err(Status::UnstableStep), "{integ:?} at {f}");
            // Unchecked, the same run blows up (and Coulomb sliding then
            // holds it, every step returning Ok).
            let mut sc = packing(Packing::Hexagonal, 1.0, 0.5, integ);
            assert!(blows_up(&mut sc, f * limit, 2000), "{integ:?} at {f}");
        }
        let mut sc = packing(Packing::Hexagonal, 1.0, 0.5, integ);
        let ke0 = sc.kinetic_energy();
        checked_run(&mut sc, 0.97 * limit, 20_000).expect("quiet at 0.97 of the limit");
        let ke = sc.kinetic_energy();
        assert!(
            ke.0 + ke.1 < 100.0 * (ke0.0 + ke0.1),
            "{integ:?}: {ke:?} from {ke0:?}"
        );
    }
    // The reported 0.55 of the pair bound is above the limit, too.
    let mut sc = packing(Packing::Hexagonal, 1.0, 0.5, Integrator::VelocityVerlet);
    let dt = 0.55 * sc.critical_time_step();
    assert_eq!(checked_run(&mut sc, dt, 1), Err(Status::UnstableStep));
}

#[test]
fn stability_check_sees_walls_and_spares_forward_euler() {
    let (_, g, l) = bounds(Packing::SquareInBox, 1.0, 0.5);
    assert!(g < l);
    let mut sc = packing(Packing::SquareInBox, 1.0, 0.5, Integrator::VelocityVerlet);
    assert_eq!(checked_run(&mut sc, 1.05 * l, 1), Err(Status::UnstableStep));
    let mut sc = packing(Packing::SquareInBox, 1.0, 0.5, Integrator::VelocityVerlet);
    checked_run(&mut sc, 0.95 * l, 200).unwrap();
    let mut sc = packing(Packing::SquareInBox, 1.0, 0.5, Integrator::ForwardEuler);
    checked_run(&mut sc, 1.05 * l, 1).expect("forward Euler is not checked");
}

/// The table of docs/ARCHITECTURE.md ("The critical step of a packing"):
/// `cargo test --release --test packing_step -- --ignored --nocapture`.
#[test]
#[ignore]
fn table_of_bounds_against_measured_limits() {
    let scale = (mass() / KN).sqrt();
    println!("| packing | kt/kn | pair | Gershgorin | Lanczos | measured | Gershgorin / measured | Lanczos / measured |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for kind in [
        Packing::Hexagonal,
        Packing::Square,
        Packing::SquareInBox,
        Packing::Polydisperse,
    ] {
        for kt in [0.0, 0.5, 1.0] {
            let (pair, g, l) = bounds(kind, kt, 0.5);
            let row = format!(
                "| {kind:?} | {kt} | {:.4} | {:.4} | {:.4} |",
                pair / scale,
                g / scale,
                l / scale
            );
            match try_measured_limit(kind, kt, 0.5) {
                Some(m) => println!("{row} {:.4} | {:.3} | {:.4} |", m / scale, g / m, l / m),
                None => println!("{row} buckles | - | - |"),
            }
        }
    }
}

/// What the step's check costs: the polydisperse packing sheared (so that
/// the pair list is rebuilt), 20 000 steps with the check on and off, at
/// the default step (below the Gershgorin bound: one pass per rebuild) and
/// at 0.9 of the limit (above it: the Lanczos estimate, reused while the
/// bound holds). The same bits either way.
/// `cargo test --release --test packing_step -- --ignored cost --nocapture`.
#[test]
#[ignore]
fn cost_of_the_stability_check() {
    let base = packing(Packing::Polydisperse, 1.0, 0.5, Integrator::VelocityVerlet);
    let limit = base_limit(Packing::Polydisperse, 1.0, 0.5);
    for (name, dt) in [
        ("0.1 x pair", 0.1 * base.critical_time_step()),
        ("0.9 x limit", 0.9 * limit),
    ] {
        let mut times = Vec::new();
        let mut states = Vec::new();
        for on in [false, true, false, true] {
            let mut sc = packing(Packing::Polydisperse, 1.0, 0.5, Integrator::VelocityVerlet);
            let mut p = *sc.params();
            p.skin = 0.05;
            sc.set_params(p).unwrap();
            sc.set_velocity_gradient(dem2d::geom::Mat2::new(0.0, 0.02, 0.0, 0.0))
                .unwrap();
            sc.set_stability_check(on);
            let t = std::time::Instant::now();
            let r = sc.run(dt, 20_000).unwrap();
            times.push((on, t.elapsed().as_secs_f64(), r.rebuilds));
            states.push(sc.positions().to_vec());
        }
        assert!(
            states.iter().all(|s| *s == states[0]),
            "{name}: bits differ"
        );
        println!("{name}: (check, seconds, rebuilds) {times:?}");
    }
}

/// The detector's behaviour on the reference lattice at each factor of the
/// measured limit: the checked step's outcome, and unchecked, the kinetic
/// energy after 20 000 steps (and its largest value on the way) over its
/// start, and how many of those steps returned an error.
/// `cargo test --release --test packing_step -- --ignored factors --nocapture`.
#[test]
#[ignore]
fn detector_at_factors_of_the_limit() {
    let limit = measured_limit(Packing::Hexagonal, 1.0, 0.5);
    let scale = (mass() / KN).sqrt();
    println!("measured limit {:.5} sqrt(m / kn)", limit / scale);
    println!(
        "| dt / limit | checked step | unchecked: KE end / start | KE max / start | failed steps |"
    );
    println!("| --- | --- | --- | --- | --- |");
    for f in [0.97, 1.03, 1.1, 1.8] {
        let mut sc = packing(Packing::Hexagonal, 1.0, 0.5, Integrator::VelocityVerlet);
        let checked = checked_run(&mut sc, f * limit, 20_000);
        let done = sc.steps();
        let mut sc = packing(Packing::Hexagonal, 1.0, 0.5, Integrator::VelocityVerlet);
        let ke = |sc: &Scene| {
            let (t, r) = sc.kinetic_energy();
            t + r
        };
        let e0 = ke(&sc);
        let (mut worst, mut failed): (Real, usize) = (0.0, 0);
        for _ in 0..1000 {
            if sc.run(f * limit, 20).is_err() {
                failed += 1;
            }
            worst = worst.max(ke(&sc) / e0);
        }
        println!(
            "| {f} | {} | {:.2e} | {:.2e} | {failed} of 1000 runs of 20 |",
            match checked {
                Ok(()) => "Ok (20 000 steps)".to_string(),
                Err(e) => format!("{e:?} after {done} steps"),
            },
            ke(&sc) / e0,
            worst
        );
    }
}
