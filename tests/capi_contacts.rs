//! The contact list of a scene handle, read back through C, is the Rust
//! API's touching contacts in particle ids; the size query and its refusals.

mod common;
use common::*;
use dem2d::ffi::*;
use dem2d::geom::Mat2;
use dem2d::Status;

#[test]
fn contacts_through_the_handle_match_the_rust_scene() {
    // The same dense-ish gas through the handle and through Rust.
    let mut cfg = core::mem::MaybeUninit::<dem2d_scene_config>::uninit();
    assert_eq!(
        unsafe { dem2d_scene_config_default(cfg.as_mut_ptr()) },
        Status::Ok
    );
    let mut cfg = unsafe { cfg.assume_init() };
    let mut rust = gas(120, 0.3, 0.5, 0.45, coulomb(1e4, 1e4, 0.5, 0.1), 21);
    let h = rust.cell().h;
    cfg.max_particles = 120;
    cfg.cell = [h[(0, 0)], h[(0, 1)], h[(1, 0)], h[(1, 1)]];
    cfg.periodic = 1;
    cfg.kn = 1e4;
    cfg.kt = 1e4;
    cfg.mu = 0.5;
    cfg.damping_ratio = 0.1;
    cfg.skin = 0.0;
    let mut sc = core::ptr::null_mut();
    assert_eq!(unsafe { dem2d_scene_new(&cfg, &mut sc) }, Status::Ok);
    let mut p = *rust.params();
    p.skin = 0.0;
    rust.set_params(p).unwrap();
    for k in 0..rust.len() {
        let x = rust.positions()[k];
        let r = rust.radii()[k];
        let mut id = 0;
        assert_eq!(
            unsafe { dem2d_scene_add_disk(sc, x.x, x.y, r, 1.0, &mut id) },
            Status::Ok
        );
    }
    let l = Mat2::identity() * -0.3;
    rust.set_velocity_gradient(l).unwrap();
    let lv = [l[(0, 0)], l[(0, 1)], l[(1, 0)], l[(1, 1)]];
    assert_eq!(
        unsafe { dem2d_scene_set_velocity_gradient(sc, lv.as_ptr()) },
        Status::Ok
    );
    let dt = 0.1 * rust.critical_time_step();
    let mut stats = core::mem::MaybeUninit::<dem2d_step_stats>::uninit();
    // Compress until some 40 contacts carry load (at most 20 000 steps).
    for _ in 0..20_000 {
        rust.step(dt).unwrap();
        assert_eq!(
            unsafe { dem2d_scene_step(sc, dt, stats.as_mut_ptr()) },
            Status::Ok
        );
        if rust.pair_forces().iter().filter(|f| f[0] > 0.0).count() >= 40 {
            break;
        }
    }
    // Size query.
    let mut n = usize::MAX;
    let st = unsafe {
        dem2d_scene_get_contacts(
            sc,
            core::ptr::null_mut(),
            core::ptr::null_mut(),
            core::ptr::null_mut(),
            0,
            &mut n,
        )
    };
    let want: Vec<usize> = (0..rust.pair_forces().len())
        .filter(|k| rust.pair_forces()[*k][0] > 0.0)
        .collect();
    assert!(
        want.len() > 20,
        "the run must make contacts ({})",
        want.len()
    );
    assert_eq!(n, want.len());
    assert_eq!(
        st,
        if n == 0 {
            Status::Ok
        } else {
            Status::BufferTooSmall
        }
    );
    // One short: refused, nothing written.
    let mut pairs = vec![7u32; 2 * n];
    let mut shifts = vec![7i32; 2 * n];
    let mut forces = vec![7.0; 2 * n];
    let st = unsafe {
        dem2d_scene_get_contacts(
            sc,
            pairs.as_mut_ptr(),
            shifts.as_mut_ptr(),
            forces.as_mut_ptr(),
            n - 1,
            &mut n,
        )
    };
    assert_eq!(st, Status::BufferTooSmall);
    assert!(pairs.iter().all(|v| *v == 7) && forces.iter().all(|v| *v == 7.0));
    // NULL arrays with a capacity.
    let st = unsafe {
        dem2d_scene_get_contacts(
            sc,
            core::ptr::null_mut(),
            shifts.as_mut_ptr(),
            forces.as_mut_ptr(),
            n,
            &mut n,
        )
    };
    assert_eq!(st, Status::NullPointer);
    // The real call, against the Rust scene in ids.
    let st = unsafe {
        dem2d_scene_get_contacts(
            sc,
            pairs.as_mut_ptr(),
            shifts.as_mut_ptr(),
            forces.as_mut_ptr(),
            n,
            &mut n,
        )
    };
    assert_eq!(st, Status::Ok);
    let ids = rust.ids();
    let (rp, rs) = rust.pairs();
    for (k, &c) in want.iter().enumerate() {
        assert_eq!(
            [pairs[2 * k], pairs[2 * k + 1]],
            [ids[rp[c][0] as usize], ids[rp[c][1] as usize]]
        );
        assert_eq!([shifts[2 * k], shifts[2 * k + 1]], rs[c]);
        assert_eq!([forces[2 * k], forces[2 * k + 1]], rust.pair_forces()[c]);
    }
    assert_eq!(unsafe { dem2d_scene_free(sc) }, Status::Ok);
}
