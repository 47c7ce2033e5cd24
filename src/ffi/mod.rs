//! The C ABI (feature `capi`). Every function returns a [`Status`] code
//! (`DEM2D_STATUS_OK` = 0 on success) and writes results through
//! out-pointers only on success. No panic crosses the boundary: with `std`
//! every body runs under `catch_unwind` and a panic becomes
//! `DEM2D_STATUS_PANIC`; the shipped C library is also built with
//! `panic = "abort"`.
//!
//! Thread safety: functions that take a `dem2d_scene*` must not be called on
//! the same scene from two threads at once; distinct scenes and the
//! stateless functions are safe to call concurrently (there is no global
//! state).
#![allow(non_camel_case_types)]
// The header is the documentation a C reader sees: each function states its
// pointer contract under "Caller's obligations:" rather than a Rust
// `# Safety` heading.
#![allow(clippy::missing_safety_doc)]

mod boundary;
mod constants;
mod evaluate;
mod fabric;
mod kernels;
mod scene;
mod timestep;
mod types;
mod voidcell;
mod walls;

pub use constants::*;
pub use evaluate::*;
pub use fabric::*;
pub use kernels::*;
pub use scene::*;
pub use timestep::*;
pub use types::*;
pub use voidcell::*;
pub use walls::*;

use crate::status::Status;

/// Major version of the library, as in `Cargo.toml`.
pub const DEM2D_VERSION_MAJOR: u32 = 0;
/// Minor version of the library, as in `Cargo.toml`.
pub const DEM2D_VERSION_MINOR: u32 = 3;
/// Patch version of the library, as in `Cargo.toml`.
pub const DEM2D_VERSION_PATCH: u32 = 0;
/// The version as one number, `major * 10000 + minor * 100 + patch`, for
/// preprocessor checks: `#if DEM2D_VERSION_NUMBER >= 300` (0.3.0 or later).
pub const DEM2D_VERSION_NUMBER: u32 =
    DEM2D_VERSION_MAJOR * 10000 + DEM2D_VERSION_MINOR * 100 + DEM2D_VERSION_PATCH;

/// Writes the library's version.
///
/// Ownership: the three pointers are borrowed for the call only; none may
/// be NULL (`DEM2D_STATUS_NULL_POINTER`; nothing is written then).
/// Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for writes of a `uint32_t` for the
/// duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_version(
    major: *mut u32,
    minor: *mut u32,
    patch: *mut u32,
) -> Status {
    boundary::guard(|| {
        let (a, b, c) = crate::VERSION;
        // SAFETY: checked non-null; the caller lends writable u32s. All
        // three are checked before the first is written.
        unsafe {
            let (x, y, z) = (
                boundary::out(major)?,
                boundary::out(minor)?,
                boundary::out(patch)?,
            );
            (*x, *y, *z) = (a, b, c);
        }
        Ok(())
    })
}

/// A static, NUL-terminated description of a status code; unknown codes
/// give "unknown status". The string is owned by the library and valid
/// forever: do not free it. Thread-safe.
#[no_mangle]
pub extern "C" fn dem2d_status_str(status: i32) -> *const core::ffi::c_char {
    macro_rules! cstr {
        ($($s:ident => $t:expr),* $(,)?) => {
            match Status::from_raw(status) {
                $(Some(Status::$s) => concat!($t, "\0").as_ptr(),)*
                None => "unknown status\0".as_ptr(),
            }
        };
    }
    let p = cstr!(
        Ok => "ok",
        NullPointer => "null pointer",
        InvalidArgument => "invalid argument",
        LengthMismatch => "length mismatch or empty input",
        IndexOutOfRange => "index out of range",
        NonFiniteInput => "non-finite input value",
        NonPositiveValue => "value must be positive",
        CapacityExceeded => "capacity exceeded (state unchanged)",
        BufferTooSmall => "buffer too small",
        NonFiniteState => "step produced a non-finite value (state restored)",
        OverlapTooLarge => "overlap too large: unstable step (state restored)",
        CellTooSmall => "periodic cell too small for the interaction range",
        DegenerateCell => "degenerate cell matrix",
        DuplicateContact => "duplicate contact",
        SelfContact => "contact of a particle with itself",
        NonPlanarGraph => "branch vectors cross: graph not planar",
        EmptyGraph => "no load-bearing network",
        ZeroAreaCell => "void cell with zero or negative area",
        MisalignedBuffer => "buffer not aligned to 8 bytes",
        InvalidHandle => "invalid, freed or uninitialised handle",
        Panic => "internal panic caught at the C boundary",
        Unsupported => "not supported by this build",
        NotConverged => "step cap reached before the criterion was met",
        StepTooLarge => "step moves particles beyond the skin (state restored)",
        UnstableStep => "step above the contact network's stability limit (state restored)",
        OutOfMemory => "out of memory (nothing created)",
    );
    p as *const core::ffi::c_char
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_strings_match_rust_names() {
        for s in Status::ALL {
            let p = dem2d_status_str(s as i32);
            // SAFETY: static NUL-terminated strings.
            let c = unsafe { core::ffi::CStr::from_ptr(p) };
            assert_eq!(c.to_str().unwrap(), s.as_str());
        }
    }

    /// Every `extern "C"` body runs inside the boundary guard (the one
    /// exception, `dem2d_status_str`, only indexes a static table).
    #[test]
    fn every_extern_fn_goes_through_the_guard() {
        let files = [
            include_str!("mod.rs"),
            include_str!("scene.rs"),
            include_str!("kernels.rs"),
            include_str!("voidcell.rs"),
            include_str!("walls.rs"),
            include_str!("evaluate.rs"),
            include_str!("fabric.rs"),
            include_str!("timestep.rs"),
        ];
        let mut seen = 0;
        for src in files {
            for part in src.split("extern \"C\" fn ").skip(1) {
                let name = part.split('(').next().unwrap();
                if name == "dem2d_status_str" {
                    continue;
                }
                let body = &part[part.find("-> Status {").expect(name) + 11..];
                let first = body.trim_start();
                assert!(
                    first.starts_with("guard(") || first.starts_with("boundary::guard("),
                    "{name} does not start with guard(...)"
                );
                seen += 1;
            }
        }
        assert!(seen >= 39, "only {seen} functions found");
    }

    #[test]
    fn version_constants_match_cargo() {
        assert_eq!(
            (
                DEM2D_VERSION_MAJOR,
                DEM2D_VERSION_MINOR,
                DEM2D_VERSION_PATCH
            ),
            crate::VERSION
        );
        let (a, b, c) = crate::VERSION;
        assert_eq!(DEM2D_VERSION_NUMBER, a * 10000 + b * 100 + c);
        assert!(
            b < 100 && c < 100,
            "the version number needs two digits each"
        );
    }
}
