//! Named values of the integer fields of the C structs (`integrator`,
//! `periodic`, `contact_point`, `slip_sense`), so that C code need not
//! write bare numbers. The numbers are part of the ABI and never change.

/// `integrator`: velocity Verlet (kick-drift-kick), second order,
/// symplectic (LAMMPS `nve/sphere`); the default.
pub const DEM2D_INTEGRATOR_VELOCITY_VERLET: i32 = 0;
/// `integrator`: symplectic Euler, the central-difference / leapfrog
/// scheme of PFC and YADE (velocities at half steps).
pub const DEM2D_INTEGRATOR_SYMPLECTIC_EULER: i32 = 1;
/// `integrator`: forward (explicit) Euler, first order and unstable for
/// any undamped oscillation; the known-bad reference.
pub const DEM2D_INTEGRATOR_FORWARD_EULER: i32 = 2;

/// `periodic`: an open domain (the cell is only the box used for binning).
pub const DEM2D_CELL_OPEN: i32 = 0;
/// `periodic`: a periodic cell whose columns are the cell vectors.
pub const DEM2D_CELL_PERIODIC: i32 = 1;

/// `dem2d_voidcell_options.contact_point`: the contact point splits the
/// branch vector in proportion to the radii, at `r_i / (r_i + r_j)` of it
/// from `x_i` (the default).
pub const DEM2D_CONTACT_POINT_RADIUS_SPLIT: i32 = 0;
/// `dem2d_voidcell_options.contact_point`: the contact point is the branch
/// midpoint.
pub const DEM2D_CONTACT_POINT_MIDPOINT: i32 = 1;

/// `dem2d_voidcell_options.slip_sense`: `beta+`, slip direction
/// `(cos b, sin b)` (the default).
pub const DEM2D_SLIP_PLUS: i32 = 1;
/// `dem2d_voidcell_options.slip_sense`: `beta-`, the mirror image, slip
/// direction `(cos b, -sin b)`.
// Written `0 - 1` so that cbindgen parenthesises the macro, `(0 - 1)`: a
// bare `-1` would make `x-DEM2D_SLIP_MINUS` read `x--1`.
#[allow(clippy::identity_op)]
pub const DEM2D_SLIP_MINUS: i32 = 0 - 1;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Integrator;
    use crate::voidcell::{ContactPoint, SlipSense};

    #[test]
    fn integrator_constants_decode_to_their_integrators() {
        for (c, i) in [
            (DEM2D_INTEGRATOR_VELOCITY_VERLET, Integrator::VelocityVerlet),
            (
                DEM2D_INTEGRATOR_SYMPLECTIC_EULER,
                Integrator::SymplecticEuler,
            ),
            (DEM2D_INTEGRATOR_FORWARD_EULER, Integrator::ForwardEuler),
        ] {
            assert_eq!(Integrator::from_raw(c), Ok(i));
        }
        assert_eq!(
            Integrator::ALL.len(),
            3,
            "a new integrator needs a constant"
        );
    }

    #[test]
    fn cell_constants_decode_to_their_cells() {
        let mut cfg = core::mem::MaybeUninit::uninit();
        // SAFETY: a valid out-pointer; the call fills every field.
        let mut cfg = unsafe {
            assert_eq!(
                super::super::dem2d_scene_config_default(cfg.as_mut_ptr()),
                crate::status::Status::Ok
            );
            cfg.assume_init()
        };
        cfg.max_particles = 4;
        for (c, periodic) in [(DEM2D_CELL_OPEN, false), (DEM2D_CELL_PERIODIC, true)] {
            cfg.periodic = c;
            assert_eq!(cfg.to_rust().unwrap().2.periodic, periodic);
        }
    }

    #[test]
    fn voidcell_constants_decode_to_their_options() {
        let mut o = core::mem::MaybeUninit::uninit();
        // SAFETY: a valid out-pointer; the call fills every field.
        let mut o = unsafe {
            assert_eq!(
                super::super::dem2d_voidcell_options_default(o.as_mut_ptr()),
                crate::status::Status::Ok
            );
            o.assume_init()
        };
        for (c, p) in [
            (DEM2D_CONTACT_POINT_RADIUS_SPLIT, ContactPoint::RadiusSplit),
            (DEM2D_CONTACT_POINT_MIDPOINT, ContactPoint::Midpoint),
        ] {
            o.contact_point = c;
            assert_eq!(
                super::super::voidcell::options_in(&o)
                    .unwrap()
                    .0
                    .contact_point,
                p
            );
        }
        for (c, s) in [
            (DEM2D_SLIP_PLUS, SlipSense::Plus),
            (DEM2D_SLIP_MINUS, SlipSense::Minus),
        ] {
            o.slip_sense = c;
            assert_eq!(super::super::voidcell::options_in(&o).unwrap().2, s);
        }
    }
}
