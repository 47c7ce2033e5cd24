//! The C ABI of the critical time steps of a scene's packing and of the
//! step's stability check.

use super::boundary::{guard, out};
use super::scene::{dem2d_scene, handle};
use crate::status::Status;

/// The packing critical time step of the scene, into `*dt` (time): the
/// Gershgorin bound on the highest frequency of the contact network of the
/// last force evaluation (touching disk-disk and disk-wall contacts, every
/// tangential spring sticking), `2 / w_max (sqrt(1 + zeta^2) - zeta)`.
///
/// It is a rigorous lower bound on the linear stability limit of velocity
/// Verlet and symplectic Euler for that network: measured at 0.65-0.99 of
/// the limit on lattices and packings (0.73 on the hexagonal lattice with
/// kt = kn), so any fraction up to 1 of it is stable while the network
/// holds; 0.9 leaves room for contacts that form before the next check.
/// Compare `dem2d_scene_critical_time_step`, the pair (two-disk) bound,
/// which a dense packing exceeds: on the hexagonal lattice with kt = kn the
/// limit is 0.5 of the pair bound, so fractions of the pair bound above
/// about 0.5 blow up there. Infinite (`INFINITY`) without contacts: use the
/// pair bound before contacts form.
///
/// The contacts are those of the last force evaluation (the last step);
/// when the forces are stale (a new scene, or a change of particles,
/// motion, parameters or cell since) they are evaluated first, as the next
/// step would, and that evaluation's errors are returned (nothing written).
/// Otherwise the state is not changed.
///
/// Handle calls: the scene stays owned by whoever created it; every other
/// pointer is borrowed for the call only. A NULL scene or required output
/// gives `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable); on any error nothing
/// is written. Not thread-safe on one scene; distinct scenes may be used
/// from distinct threads.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_packing_critical_time_step(
    scene: *mut dem2d_scene,
    dt: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: handle and out-pointer contracts.
        unsafe {
            let s = handle(scene)?;
            let d = out(dt)?;
            *d = s.packing_critical_time_step()?;
        }
        Ok(())
    })
}

/// The linear stability limit of the contact network of the last force
/// evaluation, into `*dt` (time): `2 / w_max (sqrt(1 + zeta^2) - zeta)`
/// with `w_max^2` the Lanczos estimate (32 iterations) of the largest
/// eigenvalue of the mass-scaled stiffness matrix, every tangential spring
/// sticking.
///
/// The estimate of `w_max` is from below, so this is the limit or slightly
/// above it (within 0.1 % on the lattices and packings measured): a step
/// above it blows up while the network holds; a step below it is not
/// guaranteed stable (use `dem2d_scene_packing_critical_time_step` for
/// that). It costs about 32 passes over the contacts. Infinite
/// (`INFINITY`) without contacts. State, evaluation, ownership and
/// threads as for `dem2d_scene_packing_critical_time_step`.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_packing_stability_limit(
    scene: *mut dem2d_scene,
    dt: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: handle and out-pointer contracts.
        unsafe {
            let s = handle(scene)?;
            let d = out(dt)?;
            *d = s.packing_stability_limit()?;
        }
        Ok(())
    })
}

/// Turns the step's stability check on (`on` != 0, the default) or off
/// (`on` == 0).
///
/// With the check on, a step of velocity Verlet or symplectic Euler whose
/// `dt` is above the linear stability limit of the contact network
/// (`dem2d_scene_packing_stability_limit`) fails with
/// `DEM2D_STATUS_UNSTABLE_STEP` and changes nothing. The network is checked
/// at the first step after a change of particles, parameters or cell,
/// after each pair-list rebuild and whenever `dt` changes: first against
/// the Gershgorin bound (one pass over the contacts), and only a step above
/// that bound against the Lanczos estimate (reused while the Gershgorin
/// bound moves by less than 5 %, for up to 1000 steps). Contacts that form
/// between two rebuilds are seen at the next one. Forward Euler is not
/// checked. A dense packing above its limit otherwise blows up silently:
/// Coulomb sliding caps the growth and no overlap or finiteness check
/// trips.
///
/// Handle calls: the scene stays owned by whoever created it. A NULL scene
/// gives `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable). Not thread-safe on one
/// scene; distinct scenes may be used from distinct threads.
///
/// Caller's obligations:
/// A non-NULL scene pointer must come from `dem2d_scene_new` or
/// `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_set_stability_check(
    scene: *mut dem2d_scene,
    on: i32,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        s.set_stability_check(on != 0);
        Ok(())
    })
}
