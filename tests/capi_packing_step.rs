//! The packing critical step and the stability check through the C ABI:
//! the reference lattice (100 equal disks, hexagonal, periodic, kt = kn,
//! mu = 0.5) built through a handle gives the Rust scene's bounds, bit for
//! bit, and refuses a step above its limit with nothing written.

use dem2d::ffi::*;
use dem2d::geom::{Real, Vec2};
use dem2d::Status;

const R: Real = 0.5;
const KN: Real = 1.0e4;

/// The lattice through a handle; its disks' positions.
fn lattice() -> (*mut dem2d_scene, Vec<Vec2>) {
    let mut cfg = core::mem::MaybeUninit::<dem2d_scene_config>::uninit();
    assert_eq!(
        unsafe { dem2d_scene_config_default(cfg.as_mut_ptr()) },
        Status::Ok
    );
    let mut cfg = unsafe { cfg.assume_init() };
    let d = 2.0 * R * (1.0 - 0.002);
    let h = d * (3.0 as Real).sqrt() / 2.0;
    cfg.max_particles = 100;
    cfg.cell = [10.0 * d, 0.0, 0.0, 10.0 * h];
    cfg.periodic = 1;
    cfg.kn = KN;
    cfg.kt = KN;
    cfg.mu = 0.5;
    cfg.damping_ratio = 0.0;
    let mut sc = core::ptr::null_mut();
    assert_eq!(unsafe { dem2d_scene_new(&cfg, &mut sc) }, Status::Ok);
    let mut xs = Vec::new();
    for j in 0..10 {
        for i in 0..10 {
            let x = Vec2::new(
                (i as Real + 0.5 * (j % 2) as Real + 0.25) * d,
                (j as Real + 0.5) * h,
            );
            let mut id = 0;
            assert_eq!(
                unsafe { dem2d_scene_add_disk(sc, x.x, x.y, R, 1.0, &mut id) },
                Status::Ok
            );
            // A small spin, alternating by row, to excite every mode.
            let w = 1e-3 * if j % 2 == 0 { 1.0 } else { -0.7 };
            assert_eq!(
                unsafe { dem2d_scene_set_motion(sc, id, 1e-4 * (i as Real - 4.5), 0.0, w) },
                Status::Ok
            );
            xs.push(x);
        }
    }
    (sc, xs)
}

#[test]
fn packing_bounds_and_check_through_the_handle() {
    let (sc, _) = lattice();
    let (mut pair, mut g, mut l) = (0.0, 0.0, 0.0);
    unsafe {
        assert_eq!(dem2d_scene_critical_time_step(sc, &mut pair), Status::Ok);
        assert_eq!(
            dem2d_scene_packing_critical_time_step(sc, &mut g),
            Status::Ok
        );
        assert_eq!(dem2d_scene_packing_stability_limit(sc, &mut l), Status::Ok);
    }
    // The all-spinning mode: w^2 = 24 kt rho^2 / (m r^2), rho = r (1 - 0.002).
    let m = std::f64::consts::PI * R * R;
    let exact = 2.0 / (24.0 * KN * (1.0 - 0.002) * (1.0 - 0.002) / m).sqrt();
    assert!(
        l >= exact * (1.0 - 1e-9) && l < exact * (1.0 + 1e-3),
        "{l} vs {exact}"
    );
    assert!(
        g < l && l < 0.51 * pair,
        "pair {pair}, Gershgorin {g}, limit {l}"
    );

    // Above the limit: refused, nothing written.
    let mut before = vec![0.0; 200];
    let mut after = vec![7.0; 200];
    let mut st = core::mem::MaybeUninit::<dem2d_step_stats>::uninit();
    unsafe {
        assert_eq!(
            dem2d_scene_get_velocities(sc, before.as_mut_ptr(), 200),
            Status::Ok
        );
        assert_eq!(
            dem2d_scene_step(sc, 1.03 * l, st.as_mut_ptr()),
            Status::UnstableStep
        );
        assert_eq!(
            dem2d_scene_get_velocities(sc, after.as_mut_ptr(), 200),
            Status::Ok
        );
    }
    assert_eq!(before, after);
    // Below it: the step goes ahead; with the check off, so does the one
    // above (and blows up silently, as the check is there to prevent).
    unsafe {
        assert_eq!(dem2d_scene_step(sc, 0.97 * l, st.as_mut_ptr()), Status::Ok);
        assert_eq!(dem2d_scene_set_stability_check(sc, 0), Status::Ok);
        assert_eq!(dem2d_scene_step(sc, 1.03 * l, st.as_mut_ptr()), Status::Ok);
        assert_eq!(dem2d_scene_set_stability_check(sc, 1), Status::Ok);
        assert_eq!(
            dem2d_scene_step(sc, 1.03 * l, st.as_mut_ptr()),
            Status::UnstableStep
        );
    }
    // NULL arguments.
    unsafe {
        assert_eq!(
            dem2d_scene_packing_critical_time_step(core::ptr::null_mut(), &mut g),
            Status::NullPointer
        );
        assert_eq!(
            dem2d_scene_packing_stability_limit(sc, core::ptr::null_mut()),
            Status::NullPointer
        );
        assert_eq!(
            dem2d_scene_set_stability_check(core::ptr::null_mut(), 1),
            Status::NullPointer
        );
        assert_eq!(dem2d_scene_free(sc), Status::Ok);
    }
}
