//! Sample preparation, compaction and the biaxial servo (issue: scenes and
//! loading). Small assemblies keep these fast; the tolerances are the
//! protocols' own criteria, which the tests hold them to.

mod common;

use dem2d::contact::LinearCoulomb;
use dem2d::geom::{Real, Vec2};
use dem2d::protocol::*;
use dem2d::scene::{ContactModel, Scene};

#[test]
fn size_distribution_has_the_seeds_range_and_weighted_median() {
    let dist = SizeDistribution::default();
    let c = dist.exponent();
    // The defining equation of the exponent.
    assert!(
        (0.45f64.powf(c) + 1.4f64.powf(c) - 2.0).abs() < 1e-12,
        "c = {c}"
    );
    assert!((dist.quantile(0.0) - 0.45).abs() < 1e-12);
    assert!((dist.quantile(1.0) - 1.40).abs() < 1e-12);
    let n = 4008;
    let mut d = vec![0.0; n];
    dist.fill(2.0, 7, &mut d).unwrap();
    assert!(d.iter().all(|x| (0.9..=2.8).contains(x)));
    let mut s = vec![0.0; n];
    let d50 = weighted_median(&d, &mut s).unwrap();
    // Stratified quantiles: the sample's weighted median is within one
    // quantile step of the exact one (the density is below 2 per D50 here,
    // so a step is under 1e-3 D50; 2e-3 leaves room).
    assert!((d50 / 2.0 - 1.0).abs() < 2e-3, "D50 = {d50}");
    // Seeded: the same seed gives the same sample, another seed another order.
    let mut d2 = vec![0.0; n];
    dist.fill(2.0, 7, &mut d2).unwrap();
    assert_eq!(d, d2);
    dist.fill(2.0, 8, &mut d2).unwrap();
    assert_ne!(d, d2);
    assert_eq!(
        SizeDistribution {
            d_min: 1.2,
            d_max: 1.4
        }
        .validate(),
        Err(dem2d::Status::InvalidArgument)
    );
}

#[test]
fn placement_never_overlaps_in_the_periodic_cell() {
    let n = 300;
    let mut d = vec![0.0; n];
    SizeDistribution::default().fill(1.0, 3, &mut d).unwrap();
    let limit = grid_fraction_limit(&d);
    assert!(loose_square(&d, 1.01 * limit).is_err());
    let (side, m) = loose_square(&d, limit).unwrap();
    let mut slots = vec![0u32; m * m];
    let mut x = vec![Vec2::zeros(); n];
    place_on_grid(&d, side, m, 11, &mut slots, &mut x).unwrap();
    for i in 0..n {
        assert!(x[i].x >= 0.0 && x[i].x < side && x[i].y >= 0.0 && x[i].y < side);
        for j in 0..i {
            let mut b = x[j] - x[i];
            b.x -= side * (b.x / side).round();
            b.y -= side * (b.y / side).round();
            assert!(b.norm() >= 0.5 * (d[i] + d[j]), "disks {i} and {j} overlap");
        }
    }
}

fn sample(n: usize, mu: Real) -> Scene<'static> {
    common::protocol_sample(n, mu, (5, 6))
}

fn compacted(n: usize, p0: Real) -> (Scene<'static>, Real, CompactionReport) {
    common::compacted_sample(n, p0, 0.0, (5, 6))
}

#[test]
fn compaction_reaches_the_target_pressure_in_equilibrium() {
    let p0 = 10.0;
    let (sc, _, r) = compacted(200, p0);
    assert!(r.converged, "{r:?}");
    // The criterion: |p - p0| <= 0.5 % p0 and unbalanced ratio <= 1e-3.
    assert!((pressure(&sc) - p0).abs() <= 5e-3 * p0, "{r:?}");
    assert!(r.unbalanced_ratio <= 1e-3);
    // A jammed frictionless packing: isostatic or above (z >= 4 minus
    // rattlers' share), and dense.
    assert!(r.coordination > 3.0, "{r:?}");
    assert!(r.void_ratio < 0.25, "{r:?}");
    assert_eq!(sc.cell().l, dem2d::geom::Mat2::zeros());
}

