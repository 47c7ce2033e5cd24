//! Inputs at the edges of their types, through the C ABI and the Rust
//! API: sizes that overflow or cannot be allocated, values whose results
//! are not finite, refused steps. Every call must return a status (never
//! abort), write nothing on an error and leave the state as it was.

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

#[allow(dead_code)]
fn unused() -> (Mat2, Vec2, Disk) {
    (
        Mat2::zeros(),
        Vec2::zeros(),
        Disk::at_rest(Vec2::zeros(), 1.0, 1.0),
    )
}
