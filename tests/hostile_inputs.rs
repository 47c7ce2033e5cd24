//! Inputs at the edges of their types, through the C ABI and the Rust
//! API: sizes that overflow or cannot be allocated, values whose results
//! are not finite, refused steps. Every call must return a status (never
//! abort), write nothing on an error and leave the state as it was.

mod common;

use common::{cs, ms};
use dem2d::cell::Cell;
use dem2d::ffi::*;
use dem2d::geom::{Mat2, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use dem2d::Status;

fn config(max_particles: usize) -> dem2d_scene_config {
    let mut c = core::mem::MaybeUninit::<dem2d_scene_config>::uninit();
    // SAFETY: a valid out-pointer.
    assert_eq!(
        unsafe { dem2d_scene_config_default(c.as_mut_ptr()) },
        Status::Ok
    );
    // SAFETY: initialised just above.
    let mut c = unsafe { c.assume_init() };
    c.max_particles = max_particles;
    c
}

/// A scene too large for any memory is refused with `OUT_OF_MEMORY`, and
/// one whose size overflows with `CAPACITY_EXCEEDED`: neither aborts, and
/// `*scene` is not written.
#[test]
fn huge_scenes_are_refused_not_aborted() {
    let c = config(u32::MAX as usize / 2);
    let mut bytes = 0usize;
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { dem2d_scene_size_bytes(&c, &mut bytes) },
        Status::Ok
    );
    assert!(bytes > 1 << 40, "{bytes}");
    let sentinel = 0x10 as *mut dem2d_scene;
    let mut h = sentinel;
    // SAFETY: valid pointers.
    assert_eq!(unsafe { dem2d_scene_new(&c, &mut h) }, Status::OutOfMemory);
    assert_eq!(h, sentinel);
    for n in [
        u32::MAX as usize / 2 + 1,
        usize::MAX / 1024,
        usize::MAX / 6,
        usize::MAX,
    ] {
        let c = config(n);
        let mut bytes = 7usize;
        // SAFETY: valid pointers.
        unsafe {
            assert_eq!(
                dem2d_scene_size_bytes(&c, &mut bytes),
                Status::CapacityExceeded,
                "{n}"
            );
            assert_eq!(bytes, 7);
            assert_eq!(dem2d_scene_new(&c, &mut h), Status::CapacityExceeded);
            assert_eq!(h, sentinel);
        }
    }
    // A pair capacity whose history size overflows.
    let mut c = config(16);
    c.max_pairs = usize::MAX / 4;
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { dem2d_scene_size_bytes(&c, &mut bytes) },
        Status::CapacityExceeded
    );
    let model = ContactModel::Frictionless(dem2d::contact::Frictionless {
        kn: 1.0,
        damping_ratio: 0.0,
    });
    let caps = Capacities::for_particles(usize::MAX);
    assert_eq!(
        Scene::new(caps, StepParams::new(model), Cell::periodic_rect(1.0, 1.0)).err(),
        Some(Status::CapacityExceeded)
    );
}

#[test]
fn the_cell_bound_does_not_overflow() {
    for n in [0usize, 1, 2, 3, 4, 5, 6, 1000, 1001, 1002] {
        let mut c = 0usize;
        // SAFETY: a valid out-pointer.
        assert_eq!(unsafe { dem2d_voidcell_max_cells(n, &mut c) }, Status::Ok);
        assert_eq!(c, 2 * n / 3 + 1, "{n}");
    }
    for n in [1usize << 63, usize::MAX, usize::MAX - 1] {
        let mut c = 0usize;
        // SAFETY: a valid out-pointer.
        assert_eq!(unsafe { dem2d_voidcell_max_cells(n, &mut c) }, Status::Ok);
        assert_eq!(c as u128, 2 * n as u128 / 3 + 1, "{n}");
    }
}

/// `dem2d_version` writes nothing when any pointer is NULL.
#[test]
fn version_writes_nothing_on_a_null_pointer() {
    let (mut a, mut b, mut c) = (77u32, 77u32, 77u32);
    // SAFETY: valid or NULL pointers.
    unsafe {
        assert_eq!(
            dem2d_version(&mut a, core::ptr::null_mut(), &mut c),
            Status::NullPointer
        );
        assert_eq!((a, c), (77, 77));
        assert_eq!(
            dem2d_version(&mut a, &mut b, core::ptr::null_mut()),
            Status::NullPointer
        );
        assert_eq!((a, b), (77, 77));
        assert_eq!(dem2d_version(&mut a, &mut b, &mut c), Status::Ok);
    }
    assert_eq!((a, b, c), dem2d::VERSION);
}