#[test]
fn biaxial_servo_holds_the_lateral_stress_and_the_strain_follows_its_program() {
    let (mut sc, dt, _) = compacted(200, 10.0);
    let mut p = *sc.params();
    p.model = ContactModel::LinearCoulomb(LinearCoulomb {
        kn: 1e5,
        kt: 1e5,
        mu: 0.5,
        damping_ratio: 0.1,
    });
    sc.set_params(p).unwrap();
    let eq = Equilibrium::default();
    hold_pressure(&mut sc, 10.0, &Servo::default(), &eq, dt, |_| {}).unwrap();
    let program = Biaxial {
        increment: 5e-5,
        ..Biaxial::default()
    };
    let mut run = BiaxialRun::start(&sc, program).unwrap();
    let h0 = sc.cell().h;
    let mut last_dev = 0.0;
    for k in 1..=20u64 {
        let rec = run.increment(&mut sc, dt).unwrap();
        // The programmed strain, to round-off of the per-step products.
        let want = k as Real * 5e-5;
        assert!(
            (rec.strain_vertical - want).abs() <= 1e-12,
            "increment {k}: {} vs {want}",
            rec.strain_vertical
        );
        let h = sc.cell().h;
        assert!((h[(1, 1)] - h0[(1, 1)] * (1.0 - want)).abs() <= 1e-12 * h0[(1, 1)]);
        assert_eq!(h[(0, 1)], 0.0);
        // The servo band: 1 % of p0 at every increment end (the criterion
        // asks for 0.5 % when the increment converges).
        assert!(rec.lateral_error <= 0.01, "increment {k}: {rec:?}");
        if rec.converged {
            assert!(rec.lateral_error <= 5e-3);
        }
        let s = rec.stress;
        last_dev = (s[(0, 0)] - s[(1, 1)]) / run.p0;
    }
    // Vertical compression at constant lateral stress raises the deviator.
    assert!(last_dev > 0.05, "deviator {last_dev}");
    assert_eq!(sc.cell().l, dem2d::geom::Mat2::zeros());
}

#[test]
fn servo_rate_is_proportional_and_capped() {
    let s = Servo {
        gain: 0.5,
        max_strain_per_step: 1e-4,
    };
    // sigma more compressive than the target: expand.
    let r = s.rate(-12.0, -10.0, 1e5, 0.1);
    assert!((r - 0.5 * 2.0 / 1e5 / 0.1).abs() < 1e-15);
    assert_eq!(s.rate(-1e9, -10.0, 1e5, 0.1), 1e-4 / 0.1);
    // No contacts: the cap, towards the target.
    assert_eq!(s.rate(0.0, -10.0, 0.0, 0.1), -1e-4 / 0.1);
    assert_eq!(s.rate(-10.0, -10.0, 1e5, 0.1), 0.0);
    assert!(Servo { gain: 1.5, ..s }.validate().is_err());
}

#[test]
fn compaction_to_a_void_ratio_stops_exactly_at_it() {
    let mut sc = sample(200, 0.0);
    let dt = sc.default_time_step();
    let e0 = 0.17;
    let c = Compaction {
        target: CompactionTarget::VoidRatio(e0),
        max_rate: 0.2,
        approach_rate: 3e-3,
        taper: Compaction::TAPER,
        servo: Servo::default(),
        equilibrium: Equilibrium {
            unbalanced_ratio: 0.05,
            stress_tolerance: 1.0,
            ..Equilibrium::default()
        },
        max_steps: 400_000,
    };
    let r = compact(&mut sc, &c, dt, |_| {}).unwrap();
    assert!(r.converged, "{r:?}");
    // The last compaction step lands on the target (to round-off of the
    // cell product), and the cell stays there while the packing settles.
    assert!((r.void_ratio - e0).abs() <= 1e-12 * e0, "{r:?}");
    assert!(
        r.pressure > 0.0,
        "denser than jamming: the packing carries load"
    );
    assert_eq!(sc.cell().l, dem2d::geom::Mat2::zeros());
}
