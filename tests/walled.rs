//! The walled-specimen protocol of Li et al. on small specimens: the
//! deposit settles into a packing of the expected density, the pressure
//! servo holds p while the specimen is sheared, the strains follow the
//! polygon, and bad programs are refused with nothing changed.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::integrate::Damping;
use dem2d::protocol::walled::*;
use dem2d::protocol::{Equilibrium, Servo};
use dem2d::scene::{Capacities, Disk, Scene};
use dem2d::wall::Wall;
use dem2d::Status;
use std::f64::consts::PI;

/// The paper's disks (SI): diameters 0.1-0.3 mm, thickness 0.2 mm,
/// kn = kt = 1e5 N/m; density 2650 kg/m^3.
const KN: Real = 1e5;
const RHO: Real = 2650.0;
const THICK: Real = 2e-4;

fn params(mu: Real, local: Real) -> dem2d::scene::StepParams {
    let mut p = dem2d::scene::StepParams::new(coulomb(KN, KN, mu, 0.1));
    p.thickness = THICK;
    p.skin = 2e-5;
    p.damping = Damping {
        local,
        ..Damping::NONE
    };
    p
}

/// About `n` disks on a grid inside a hexagon of circumradius `rad`
/// about the origin, in a scene with its walls.
fn hexagon_specimen(rad: Real, mu: Real, seed: u64) -> (Scene<'static>, Specimen) {
    let mut v = [Vec2::zeros(); MAX_SIDES];
    regular_polygon(6, rad, Vec2::zeros(), &mut v).unwrap();
    let poly = &v[..6];
    let pitch = 3.05e-4;
    let m = (2.0 * rad / pitch) as i32 + 1;
    let mut rng = Rng(seed);
    let mut disks = Vec::new();
    for i in -m..=m {
        for j in -m..=m {
            let x = Vec2::new(i as Real * pitch, j as Real * pitch);
            let d = 1e-4 + 2e-4 * rng.uniform();
            if disk_inside(poly, x, 0.5 * pitch) {
                disks.push((x, 0.5 * d));
            }
        }
    }
    let caps = Capacities {
        walls: MAX_SIDES,
        ..Capacities::for_particles(disks.len())
    };
    let b = 1.2 * rad;
    let mut sc = Scene::new(caps, params(mu, 0.7), Cell::open_box(-b, -b, b, b)).unwrap();
    for (x, r) in disks {
        sc.add_disk(&Disk::at_rest(x, r, RHO)).unwrap();
    }
    let spec = Specimen::add_to(&mut sc, poly).unwrap();
    (sc, spec)
}

fn equilibrium() -> Equilibrium {
    Equilibrium {
        unbalanced_ratio: 1e-2,
        stress_tolerance: 1e-2,
        min_steps: 20,
        max_steps: 20_000,
    }
}

/// Consolidation to 1000 kPa, then 12 increments of 2.5e-4 at constant
/// mean pressure. Every increment must end in equilibrium with p within
/// the criterion's 1 % of p_c (what "the servo holds p" means here); eps1
/// follows the program exactly (the polygon's height is driven to it),
/// eps_v is the area change and eps_q = eps1 - eps2.
#[test]
fn the_servo_holds_the_mean_pressure_while_the_specimen_is_sheared() {
    let (mut sc, spec) = hexagon_specimen(2.2e-3, 0.5, 11);
    let dt = 0.2 * sc.critical_time_step();
    let pc = 1e6;
    let cons = Consolidation {
        pressure: pc,
        servo: Servo {
            gain: 0.3,
            max_strain_per_step: 2e-6,
        },
        equilibrium: equilibrium(),
        max_steps: 500_000,
    };
    let rep = consolidate(&mut sc, &spec, &cons, dt, |_| {}).unwrap();
    assert!(rep.converged, "consolidation: {rep:?}");
    assert!((rep.pressure - pc).abs() <= 1e-2 * pc);
    // The walls are at rest after it.
    assert!(sc.walls().iter().all(|w| w.speed_bound() == 0.0));
    let program = Shearing {
        increment: 2.5e-4,
        apply_steps: 20,
        servo: cons.servo,
        equilibrium: equilibrium(),
    };
    let mut run = ShearRun::start(&sc, spec, program, pc).unwrap();
    let r0 = run.record(&sc, 0, 0, true);
    assert_eq!((r0.eps1, r0.eps2, r0.eps_v, r0.eps_q), (0.0, 0.0, 0.0, 0.0));
    let mut last = r0;
    for k in 1..=12u64 {
        let r = run.increment(&mut sc, dt).unwrap();
        assert!(r.converged, "increment {k}: {r:?}");
        assert!(
            r.pressure_error <= 1e-2,
            "increment {k}: p error {}",
            r.pressure_error
        );
        assert!(
            (r.eps1 - 2.5e-4 * k as Real).abs() < 1e-12,
            "eps1 {}",
            r.eps1
        );
        assert!((r.eps_q - (r.eps1 - r.eps2)).abs() < 1e-15);
        let area = run.specimen.area(&sc);
        assert!((r.eps_v - (1.0 - area / run.specimen.reference_area())).abs() < 1e-15);
        last = r;
    }
    // Sheared: the stress ratio has grown from its consolidated value.
    assert!(
        last.measures.eta > r0.measures.eta + 0.1,
        "eta {} -> {}",
        r0.measures.eta,
        last.measures.eta
    );
    // The polygon is still closed: each side starts where the last ended.
    let w = sc.walls();
    for k in 0..6 {
        assert_eq!(w[k].end, w[(k + 1) % 6].point);
    }
}