fn cu(v: &[u32]) -> dem2d_slice_u32 {
    dem2d_slice_u32 {
        data: v.as_ptr(),
        len: v.len(),
    }
}

fn ci(v: &[i32]) -> dem2d_slice_i32 {
    dem2d_slice_i32 {
        data: if v.is_empty() {
            core::ptr::null()
        } else {
            v.as_ptr()
        },
        len: v.len(),
    }
}

fn coulomb(kn: f64) -> dem2d_contact_law {
    dem2d_contact_law {
        kind: DEM2D_LAW_LINEAR_COULOMB,
        kn,
        kt: 0.8 * kn,
        mu: 0.4,
        damping_ratio: 0.3,
    }
}

/// Two overlapping disks through `dem2d_contact_forces` with velocities
/// `v`, stiffness `kn` and inverse masses `im`: the status, and whether
/// the outputs (history, pair force, force, torque, stats) are unchanged.
fn two_disk_forces(v: f64, kn: f64, im: f64) -> (Status, bool, Vec<f64>) {
    let law = coulomb(kn);
    let frame = dem2d_frame {
        h: [10.0, 0.0, 0.0, 10.0],
        l: [0.0; 4],
        dt: 1.0e-3,
        max_overlap_fraction: 0.5,
    };
    let x = [1.0, 1.0, 1.9, 1.0];
    let vel = [v, -v, -v, v];
    let w = [0.5 * v, -0.5 * v];
    let r = [0.5, 0.5];
    let imass = [im, im];
    let bodies = dem2d_bodies {
        x: cs(&x),
        v: cs(&vel),
        omega: cs(&w),
        radius: cs(&r),
        inv_mass: cs(&imass),
    };
    let pr = [0u32, 1];
    let pl = dem2d_pair_list {
        pairs: cu(&pr),
        shifts: ci(&[]),
    };
    let mut hist = [0.25];
    let mut pf = [7.0, 7.0];
    let mut f = [1.0, 2.0, 3.0, 4.0];
    let mut t = [5.0, 6.0];
    let before = (hist, pf, f, t);
    let mut st = dem2d_force_stats {
        contacts: 99,
        force_sum: 9.0,
        max_overlap_ratio: 9.0,
    };
    // SAFETY: live arrays of the documented lengths.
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
            &mut st,
        )
    };
    let same = (hist, pf, f, t) == before && st.contacts == 99;
    let all: Vec<f64> = hist
        .iter()
        .chain(&pf)
        .chain(&f)
        .chain(&t)
        .copied()
        .collect();
    (s, same, all)
}

/// Velocities of 1e308 give infinite dashpot forces: refused with
/// `NON_FINITE_STATE` and nothing written, on both sides of the cheap
/// bound (a stiff law with light disks takes the two-pass path too).
#[test]
fn contact_forces_refuse_non_finite_results_and_write_nothing() {
    for (v, kn, im) in [
        (1.0e308, 1.0e4, 1.0),
        (-1.0e308, 1.0e4, 1.0),
        (1.0e200, 1.0e200, 1.0e-200),
    ] {
        let (s, same, _) = two_disk_forces(v, kn, im);
        assert_eq!(s, Status::NonFiniteState, "{v} {kn} {im}");
        assert!(same, "{v} {kn} {im}: an output was written");
    }
    // Beyond the cheap bound but finite: evaluated, and finite.
    for (v, kn, im) in [(1.0e40, 1.0e4, 1.0), (1.0, 1.0e40, 1.0e-35)] {
        let (s, same, all) = two_disk_forces(v, kn, im);
        assert_eq!(s, Status::Ok, "{v} {kn} {im}");
        assert!(!same);
        assert!(all.iter().all(|x| x.is_finite()), "{all:?}");
    }
    let (s, _, all) = two_disk_forces(0.1, 1.0e4, 1.0);
    assert_eq!(s, Status::Ok);
    assert!(all.iter().all(|x| x.is_finite()));
}

