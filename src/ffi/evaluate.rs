//! Evaluating a scene without advancing it.

use super::boundary::guard;
use super::scene::{dem2d_scene, dem2d_step_stats, handle};
use crate::status::Status;

/// Evaluates the contact and wall forces of the scene's current state
/// without advancing it (a step of zero length), so that the force, stress
/// and contact getters (`dem2d_scene_stress`, `dem2d_scene_stress_in_area`,
/// `dem2d_scene_wall_stress`, `dem2d_scene_get_contacts`,
/// `dem2d_scene_get_wall_forces`) describe the state as it is. Before the
/// first step, or after a change of disks, motion, walls or parameters,
/// they read the forces last evaluated (none at all before the first step:
/// zeros).
///
/// Nothing moves: positions, velocities, spins, the cell, the time and the
/// step count are unchanged, and tangential springs are not incremented
/// (a contact that is already touching keeps its spring; a new one starts
/// at zero, as in a step). The pair list may be rebuilt. The next
/// `dem2d_scene_step` or `dem2d_scene_run` uses these forces instead of
/// evaluating them again, so calling this first changes no bit of what
/// the step computes. `stats` (may be NULL) receives what the evaluation
/// measured (the contact counts, mean forces and overlap; the kinetic
/// energies of the current velocities). On error (`DEM2D_STATUS_OVERLAP_TOO_LARGE`,
/// `DEM2D_STATUS_NON_FINITE_STATE`, `DEM2D_STATUS_CAPACITY_EXCEEDED`, ...)
/// nothing is written and the scene is as before the call.
///
/// Handle calls: the scene stays owned by whoever created it; every other
/// pointer is borrowed for the call only. A NULL scene gives
/// `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable). Not thread-safe on one
/// scene; distinct scenes may be used from distinct threads.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_compute_forces(
    scene: *mut dem2d_scene,
    stats: *mut dem2d_step_stats,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let st = s.compute_forces()?;
        if !stats.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe { *stats = st.into() };
        }
        Ok(())
    })
}
