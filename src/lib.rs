//! # dem2d
//!
//! An embeddable kernel for two-dimensional granular mechanics: a discrete
//! element method (DEM) for polydisperse disks in a periodic deformable cell
//! or between walls, and the kinematics of the void cells between them.
//!
//! The core is `#![no_std]`; `alloc` adds owned handles, `std` adds panic
//! catching at the C boundary. Nothing in a step or an analysis allocates:
//! storage is sized up front and either owned by a handle or lent by the
//! caller.
//!
//! Units are the caller's (the kernel is unit-consistent); tension is
//! positive for stress and strain; a velocity gradient has
//! `L[(p, q)] = dv_p / dx_q`.
#![no_std]
#![warn(
    clippy::std_instead_of_core,
    clippy::alloc_instead_of_core,
    clippy::std_instead_of_alloc
)]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod arena;
pub mod cell;
pub mod contact;
pub mod fabric;
#[cfg(feature = "capi")]
pub mod ffi;
pub mod forces;
pub mod geom;
pub mod graph;
pub mod integrate;
pub mod lanes;
pub mod neighbor;
pub mod protocol;
pub mod scene;
pub mod status;
pub mod timestep;
pub mod voidcell;
pub mod wall;

pub use status::{Result, Status};

/// The crate version as `(major, minor, patch)`, from `Cargo.toml`.
pub const VERSION: (u32, u32, u32) = (
    parse_u32(env!("CARGO_PKG_VERSION_MAJOR")),
    parse_u32(env!("CARGO_PKG_VERSION_MINOR")),
    parse_u32(env!("CARGO_PKG_VERSION_PATCH")),
);

const fn parse_u32(s: &str) -> u32 {
    let b = s.as_bytes();
    let mut i = 0;
    let mut v = 0u32;
    while i < b.len() {
        v = v * 10 + (b[i] - b'0') as u32;
        i += 1;
    }
    v
}