#[test]
fn contact_stress_refuses_a_non_finite_stress() {
    let x = [0.0, 0.0, 9.0, 0.0];
    let pr = [0u32, 1];
    let pl = dem2d_pair_list {
        pairs: cu(&pr),
        shifts: ci(&[]),
    };
    for (pf, v, im) in [
        ([1.0e308, 0.0], vec![], vec![]),
        ([1.0, 1.0e308], vec![], vec![]),
        ([1.0, 0.0], vec![1.0e200, 0.0, 0.0, 0.0], vec![1.0, 1.0]),
    ] {
        let mut sigma = [3.0; 4];
        // SAFETY: live arrays of the documented lengths.
        let s = unsafe {
            dem2d_contact_stress(
                cs(&x),
                &pl,
                cs(&pf),
                core::ptr::null(),
                1.0,
                cs(&v),
                cs(&im),
                sigma.as_mut_ptr(),
            )
        };
        assert_eq!(s, Status::NonFiniteState, "{pf:?} {v:?}");
        assert_eq!(sigma, [3.0; 4]);
    }
}

#[test]
fn critical_time_step_refuses_an_infinite_or_zero_step() {
    for (kn, im) in [(1.0e-10, 1.0e-310), (1.0e300, 1.0e300)] {
        let law = coulomb(kn);
        let ims = [im, im];
        let mut dt = 5.0;
        // SAFETY: live array and out-pointer.
        let s = unsafe { dem2d_critical_time_step(&law, cs(&ims), &mut dt) };
        assert_eq!(s, Status::NonFiniteState, "{kn} {im}");
        assert_eq!(dt, 5.0);
    }
}

/// A scene of two disks, one of them moving at `v`, through the handle.
fn two_disk_scene(v: f64) -> *mut dem2d_scene {
    let mut c = config(4);
    c.cell = [10.0, 0.0, 0.0, 10.0];
    let mut h = core::ptr::null_mut();
    // SAFETY: valid pointers; the handle is released by the caller.
    unsafe {
        assert_eq!(dem2d_scene_new(&c, &mut h), Status::Ok);
        assert_eq!(
            dem2d_scene_add_disk(h, 2.0, 2.0, 0.5, 1.0, core::ptr::null_mut()),
            Status::Ok
        );
        assert_eq!(
            dem2d_scene_add_disk(h, 6.0, 6.0, 0.5, 1.0, core::ptr::null_mut()),
            Status::Ok
        );
        assert_eq!(dem2d_scene_set_motion(h, 1, v, 0.0, 0.0), Status::Ok);
    }
    h
}

#[test]
fn scene_stress_refuses_a_non_finite_stress() {
    let h = two_disk_scene(1.0e200);
    let mut sigma = [3.0; 4];
    // SAFETY: a live handle and 4 doubles.
    unsafe {
        assert_eq!(
            dem2d_scene_stress(h, 1, sigma.as_mut_ptr()),
            Status::NonFiniteState
        );
        assert_eq!(sigma, [3.0; 4]);
        assert_eq!(dem2d_scene_stress(h, 0, sigma.as_mut_ptr()), Status::Ok);
        assert_eq!(sigma, [0.0; 4]);
        assert_eq!(dem2d_scene_free(h), Status::Ok);
    }
}

