//! The stateless C kernels (drift, contact forces, kick, stress, critical
//! step), called through their `extern "C"` symbols, reproduce a scene's
//! step bit for bit when fed the scene's own state and pair list; and bad
//! input is refused with nothing written.

mod common;

use common::{cs, ms};
use dem2d::cell::Cell;
use dem2d::contact::LinearCoulomb;
use dem2d::ffi::*;
use dem2d::geom::{Mat2, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use dem2d::Status;

fn flat(v: &[Vec2]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y]).collect()
}

const KN: f64 = 1.0e4;

fn law() -> dem2d_contact_law {
    dem2d_contact_law {
        kind: DEM2D_LAW_LINEAR_COULOMB,
        kn: KN,
        kt: 0.8 * KN,
        mu: 0.4,
        damping_ratio: 0.0,
    }
}

/// A sheared periodic packing of 36 disks with random velocities and spins.
fn packing() -> Scene<'static> {
    let mut p = StepParams::new(ContactModel::LinearCoulomb(LinearCoulomb {
        kn: KN,
        kt: 0.8 * KN,
        mu: 0.4,
        damping_ratio: 0.0,
    }));
    p.skin = 0.4;
    p.gravity = Vec2::new(0.0, -0.05);
    let (nx, ny) = (6, 6);
    let mut sc = Scene::new(
        Capacities::for_particles(nx * ny),
        p,
        Cell::periodic_rect(nx as f64 * 1.9, ny as f64 * 1.9),
    )
    .unwrap();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for j in 0..ny {
        for i in 0..nx {
            let r = 0.95 + 0.05 * rnd();
            let x = Vec2::new(1.9 * i as f64 + 0.95, 1.9 * j as f64 + 0.95);
            sc.add_disk(&Disk {
                v: Vec2::new(0.3 * rnd(), 0.3 * rnd()),
                omega: 0.2 * rnd(),
                ..Disk::at_rest(x, r, 1.0)
            })
            .unwrap();
        }
    }
    sc.set_velocity_gradient(Mat2::new(0.0, 0.02, 0.0, 0.0))
        .unwrap();
    sc
}

