//! Uses the kernel from a `#![no_std]` staticlib: a scene in a static
//! buffer, stepped once, with no allocator at all.
#![no_std]

use dem2d::cell::Cell;
use dem2d::contact::Frictionless;
use dem2d::geom::Vec2;
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Steps two disks in a caller buffer; returns 0 on success.
///
/// # Safety
/// `buf` must point to `len` writable, 8-aligned bytes.
#[no_mangle]
pub unsafe extern "C" fn nostd_demo(buf: *mut u8, len: usize) -> i32 {
    let buf = unsafe { core::slice::from_raw_parts_mut(buf, len) };
    let p = StepParams::new(ContactModel::Frictionless(Frictionless { kn: 1e4, damping_ratio: 0.0 }));
    let Ok(mut s) = Scene::init_in(buf, Capacities::for_particles(2), p, Cell::periodic_rect(10.0, 10.0)) else {
        return 1;
    };
    let _ = s.add_disk(&Disk::at_rest(Vec2::new(1.0, 1.0), 0.5, 1.0));
    match s.step(1e-3) {
        Ok(_) => 0,
        Err(e) => e as i32,
    }
}