/// A 4 x 4 periodic square lattice with motion `u`: the analysis status
/// and whether the tables, the count and the summary are untouched.
fn lattice_analysis(u: f64) -> (Status, bool) {
    let n = 4usize;
    let mut x = Vec::new();
    let (mut pr, mut sh, mut fo) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..n {
            x.extend([i as f64, j as f64]);
            let a = (j * n + i) as u32;
            pr.extend([a, (j * n + (i + 1) % n) as u32]);
            sh.extend([(i + 1 == n) as i32, 0]);
            pr.extend([a, (((j + 1) % n) * n + i) as u32]);
            sh.extend([0, (j + 1 == n) as i32]);
            fo.extend([1.0, 1.0]);
        }
    }
    let r = vec![0.5; n * n];
    let motion: Vec<f64> = (0..2 * n * n)
        .map(|k| if k % 3 == 0 { u } else { -u })
        .collect();
    let spins = vec![0.0; n * n];
    let inp = dem2d_voidcell_input {
        positions: cs(&x),
        radii: cs(&r),
        pairs: cu(&pr),
        shifts: ci(&sh),
        normal_forces: cs(&fo),
        periodic: 1,
        h: [4.0, 0.0, 0.0, 4.0],
        cell_gradient: [1.0e-3, 0.0, 0.0, -1.0e-3],
        motion: cs(&motion),
        spins: cs(&spins),
    };
    let mut bytes = 0;
    // SAFETY: a valid out-pointer.
    unsafe { dem2d_voidcell_workspace_size(n * n, pr.len() / 2, &mut bytes) };
    let mut ws = vec![0u64; bytes / 8 + 1];
    let m = 64;
    let mut area = vec![-1.0; m];
    let mut cen = vec![-1.0; 2 * m];
    let mut grad = vec![-1.0; 4 * m];
    let mut dn = vec![-1.0; m];
    let mut sp = vec![-1.0; m];
    let mut slip = vec![-1.0; m];
    let mut val = vec![7u32; m];
    let cells = dem2d_voidcell_cells {
        area: ms(&mut area),
        valence: dem2d_slice_mut_u32 {
            data: val.as_mut_ptr(),
            len: m,
        },
        centroid: ms(&mut cen),
        gradient: ms(&mut grad),
        d_norm: ms(&mut dn),
        material_spin: ms(&mut sp),
        slip: ms(&mut slip),
    };
    let mut count = 12345usize;
    let mut sum = core::mem::MaybeUninit::<dem2d_voidcell_summary>::zeroed();
    // SAFETY: live arrays of the documented lengths.
    let s = unsafe {
        dem2d_voidcell_analyse(
            &inp,
            core::ptr::null(),
            ws.as_mut_ptr() as *mut core::ffi::c_void,
            ws.len() * 8,
            &cells,
            &mut count,
            sum.as_mut_ptr(),
        )
    };
    // SAFETY: zero bytes are a valid summary.
    let sum = unsafe { sum.assume_init() };
    let untouched = count == 12345
        && sum.cells == 0
        && val.iter().all(|v| *v == 7)
        && [&area, &cen, &grad, &dn, &sp, &slip]
            .iter()
            .all(|t| t.iter().all(|v| *v == -1.0));
    (s, untouched)
}

#[test]
fn voidcell_analysis_refuses_non_finite_results_and_writes_nothing() {
    let (s, untouched) = lattice_analysis(1.0e308);
    assert_eq!(s, Status::NonFiniteState);
    assert!(untouched);
    let (s, untouched) = lattice_analysis(0.01);
    assert_eq!(s, Status::Ok);
    assert!(!untouched);
}

/// Every per-particle array of a scene in id order, as bits.
fn by_id(sc: &Scene) -> Vec<Vec<u64>> {
    let n = sc.len();
    let mut out = vec![vec![0u64; n]; 9];
    for (k, &id) in sc.ids().iter().enumerate() {
        let i = id as usize;
        let (x, v) = (sc.positions()[k], sc.velocities()[k]);
        let row = [
            x.x,
            x.y,
            v.x,
            v.y,
            sc.angles()[k],
            sc.spins()[k],
            sc.radii()[k],
            sc.inverse_masses()[k],
            sc.inverse_inertias()[k],
        ];
        for (a, r) in out.iter_mut().zip(row) {
            a[i] = r.to_bits();
        }
    }
    out
}

/// Every array of a scene in its current order, with the cell, time and
/// step count, as bits.
fn everything(sc: &Scene) -> Vec<Vec<u64>> {
    let b = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    let b2 = |v: &[Vec2]| {
        v.iter()
            .flat_map(|x| [x.x.to_bits(), x.y.to_bits()])
            .collect()
    };
    let (pairs, shifts) = sc.pairs();
    let c = sc.cell();
    vec![
        b2(sc.positions()),
        b2(sc.velocities()),
        b(sc.angles()),
        b(sc.spins()),
        b2(sc.forces()),
        b(sc.torques()),
        b(sc.radii()),
        b(sc.inverse_masses()),
        b(sc.inverse_inertias()),
        sc.ids().iter().map(|i| *i as u64).collect(),
        pairs
            .iter()
            .flat_map(|p| [p[0] as u64, p[1] as u64])
            .collect(),
        shifts
            .iter()
            .flat_map(|p| [p[0] as u64, p[1] as u64])
            .collect(),
        sc.pair_forces()
            .iter()
            .flat_map(|f| [f[0].to_bits(), f[1].to_bits()])
            .collect(),
        b(sc.pair_histories()),
        b(c.h.as_slice()),
        b(c.l.as_slice()),
        b(&[c.origin.x, c.origin.y, sc.time()]),
        vec![sc.steps()],
    ]
}

/// A periodic 10 x 10 cell (origin `(1, -2)`) with touching disks, some
/// added outside the cell and some with velocities of -0.0.
fn refusable(max_pairs: usize, skin: f64) -> Scene<'static> {
    refusable_in(max_pairs, skin, true)
}