/// A deposit of about 300 disks in a box 4 mm wide under G = 100 m/s^2
/// settles (kinetic energy below 1e-4 m g d per disk), and its bulk solid
/// fraction, measured in a window two mean diameters clear of the walls and
/// of the surface, lies in 0.76-0.86: random packings of polydisperse
/// frictional disks settle between random loose (about 0.77 for mu = 0.5)
/// and random close packing (about 0.84-0.85 for this size ratio).
#[test]
fn a_deposit_settles_into_a_random_packing() {
    let w = 4e-3;
    let h = 8e-3;
    let n = 300;
    let mut d = vec![0.0; n];
    uniform_diameters(1e-4, 3e-4, 5, &mut d).unwrap();
    let (c, r) = rectangle_grid(3e-4, w, h);
    let mut slots = vec![0u32; c * r];
    let mut x = vec![Vec2::zeros(); n];
    place_in_rectangle(&d, Vec2::zeros(), w, h, 6, &mut slots, &mut x).unwrap();
    let mut p = params(0.5, 0.1);
    p.gravity = Vec2::new(0.0, -100.0);
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        p,
        Cell::open_box(0.0, 0.0, w, h),
    )
    .unwrap();
    for (pt, nrm) in [
        (Vec2::zeros(), Vec2::new(0.0, 1.0)),
        (Vec2::zeros(), Vec2::new(1.0, 0.0)),
        (Vec2::new(w, 0.0), Vec2::new(-1.0, 0.0)),
    ] {
        sc.add_wall(Wall::new(pt, nrm).unwrap()).unwrap();
    }
    for (xk, dk) in x.iter().zip(&d) {
        sc.add_disk(&Disk::at_rest(*xk, 0.5 * dk, RHO)).unwrap();
    }
    let dt = 0.2 * sc.critical_time_step();
    let crit = Settling {
        kinetic_fraction: 1e-4,
        unbalanced_ratio: 1e-2,
        min_steps: ((2.0 * h / 100.0).sqrt() / dt) as u64,
        max_steps: 3_000_000,
    };
    let rep = deposit(&mut sc, &crit, dt, |_, _| {}).unwrap();
    assert!(rep.settled, "{rep:?}");
    assert!(rep.kinetic_fraction <= 1e-4);
    // Bulk fraction in a window: the disks' area inside it, by sampling
    // points on a fine grid (the window's exact cut of each disk).
    let xs = sc.positions();
    let rs = sc.radii();
    let top = xs.iter().zip(rs).map(|(x, r)| x.y + r).fold(0.0, Real::max);
    let md = 2e-4;
    let (x0, x1, y0, y1) = (2.0 * md, w - 2.0 * md, 2.0 * md, top - 3.0 * md);
    assert!(y1 > y0 + 5.0 * md, "the deposit is too thin: top {top}");
    let steps = 400;
    let mut inside = 0usize;
    for a in 0..steps {
        for b in 0..steps {
            let q = Vec2::new(
                x0 + (x1 - x0) * (a as Real + 0.5) / steps as Real,
                y0 + (y1 - y0) * (b as Real + 0.5) / steps as Real,
            );
            if xs
                .iter()
                .zip(rs)
                .any(|(x, r)| (q - x).norm_squared() < r * r)
            {
                inside += 1;
            }
        }
    }
    let phi = inside as Real / (steps * steps) as Real;
    assert!((0.76..=0.86).contains(&phi), "bulk solid fraction {phi}");
    let _ = PI;
}

#[test]
fn bad_specimens_and_programs_are_refused_with_nothing_changed() {
    let (mut sc, spec) = hexagon_specimen(1.5e-3, 0.2, 3);
    let walls = sc.walls().len();
    // A clockwise polygon, a non-convex one, two vertices.
    let mut v = [Vec2::zeros(); MAX_SIDES];
    regular_polygon(6, 1e-3, Vec2::zeros(), &mut v).unwrap();
    let mut cw = v[..6].to_vec();
    cw.reverse();
    assert_eq!(
        Specimen::add_to(&mut sc, &cw).err(),
        Some(Status::InvalidArgument)
    );
    let mut dent = v[..6].to_vec();
    dent[2] *= 0.2;
    assert_eq!(
        Specimen::add_to(&mut sc, &dent).err(),
        Some(Status::InvalidArgument)
    );
    assert_eq!(
        Specimen::add_to(&mut sc, &v[..2]).err(),
        Some(Status::InvalidArgument)
    );
    // More sides than the scene has room for walls: refused before any is
    // added.
    let mut twelve = [Vec2::zeros(); MAX_SIDES];
    regular_polygon(12, 1e-3, Vec2::zeros(), &mut twelve).unwrap();
    assert_eq!(
        Specimen::add_to(&mut sc, &twelve).err(),
        Some(Status::CapacityExceeded)
    );
    assert_eq!(sc.walls().len(), walls);
    // Programs.
    let dt = 0.2 * sc.critical_time_step();
    let bad = Consolidation {
        pressure: -1.0,
        servo: Servo::default(),
        equilibrium: equilibrium(),
        max_steps: 10,
    };
    let steps = sc.steps();
    assert_eq!(
        consolidate(&mut sc, &spec, &bad, dt, |_| {}).err(),
        Some(Status::NonPositiveValue)
    );
    assert_eq!(sc.steps(), steps);
    let shear = Shearing {
        increment: 0.0,
        apply_steps: 20,
        servo: Servo::default(),
        equilibrium: equilibrium(),
    };
    assert_eq!(
        ShearRun::start(&sc, spec, shear, 1e6).err(),
        Some(Status::InvalidArgument)
    );
    assert_eq!(
        regular_polygon(13, 1.0, Vec2::zeros(), &mut [Vec2::zeros(); 13]).err(),
        Some(Status::InvalidArgument)
    );
}
