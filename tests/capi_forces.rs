//! `dem2d_scene_compute_forces`: the forces (and so the stress) of a scene
//! before its first step, without moving anything, bit for bit the Rust
//! scene's; and a step after it is the step without it.

mod common;

use dem2d::ffi::*;
use dem2d::Status;

const N: usize = 6;

/// The perturbed lattice of `common::perturbed_lattice`.
fn disks() -> Vec<(f64, f64, f64)> {
    common::perturbed_lattice_disks(N)
}

fn c_scene() -> *mut dem2d_scene {
    let mut cfg = core::mem::MaybeUninit::<dem2d_scene_config>::uninit();
    assert_eq!(
        unsafe { dem2d_scene_config_default(cfg.as_mut_ptr()) },
        Status::Ok
    );
    let mut cfg = unsafe { cfg.assume_init() };
    cfg.max_particles = N * N;
    cfg.cell = [N as f64, 0.0, 0.0, N as f64];
    cfg.periodic = DEM2D_CELL_PERIODIC;
    cfg.skin = 0.1;
    let mut sc = core::ptr::null_mut();
    assert_eq!(unsafe { dem2d_scene_new(&cfg, &mut sc) }, Status::Ok);
    for (x, y, r) in disks() {
        assert_eq!(
            unsafe { dem2d_scene_add_disk(sc, x, y, r, 1.0, core::ptr::null_mut()) },
            Status::Ok
        );
    }
    sc
}

fn stress(sc: *mut dem2d_scene) -> [f64; 4] {
    let mut s = [f64::NAN; 4];
    assert_eq!(
        unsafe { dem2d_scene_stress(sc, 0, s.as_mut_ptr()) },
        Status::Ok
    );
    s
}

fn positions(sc: *mut dem2d_scene) -> Vec<f64> {
    let mut x = vec![0.0; 2 * N * N];
    assert_eq!(
        unsafe { dem2d_scene_get_positions(sc, x.as_mut_ptr(), x.len()) },
        Status::Ok
    );
    x
}

fn velocities(sc: *mut dem2d_scene) -> Vec<f64> {
    let mut v = vec![0.0; 2 * N * N];
    assert_eq!(
        unsafe { dem2d_scene_get_velocities(sc, v.as_mut_ptr(), v.len()) },
        Status::Ok
    );
    v
}

#[test]
fn forces_before_the_first_step_match_rust_bit_for_bit() {
    let sc = c_scene();
    // Before any evaluation the stress reads zeros.
    assert_eq!(stress(sc), [0.0; 4]);
    let x0 = positions(sc);
    let mut st = core::mem::MaybeUninit::<dem2d_step_stats>::uninit();
    assert_eq!(
        unsafe { dem2d_scene_compute_forces(sc, st.as_mut_ptr()) },
        Status::Ok
    );
    let st = unsafe { st.assume_init() };
    assert!(
        st.contacts > N * N,
        "most lattice neighbours touch: {}",
        st.contacts
    );
    let s = stress(sc);
    assert!(s[0] < 0.0 && s[3] < 0.0, "compressed: {s:?}");
    // No tangential force before a step: every contact force is along its
    // branch, so the stress is symmetric up to the rounding of the sums.
    assert!(
        (s[1] - s[2]).abs() <= 1e-12 * s[0].abs(),
        "symmetric: {s:?}"
    );
    // Nothing moved.
    assert_eq!(positions(sc), x0);
    assert!(velocities(sc).iter().all(|v| *v == 0.0));

    // The same scene through Rust.
    let mut rust = common::perturbed_lattice(N);
    let rs = rust.compute_forces().unwrap();
    assert_eq!(rs.contacts, st.contacts);
    assert_eq!(
        rs.mean_contact_force.to_bits(),
        st.mean_contact_force.to_bits()
    );
    let r = rust.stress(false);
    for (c, r) in s.iter().zip([r[(0, 0)], r[(0, 1)], r[(1, 0)], r[(1, 1)]]) {
        assert_eq!(c.to_bits(), r.to_bits());
    }
    assert_eq!(rust.steps(), 0);
    assert_eq!(rust.time(), 0.0);
    unsafe { dem2d_scene_free(sc) };
}

#[test]
fn a_step_after_compute_forces_is_the_step_without_it() {
    let (a, b) = (c_scene(), c_scene());
    assert_eq!(
        unsafe { dem2d_scene_compute_forces(a, core::ptr::null_mut()) },
        Status::Ok
    );
    let mut dt = 0.0;
    assert_eq!(
        unsafe { dem2d_scene_critical_time_step(a, &mut dt) },
        Status::Ok
    );
    for _ in 0..20 {
        for sc in [a, b] {
            assert_eq!(
                unsafe { dem2d_scene_step(sc, 0.1 * dt, core::ptr::null_mut()) },
                Status::Ok
            );
        }
    }
    assert_eq!(positions(a), positions(b));
    assert_eq!(velocities(a), velocities(b));
    assert_eq!(stress(a).map(f64::to_bits), stress(b).map(f64::to_bits));
    // Evaluating again moves nothing and gives the stress of the state.
    let x = positions(a);
    assert_eq!(
        unsafe { dem2d_scene_compute_forces(a, core::ptr::null_mut()) },
        Status::Ok
    );
    assert_eq!(positions(a), x);
    assert_eq!(stress(a).map(f64::to_bits), stress(b).map(f64::to_bits));
    unsafe {
        dem2d_scene_free(a);
        dem2d_scene_free(b);
    }
}

#[test]
fn compute_forces_refuses_a_null_scene() {
    assert_eq!(
        unsafe { dem2d_scene_compute_forces(core::ptr::null_mut(), core::ptr::null_mut()) },
        Status::NullPointer
    );
}