/// [`refusable`], in an open box of the same place and size when not
/// `periodic`.
fn refusable_in(max_pairs: usize, skin: f64, periodic: bool) -> Scene<'static> {
    let mut p = StepParams::new(ContactModel::LinearCoulomb(dem2d::contact::LinearCoulomb {
        kn: 1.0e4,
        kt: 1.0e4,
        mu: 0.5,
        damping_ratio: 0.1,
    }));
    p.skin = skin;
    let mut caps = Capacities::for_particles(16);
    caps.pairs = max_pairs;
    let mut cell = Cell::periodic_rect(10.0, 10.0);
    cell.origin = Vec2::new(1.0, -2.0);
    cell.periodic = periodic;
    let mut sc = Scene::new(caps, p, cell).unwrap();
    for k in 0..12 {
        let x = Vec2::new(
            1.3 + 0.95 * (k % 4) as f64 - 10.0 * (k % 3) as f64,
            -1.5 + 0.95 * (k / 4) as f64 + 20.0 * (k % 2) as f64,
        );
        sc.add_disk(&Disk {
            v: Vec2::new(-0.0, if k % 2 == 0 { -0.0 } else { 0.01 }),
            omega: -0.0,
            ..Disk::at_rest(x, 0.5, 1.0)
        })
        .unwrap();
    }
    sc
}

type Refusal = (&'static str, fn(&mut Scene<'static>) -> Status);

/// Each kind of refused step leaves the scene as it was, bit for bit. The
/// first step after a change first evaluates the forces of the current
/// state, which stays committed: then the motion of every particle (by
/// id) is as it was, including wrapped positions and the signs of zeros;
/// a refused step with the forces already evaluated changes no array at
/// all, in any order.
#[test]
fn refused_steps_change_nothing() {
    // A position outside the periodic cell is wrapped when it is added.
    let sc = refusable(200, 0.2);
    let c = *sc.cell();
    let h_inv = dem2d::geom::inverse(&c.h).unwrap();
    for x in sc.positions() {
        let s = h_inv * (x - c.origin);
        assert!(
            (0.0..1.0).contains(&s.x) && (0.0..1.0).contains(&s.y),
            "{x}"
        );
    }
    let kinds: [Refusal; 5] = [
        ("step too large", |sc| sc.step(1.0e3).unwrap_err()),
        ("non-finite dt", |sc| sc.step(f64::NAN).unwrap_err()),
        ("negative dt", |sc| sc.step(-1.0).unwrap_err()),
        ("degenerate cell", |sc| {
            sc.set_velocity_gradient(Mat2::new(-1.0, 0.0, 0.0, 0.0))
                .unwrap();
            let e = sc.step(2.0).unwrap_err();
            sc.set_velocity_gradient(Mat2::zeros()).unwrap();
            e
        }),
        ("run", |sc| sc.run(1.0e3, 5).unwrap_err().status),
    ];
    for (name, refuse) in kinds {
        // First step after a change: the motion is kept by id.
        let mut sc = refusable(200, 0.2);
        let before = by_id(&sc);
        let e = refuse(&mut sc);
        assert_ne!(e, Status::Ok);
        assert_eq!(by_id(&sc), before, "{name}: {e:?}");
        // With the forces evaluated: every array, in its order.
        let mut sc = refusable(200, 0.2);
        sc.compute_forces().unwrap();
        let before = everything(&sc);
        let e = refuse(&mut sc);
        assert_eq!(everything(&sc), before, "{name}: {e:?}");
        assert_eq!(sc.steps(), 0);
    }
    // A step to a non-finite state: a contact force beyond the largest
    // float (the evaluation the step begins with fails).
    let mut p = StepParams::new(ContactModel::Frictionless(dem2d::contact::Frictionless {
        kn: 1.7e308,
        damping_ratio: 0.0,
    }));
    p.skin = 1.0;
    let mut sc = Scene::new(
        Capacities::for_particles(4),
        p,
        Cell::open_box(0.0, 0.0, 100.0, 100.0),
    )
    .unwrap();
    for x in [20.0, 38.0] {
        sc.add_disk(&Disk {
            v: Vec2::new(-0.0, -0.0),
            ..Disk::at_rest(Vec2::new(x, 50.0), 10.0, 1.0)
        })
        .unwrap();
    }
    let before = everything(&sc);
    assert_eq!(sc.step(1.0e-3), Err(Status::NonFiniteState));
    assert_eq!(everything(&sc), before);
    // A pair list beyond its capacity, at the evaluation itself.
    let mut sc = refusable(3, 0.2);
    let before = everything(&sc);
    assert_eq!(sc.step(1.0e-3), Err(Status::CapacityExceeded));
    assert_eq!(everything(&sc), before);
}