#[test]
fn drift_forces_kick_reproduce_the_scene_step_bit_for_bit() {
    let mut sc = packing();
    let dt = 0.05 * sc.critical_time_step();
    sc.step(dt).unwrap();
    let mut compared = 0;
    let mut touching = 0;
    for _ in 0..40 {
        // The scene's committed state, in its internal order.
        let n = sc.len();
        let mut x = flat(sc.positions());
        let mut v = flat(sc.velocities());
        let mut th = sc.angles().to_vec();
        let mut w = sc.spins().to_vec();
        let mut f = flat(sc.forces());
        let mut t = sc.torques().to_vec();
        let r = sc.radii().to_vec();
        let im = sc.inverse_masses().to_vec();
        let ii = sc.inverse_inertias().to_vec();
        let (pairs, shifts) = sc.pairs();
        let pr: Vec<u32> = pairs.iter().flat_map(|p| *p).collect();
        let sh: Vec<i32> = shifts.iter().flat_map(|s| *s).collect();
        let mut hist = sc.pair_histories().to_vec();
        let cell = *sc.cell();
        let h_new = (Mat2::identity() + cell.l * dt) * cell.h;

        let st = sc.step(dt).unwrap();
        if st.rebuilt {
            continue; // particles were re-ordered: another pair list
        }
        let ip = dem2d_integrate_params {
            integrator: 0,
            dt,
            gravity: [0.0, -0.05],
            l: [
                cell.l[(0, 0)],
                cell.l[(0, 1)],
                cell.l[(1, 0)],
                cell.l[(1, 1)],
            ],
            origin: [cell.origin.x, cell.origin.y],
            local_damping: 0.0,
            viscous_damping: 0.0,
        };
        let mut pf = vec![0.0; pr.len()];
        // SAFETY: live vectors of the documented lengths.
        unsafe {
            let s = dem2d_integrate_drift(
                &ip,
                ms(&mut x),
                ms(&mut v),
                ms(&mut th),
                ms(&mut w),
                cs(&f),
                cs(&t),
                cs(&im),
                cs(&ii),
            );
            assert_eq!(s, Status::Ok);
            f.fill(0.0);
            t.fill(0.0);
            let frame = dem2d_frame {
                h: [h_new[(0, 0)], h_new[(0, 1)], h_new[(1, 0)], h_new[(1, 1)]],
                l: ip.l,
                dt,
                max_overlap_fraction: 0.5,
            };
            let bodies = dem2d_bodies {
                x: cs(&x),
                v: cs(&v),
                omega: cs(&w),
                radius: cs(&r),
                inv_mass: cs(&im),
            };
            let pl = dem2d_pair_list {
                pairs: dem2d_slice_u32 {
                    data: pr.as_ptr(),
                    len: pr.len(),
                },
                shifts: dem2d_slice_i32 {
                    data: sh.as_ptr(),
                    len: sh.len(),
                },
            };
            let mut fs = dem2d_force_stats::default();
            let s = dem2d_contact_forces(
                &law(),
                &frame,
                &bodies,
                &pl,
                ms(&mut hist),
                ms(&mut pf),
                ms(&mut f),
                ms(&mut t),
                &mut fs,
            );
            assert_eq!(s, Status::Ok);
            assert_eq!(fs.contacts, st.contacts);
            touching = touching.max(fs.contacts);
            let s = dem2d_integrate_kick(
                &ip,
                ms(&mut v),
                ms(&mut w),
                ms(&mut f),
                ms(&mut t),
                cs(&im),
                cs(&ii),
            );
            assert_eq!(s, Status::Ok);

            // The stress of the C kernel from the kernel's pair forces.
            let mut sigma = [0.0; 4];
            let s = dem2d_contact_stress(
                cs(&x),
                &pl,
                cs(&pf),
                frame.h.as_ptr(),
                h_new.determinant() * 1.0,
                cs(&v),
                cs(&im),
                sigma.as_mut_ptr(),
            );
            assert_eq!(s, Status::Ok);
            let m = sc.stress(true);
            let want = [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]];
            assert_eq!(sigma.map(f64::to_bits), want.map(f64::to_bits));
        }
        let bits = |a: &[f64]| a.iter().map(|q| q.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x), bits(&flat(sc.positions())), "positions");
        assert_eq!(bits(&v), bits(&flat(sc.velocities())), "velocities");
        assert_eq!(bits(&w), bits(sc.spins()), "spins");
        assert_eq!(bits(&th), bits(sc.angles()), "angles");
        assert_eq!(bits(&f), bits(&flat(sc.forces())), "forces");
        assert_eq!(bits(&t), bits(sc.torques()), "torques");
        assert_eq!(bits(&hist), bits(sc.pair_histories()), "histories");
        let spf: Vec<f64> = sc.pair_forces().iter().flat_map(|p| *p).collect();
        assert_eq!(bits(&pf), bits(&spf), "pair forces");
        assert_eq!(n, sc.len());
        compared += 1;
    }
    assert!(compared >= 30, "only {compared} steps without a rebuild");
    assert!(
        touching >= 10,
        "only {touching} contacts: a weak comparison"
    );

    // The critical step through C is the scene's.
    let im = sc.inverse_masses().to_vec();
    let mut dt_c = 0.0;
    // SAFETY: live values.
    let s = unsafe { dem2d_critical_time_step(&law(), cs(&im), &mut dt_c) };
    assert_eq!(s, Status::Ok);
    assert_eq!(dt_c.to_bits(), sc.critical_time_step().to_bits());
}