/// Positions more than 2^20 cells from the periodic cell are refused.
#[test]
fn positions_far_from_the_periodic_cell_are_refused() {
    let mut sc = refusable(200, 0.2);
    let n = sc.len();
    for y in [1.0e12, -1.0e12, 1.1e7] {
        assert_eq!(
            sc.add_disk(&Disk::at_rest(Vec2::new(2.0, y), 0.5, 1.0)),
            Err(Status::InvalidArgument),
            "{y}"
        );
    }
    assert_eq!(sc.len(), n);
    sc.add_disk(&Disk::at_rest(Vec2::new(2.0, 1.0e6), 0.5, 1.0))
        .unwrap();
}

/// Friction and tangential stiffness are checked even when `mu = 0`
/// chooses the frictionless law, and a disk whose mass underflows or
/// overflows is refused.
#[test]
fn out_of_range_laws_and_masses_are_refused() {
    for (mu, kt, want) in [
        (-1.0, 1.0e6, Status::InvalidArgument),
        (f64::NEG_INFINITY, 1.0e6, Status::NonFiniteInput),
        (0.0, f64::NAN, Status::NonFiniteInput),
        (0.0, f64::INFINITY, Status::NonFiniteInput),
        (0.0, -5.0, Status::InvalidArgument),
    ] {
        let mut c = config(4);
        c.mu = mu;
        c.kt = kt;
        let sentinel = 0x10 as *mut dem2d_scene;
        let mut h = sentinel;
        let mut bytes = 3usize;
        // SAFETY: valid pointers.
        unsafe {
            assert_eq!(dem2d_scene_new(&c, &mut h), want, "{mu} {kt}");
            assert_eq!(h, sentinel);
            assert_eq!(dem2d_scene_size_bytes(&c, &mut bytes), want);
            assert_eq!(bytes, 3);
        }
        let law = dem2d_contact_law {
            kind: DEM2D_LAW_FRICTIONLESS,
            kn: 1.0,
            kt,
            mu,
            damping_ratio: 0.0,
        };
        let mut len = 9usize;
        // SAFETY: valid pointers.
        assert_eq!(
            unsafe { dem2d_contact_law_history_len(&law, &mut len) },
            want
        );
        assert_eq!(len, 9);
    }
    let h = two_disk_scene(0.0);
    // SAFETY: a live handle.
    unsafe {
        for (r, rho) in [
            (1.0e-170, 1.0),
            (1.0e-100, 1.0e-120),
            (1.0e160, 1.0),
            (1.0, 1.0e308),
        ] {
            assert_eq!(
                dem2d_scene_add_disk(h, 1.0, 1.0, r, rho, core::ptr::null_mut()),
                Status::InvalidArgument,
                "{r} {rho}"
            );
        }
        let mut n = 0;
        assert_eq!(dem2d_scene_len(h, &mut n), Status::Ok);
        assert_eq!(n, 2);
        assert_eq!(dem2d_scene_free(h), Status::Ok);
    }
}

/// With skin 0 in an open box, a step that would move a disk further
/// than the box is wide is refused (it returned OK with y = -5e299).
#[test]
fn a_huge_step_in_an_open_box_is_refused() {
    let mut c = config(4);
    c.periodic = 0;
    c.cell = [10.0, 0.0, 0.0, 10.0];
    c.gravity = [0.0, -10.0];
    let mut h = core::ptr::null_mut();
    // SAFETY: valid pointers; the handle is released below.
    unsafe {
        assert_eq!(dem2d_scene_new(&c, &mut h), Status::Ok);
        for x in [2.0, 6.0] {
            let s = dem2d_scene_add_disk(h, x, 5.0, 0.5, 1.0, core::ptr::null_mut());
            assert_eq!(s, Status::Ok);
        }
        let mut xy = [0.0; 4];
        for dt in [1.0e150, 10.0] {
            let s = dem2d_scene_step(h, dt, core::ptr::null_mut());
            assert_eq!(s, Status::StepTooLarge, "{dt}");
        }
        assert_eq!(dem2d_scene_get_positions(h, xy.as_mut_ptr(), 4), Status::Ok);
        assert_eq!(xy, [2.0, 5.0, 6.0, 5.0]);
        assert_eq!(
            dem2d_scene_step(h, 1.0e-3, core::ptr::null_mut()),
            Status::Ok
        );
        assert_eq!(dem2d_scene_free(h), Status::Ok);
    }
}

/// An edit of checkpoint bytes, given the offsets of the ids and of the
/// first position.
type Edit = fn(&mut Vec<u8>, usize, usize);

/// A checkpoint crafted with a recomputed checksum is refused when a
/// particle id is out of range or repeated, or a position is NaN, and
/// the scene is left as it was.
#[test]
fn crafted_checkpoints_are_refused() {
    let mut sc = refusable(200, 0.2);
    sc.step(1.0e-3).unwrap();
    let n = sc.len();
    let mut good = vec![0u8; sc.checkpoint_size()];
    sc.write_checkpoint(&mut good).unwrap();
    // The ids, in the order the scene holds its particles.
    let ids: Vec<u8> = sc.ids().iter().flat_map(|i| i.to_ne_bytes()).collect();
    let at = good
        .windows(ids.len())
        .position(|w| w == ids.as_slice())
        .expect("the ids are in the checkpoint");
    let x_at = at - 8 * 14 * n;
    assert_eq!(&good[x_at..x_at + 8], &sc.positions()[0].x.to_ne_bytes());
    let seal = |b: &mut Vec<u8>| {
        let m = b.len() - 8;
        let sum = dem2d::scene::checkpoint_checksum(&b[..m]);
        b[m..].copy_from_slice(&sum.to_ne_bytes());
    };
    let crafted: [(&str, Edit); 4] = [
        ("id 0xffffffff", |b, at, _| {
            b[at..at + 4].copy_from_slice(&u32::MAX.to_ne_bytes())
        }),
        ("repeated id", |b, at, _| {
            let first: [u8; 4] = b[at..at + 4].try_into().unwrap();
            b[at + 4..at + 8].copy_from_slice(&first)
        }),
        ("NaN position", |b, _, x| {
            b[x..x + 8].copy_from_slice(&f64::NAN.to_ne_bytes())
        }),
        ("zero radius", |b, _, x| {
            // The radii follow the 9 n reals of the motion (n = 12).
            let r = x + 8 * 9 * 12;
            b[r..r + 8].copy_from_slice(&0.0f64.to_ne_bytes())
        }),
    ];
    assert_eq!(n, 12, "the zero-radius case assumes 12 disks");
    for (name, edit) in crafted {
        let mut b = good.clone();
        edit(&mut b, at, x_at);
        seal(&mut b);
        let mut other = refusable(200, 0.2);
        let before = everything(&other);
        assert_eq!(
            other.restore_checkpoint(&b),
            Err(Status::InvalidArgument),
            "{name}"
        );
        assert_eq!(everything(&other), before, "{name}");
    }
    let mut other = refusable(200, 0.2);
    other.restore_checkpoint(&good).unwrap();
    assert_eq!(everything(&other), everything(&sc));
}

/// A step whose statistics would overflow (a spin of 1e300 gives an
/// infinite rotational energy) is refused instead of reporting OK with an
/// infinite energy, and changes nothing.
#[test]
fn a_step_with_infinite_statistics_is_refused() {
    let h = two_disk_scene(0.0);
    // SAFETY: a live handle.
    unsafe {
        assert_eq!(dem2d_scene_set_motion(h, 0, 0.0, 0.0, 1.0e300), Status::Ok);
        let mut st = dem2d_step_stats {
            contacts: 77,
            ..Default::default()
        };
        let mut w = [0.0; 2];
        assert_eq!(dem2d_scene_step(h, 1.0e-3, &mut st), Status::NonFiniteState);
        assert_eq!(st.contacts, 77);
        assert_eq!(dem2d_scene_get_spins(h, w.as_mut_ptr(), 2), Status::Ok);
        assert_eq!(w, [1.0e300, 0.0]);
        assert_eq!(dem2d_scene_set_motion(h, 0, 0.0, 0.0, 1.0), Status::Ok);
        assert_eq!(dem2d_scene_step(h, 1.0e-3, &mut st), Status::Ok);
        assert_eq!(dem2d_scene_free(h), Status::Ok);
    }
}