/// Every refusal leaves every output exactly as it was.
#[test]
fn bad_input_to_the_force_kernel_writes_nothing() {
    let x = [0.0, 0.0, 1.9, 0.0, 0.0, 1.9];
    let v = [0.1, 0.0, -0.1, 0.0, 0.0, 0.0];
    let w = [0.0; 3];
    let r = [1.0; 3];
    let im = [1.0; 3];
    let frame = dem2d_frame {
        h: [10.0, 0.0, 0.0, 10.0],
        l: [0.0; 4],
        dt: 1e-3,
        max_overlap_fraction: 0.5,
    };
    let run = |x: &[f64],
               r: &[f64],
               pr: &[u32],
               law: dem2d_contact_law,
               frame: dem2d_frame,
               hist_len: usize,
               f_len: usize|
     -> (Status, Vec<f64>) {
        let mut hist = vec![7.0; hist_len];
        let mut pf = vec![7.0; pr.len()];
        let mut f = vec![7.0; f_len];
        let mut t = vec![7.0; 3];
        let bodies = dem2d_bodies {
            x: cs(x),
            v: cs(&v),
            omega: cs(&w),
            radius: cs(r),
            inv_mass: cs(&im),
        };
        let pl = dem2d_pair_list {
            pairs: dem2d_slice_u32 {
                data: pr.as_ptr(),
                len: pr.len(),
            },
            shifts: dem2d_slice_i32 {
                data: core::ptr::null(),
                len: 0,
            },
        };
        // SAFETY: live arrays of the stated lengths.
        let s = unsafe {
            dem2d_contact_forces(
                &law,
                &frame,
                &bodies,
                &pl,
                ms(&mut hist),
                ms(&mut pf),
                ms(&mut f),
                ms(&mut t),
                core::ptr::null_mut(),
            )
        };
        let all: Vec<f64> = hist.into_iter().chain(pf).chain(f).chain(t).collect();
        (s, all)
    };
    let good = [0u32, 1, 0, 2];
    let (s, _) = run(&x, &r, &good, law(), frame, 2, 6);
    assert_eq!(s, Status::Ok);
    let untouched = |s: Status, out: Vec<f64>, want: Status| {
        assert_eq!(s, want);
        assert!(out.iter().all(|q| *q == 7.0), "{want:?} wrote output");
    };
    let (s, o) = run(&x, &r, &[0, 3, 0, 2], law(), frame, 2, 6);
    untouched(s, o, Status::IndexOutOfRange);
    let (s, o) = run(&x, &r, &[0, 0, 0, 2], law(), frame, 2, 6);
    untouched(s, o, Status::SelfContact);
    let (s, o) = run(&x, &r, &good, law(), frame, 1, 6);
    untouched(s, o, Status::LengthMismatch);
    let (s, o) = run(&x, &r, &good, law(), frame, 2, 5);
    untouched(s, o, Status::LengthMismatch);
    let mut xn = x;
    xn[3] = f64::NAN;
    let (s, o) = run(&xn, &r, &good, law(), frame, 2, 6);
    untouched(s, o, Status::NonFiniteInput);
    let (s, o) = run(&x, &[1.0, 0.0, 1.0], &good, law(), frame, 2, 6);
    untouched(s, o, Status::NonPositiveValue);
    // Bad laws and frames, each with its code. Disks 0 and 1 overlap by 0.1
    // of a radius: a limit of 0.05 refuses.
    let cases = [
        (
            dem2d_contact_law { kind: 9, ..law() },
            frame,
            Status::InvalidArgument,
        ),
        (
            dem2d_contact_law {
                kn: f64::INFINITY,
                ..law()
            },
            frame,
            Status::NonFiniteInput,
        ),
        (
            law(),
            dem2d_frame { dt: -1.0, ..frame },
            Status::InvalidArgument,
        ),
        (
            law(),
            dem2d_frame {
                max_overlap_fraction: 0.05,
                ..frame
            },
            Status::OverlapTooLarge,
        ),
    ];
    for (l, f, want) in cases {
        let (s, o) = run(&x, &r, &good, l, f, 2, 6);
        untouched(s, o, want);
    }
}