/// A wrap can round onto the far edge of the cell, where the next wrap
/// moves the position again: positions are wrapped when added until they
/// stay, so that the first force evaluation moves none of them.
#[test]
fn positions_added_near_cell_edges_stay_where_they_were_added() {
    let mut moved = 0;
    for h in [6.78064926639201, 5.496534674704449, 3.0, 0.1 * 3.0, 7.3] {
        let model = ContactModel::Frictionless(dem2d::contact::Frictionless {
            kn: 1.0,
            damping_ratio: 0.0,
        });
        let mut p = StepParams::new(model);
        p.skin = 0.01 * h;
        let mut sc =
            Scene::new(Capacities::for_particles(64), p, Cell::periodic_rect(h, h)).unwrap();
        let mut y = 2.0 * h;
        for k in 0..64 {
            // Alternately just below and just above multiples of the cell.
            let t = if k % 2 == 0 { -1.0 } else { 1.0 };
            let yk = y + t * (k / 2) as f64 * f64::EPSILON * h;
            let x = (k as f64 + 0.5) * h / 64.0;
            sc.add_disk(&Disk::at_rest(Vec2::new(x, yk), 1.0e-3 * h, 1.0))
                .unwrap();
            y = if k % 8 == 7 { y + h } else { y };
        }
        let before = by_id(&sc);
        sc.compute_forces().unwrap();
        moved += (by_id(&sc) != before) as usize;
    }
    assert_eq!(moved, 0);
}

/// Random damage to a scene checkpoint whose checksum is then recomputed
/// (what a crafted file looks like to the reader): restoring never
/// panics, a refusal leaves the scene as it was, and a restored scene
/// steps (or refuses its steps) without panicking.
#[test]
fn restoring_mutated_checkpoints_never_panics() {
    let mut sc = refusable(200, 0.2);
    sc.step(1.0e-3).unwrap();
    let mut good = vec![0u8; sc.checkpoint_size()];
    sc.write_checkpoint(&mut good).unwrap();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let (mut restored, mut refused) = (0, 0);
    for _ in 0..3000 {
        let mut b = good.clone();
        let m = b.len() - 8;
        for _ in 0..1 + next() % 4 {
            let at = (next() % m as u64) as usize;
            b[at] = match next() % 4 {
                0 => b[at] ^ (1 << (next() % 8)),
                1 => 0xff,
                2 => 0,
                _ => next() as u8,
            };
        }
        let sum = dem2d::scene::checkpoint_checksum(&b[..m]);
        b[m..].copy_from_slice(&sum.to_ne_bytes());
        let outcome = std::panic::catch_unwind(|| {
            let mut other = refusable(200, 0.2);
            let before = everything(&other);
            match other.restore_checkpoint(&b) {
                Err(_) => {
                    assert_eq!(
                        everything(&other),
                        before,
                        "a refused restore changed the scene"
                    );
                    false
                }
                Ok(()) => {
                    for _ in 0..3 {
                        let _ = other.step(1.0e-3);
                    }
                    let _ = (
                        other.stress(true),
                        other.critical_time_step(),
                        by_id(&other),
                    );
                    true
                }
            }
        });
        match outcome {
            Ok(true) => restored += 1,
            Ok(false) => refused += 1,
            Err(_) => panic!("a mutated checkpoint panicked"),
        }
    }
    assert!(restored > 0 && refused > 0, "{restored} {refused}");
}

/// The stress over a given area refuses an area so small that the stress
/// overflows, and writes nothing.
#[test]
fn stress_in_a_tiny_area_is_refused() {
    let mut c = config(4);
    c.cell = [10.0, 0.0, 0.0, 10.0];
    let mut h = core::ptr::null_mut();
    // SAFETY: valid pointers; the handle is released below.
    unsafe {
        assert_eq!(dem2d_scene_new(&c, &mut h), Status::Ok);
        for x in [2.0, 2.9] {
            let s = dem2d_scene_add_disk(h, x, 2.0, 0.5, 1.0, core::ptr::null_mut());
            assert_eq!(s, Status::Ok);
        }
        assert_eq!(
            dem2d_scene_step(h, 1.0e-5, core::ptr::null_mut()),
            Status::Ok
        );
        let mut sigma = [3.0; 4];
        assert_eq!(
            dem2d_scene_stress_in_area(h, 5.0e-324, sigma.as_mut_ptr()),
            Status::NonFiniteState
        );
        assert_eq!(sigma, [3.0; 4]);
        assert_eq!(
            dem2d_scene_stress_in_area(h, 1.0, sigma.as_mut_ptr()),
            Status::Ok
        );
        assert!(sigma.iter().all(|v| v.is_finite()) && sigma[0] != 0.0);
        assert_eq!(dem2d_scene_free(h), Status::Ok);
    }
}
