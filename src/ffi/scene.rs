//! The `dem2d_scene` handle: a standalone simulation owned by the library.

use super::boundary::{guard, input, out, slice_mut};
use super::types::{dem2d_contact_law, mat2, rows};
use crate::cell::Cell;
use crate::contact::{Frictionless, LinearCoulomb};
use crate::geom::{Mat2, Vec2};
use crate::integrate::{Damping, Integrator};
use crate::scene::{Capacities, ContactModel, Disk, Scene, StepParams, StepStats};
use crate::status::{Result, Status};

/// Everything a scene is created with. Fill it with
/// `dem2d_scene_config_default` and change what differs.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_scene_config {
    /// Largest number of particles (> 0).
    pub max_particles: usize,
    /// Largest number of listed pairs; 0 picks `6 * max_particles + 64`.
    pub max_pairs: usize,
    /// Cell matrix, row-major `{h11, h12, h21, h22}`; its columns are the
    /// cell vectors (length). For an open domain, the box used for binning.
    pub cell: [f64; 4],
    /// Lower-left corner of the cell (length).
    pub origin: [f64; 2],
    /// `DEM2D_CELL_PERIODIC` (1) for a periodic cell, `DEM2D_CELL_OPEN` (0)
    /// for an open box.
    pub periodic: i32,
    /// Normal stiffness (force / length, > 0).
    pub kn: f64,
    /// Tangential stiffness (force / length, >= 0, finite even when unused);
    /// with `mu = 0` the frictionless law is used and no tangential
    /// history is stored.
    pub kt: f64,
    /// Friction coefficient (>= 0, finite).
    pub mu: f64,
    /// Normal damping ratio in `[0, 1)`.
    pub damping_ratio: f64,
    /// `DEM2D_INTEGRATOR_VELOCITY_VERLET` (0), `_SYMPLECTIC_EULER` (1) or
    /// `_FORWARD_EULER` (2).
    pub integrator: i32,
    /// Local (PFC) damping coefficient in `[0, 1)`.
    pub local_damping: f64,
    /// Global viscous damping rate (1 / time, >= 0).
    pub viscous_damping: f64,
    /// Gravity (length / time^2).
    pub gravity: [f64; 2],
    /// Verlet skin (length, >= 0).
    pub skin: f64,
    /// Disk thickness (length, > 0).
    pub thickness: f64,
}

/// What one step measured.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct dem2d_step_stats {
    /// Touching disk-disk contacts.
    pub contacts: usize,
    /// Touching disk-wall contacts.
    pub wall_contacts: usize,
    /// Mean contact force magnitude (force).
    pub mean_contact_force: f64,
    /// Mean undamped resultant force per particle (force).
    pub mean_unbalanced_force: f64,
    /// Their ratio, the equilibrium criterion.
    pub unbalanced_ratio: f64,
    /// Translational kinetic energy (energy).
    pub kinetic_translational: f64,
    /// Rotational kinetic energy (energy).
    pub kinetic_rotational: f64,
    /// Largest overlap over the smaller radius.
    pub max_overlap_ratio: f64,
    /// 1 when the pair list was rebuilt.
    pub rebuilt: i32,
}

impl From<StepStats> for dem2d_step_stats {
    fn from(s: StepStats) -> Self {
        dem2d_step_stats {
            contacts: s.contacts,
            wall_contacts: s.wall_contacts,
            mean_contact_force: s.mean_contact_force,
            mean_unbalanced_force: s.mean_unbalanced_force,
            unbalanced_ratio: s.unbalanced_ratio,
            kinetic_translational: s.kinetic_translational,
            kinetic_rotational: s.kinetic_rotational,
            max_overlap_ratio: s.max_overlap_ratio,
            rebuilt: s.rebuilt as i32,
        }
    }
}

const MAGIC: u64 = 0x6465_6d32_645f_7363; // "dem2d_sc"

/// An opaque simulation handle. Create with `dem2d_scene_new` (library
/// memory) or `dem2d_scene_init_in` (caller memory); release with
/// `dem2d_scene_free`.
pub struct dem2d_scene {
    magic: u64,
    /// True when the handle was allocated by `dem2d_scene_new`.
    owned: bool,
    scene: Scene<'static>,
}

const _: () = assert!(core::mem::align_of::<dem2d_scene>() <= 8);

/// Bytes of the handle at the start of a caller buffer, rounded up to 8.
const HANDLE_BYTES: usize = core::mem::size_of::<dem2d_scene>().div_ceil(8) * 8;

impl dem2d_scene_config {
    pub(super) fn to_rust(self) -> Result<(Capacities, StepParams, Cell)> {
        if self.max_particles == 0 {
            return Err(Status::InvalidArgument);
        }
        let mut caps = Capacities::for_particles(self.max_particles);
        if self.max_pairs > 0 {
            caps.pairs = self.max_pairs;
        }
        // Both friction fields are checked, also when `mu = 0` leaves `kt`
        // unused: a negative or non-finite value is a mistake either way.
        if !(self.mu.is_finite() && self.kt.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        if self.mu < 0.0 || self.kt < 0.0 {
            return Err(Status::InvalidArgument);
        }
        let model = if self.mu > 0.0 {
            ContactModel::LinearCoulomb(LinearCoulomb {
                kn: self.kn,
                kt: self.kt,
                mu: self.mu,
                damping_ratio: self.damping_ratio,
            })
        } else {
            ContactModel::Frictionless(Frictionless {
                kn: self.kn,
                damping_ratio: self.damping_ratio,
            })
        };
        let mut p = StepParams::new(model);
        p.integrator = Integrator::from_raw(self.integrator)?;
        p.damping = Damping {
            local: self.local_damping,
            viscous: self.viscous_damping,
        };
        p.gravity = Vec2::new(self.gravity[0], self.gravity[1]);
        p.skin = self.skin;
        p.thickness = self.thickness;
        p.validate()?;
        let c = self.cell;
        let cell = Cell {
            h: Mat2::new(c[0], c[1], c[2], c[3]),
            origin: Vec2::new(self.origin[0], self.origin[1]),
            l: Mat2::zeros(),
            periodic: match self.periodic {
                0 => false,
                1 => true,
                _ => return Err(Status::InvalidArgument),
            },
        };
        cell.validate()?;
        Ok((caps, p, cell))
    }
}

/// Fills `config` with defaults: the papers' contact model (kn = kt = 1e6,
/// mu = 0.5, no damping), velocity Verlet, a periodic unit cell, skin 0,
/// thickness 1, `max_particles = 0` (which the caller must set).
///
/// Ownership: `config` is borrowed for the call. NULL gives
/// `DEM2D_STATUS_NULL_POINTER`. Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_config_default(config: *mut dem2d_scene_config) -> Status {
    guard(|| {
        // SAFETY: checked non-null by `out`.
        let c = unsafe { out(config)? };
        *c = dem2d_scene_config {
            max_particles: 0,
            max_pairs: 0,
            cell: [1.0, 0.0, 0.0, 1.0],
            origin: [0.0, 0.0],
            periodic: 1,
            kn: 1.0e6,
            kt: 1.0e6,
            mu: 0.5,
            damping_ratio: 0.0,
            integrator: 0,
            local_damping: 0.0,
            viscous_damping: 0.0,
            gravity: [0.0, 0.0],
            skin: 0.0,
            thickness: 1.0,
        };
        Ok(())
    })
}

/// Creates a scene; all its storage is allocated here, once.
///
/// Ownership: `config` is borrowed for the call; on success `*scene`
/// receives a handle the caller owns and must release with
/// `dem2d_scene_free`. On error `*scene` is not written. NULL pointers give
/// `DEM2D_STATUS_NULL_POINTER`; invalid fields their own codes.
/// Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[cfg(feature = "alloc")]
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_new(
    config: *const dem2d_scene_config,
    scene: *mut *mut dem2d_scene,
) -> Status {
    guard(|| {
        // SAFETY: checked non-null.
        let cfg = unsafe { *input(config)? };
        // SAFETY: checked non-null.
        let dst = unsafe { out(scene)? };
        let (caps, p, cell) = cfg.to_rust()?;
        let s = Scene::new(caps, p, cell)?;
        let b = alloc::boxed::Box::new(dem2d_scene {
            magic: MAGIC,
            owned: true,
            scene: s,
        });
        *dst = alloc::boxed::Box::into_raw(b);
        Ok(())
    })
}

/// Releases a scene. For a scene from `dem2d_scene_new` its memory is
/// freed; for one from `dem2d_scene_init_in` the handle is invalidated and
/// the caller may then reuse or free its buffer. NULL is accepted and does
/// nothing. The handle must not be used afterwards (a use of a released
/// handle is detected only while its memory has not been reused:
/// `DEM2D_STATUS_INVALID_HANDLE`; a second release likewise).
/// Not thread-safe on one scene.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_free(scene: *mut dem2d_scene) -> Status {
    guard(|| {
        if scene.is_null() {
            return Ok(());
        }
        // SAFETY: non-null handle per the contract.
        unsafe {
            if (*scene).magic != MAGIC {
                return Err(Status::InvalidHandle);
            }
            (*scene).magic = 0;
            if (*scene).owned {
                #[cfg(feature = "alloc")]
                drop(alloc::boxed::Box::from_raw(scene));
            } else {
                core::ptr::drop_in_place(&mut (*scene).scene);
            }
        }
        Ok(())
    })
}

/// Bytes a caller buffer must have for `dem2d_scene_init_in` with this
/// configuration, into `*bytes` (the handle and every array of the scene).
///
/// Errors (nothing written): NULL pointers, an invalid configuration (its
/// own code), sizes that overflow (`DEM2D_STATUS_CAPACITY_EXCEEDED`).
/// Ownership: both pointers are borrowed for the call. Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_size_bytes(
    config: *const dem2d_scene_config,
    bytes: *mut usize,
) -> Status {
    guard(|| {
        // SAFETY: checked non-null.
        let cfg = unsafe { *input(config)? };
        let (caps, p, _) = cfg.to_rust()?;
        let n = Scene::size_bytes(&caps, &p)?
            .checked_add(HANDLE_BYTES)
            .ok_or(Status::CapacityExceeded)?;
        // SAFETY: checked non-null.
        unsafe { *out(bytes)? = n };
        Ok(())
    })
}

/// Creates a scene in the caller's buffer: nothing is allocated (this works
/// in builds without an allocator). `buffer` must be 8-byte aligned
/// (`DEM2D_STATUS_MISALIGNED_BUFFER`) and at least `dem2d_scene_size_bytes`
/// long (`DEM2D_STATUS_BUFFER_TOO_SMALL`). On success `*scene` receives a
/// handle that lives inside the buffer.
///
/// Ownership: the caller owns the buffer, which is borrowed from this call
/// until `dem2d_scene_free` on the handle: it must not be freed, moved or
/// written meanwhile. `config` is borrowed for the call. On error nothing
/// is written (neither `*scene` nor the buffer). NULL pointers give
/// `DEM2D_STATUS_NULL_POINTER`. Thread-safe (for distinct buffers).
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes: `buffer` for `len` bytes for the life of the
/// scene.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_init_in(
    config: *const dem2d_scene_config,
    buffer: *mut core::ffi::c_void,
    len: usize,
    scene: *mut *mut dem2d_scene,
) -> Status {
    guard(|| {
        // SAFETY: checked non-null.
        let cfg = unsafe { *input(config)? };
        // SAFETY: checked non-null.
        let dst = unsafe { out(scene)? };
        if buffer.is_null() {
            return Err(Status::NullPointer);
        }
        if (buffer as usize) % 8 != 0 {
            return Err(Status::MisalignedBuffer);
        }
        let (caps, p, cell) = cfg.to_rust()?;
        let need = Scene::size_bytes(&caps, &p)?
            .checked_add(HANDLE_BYTES)
            .ok_or(Status::CapacityExceeded)?;
        if len < need {
            return Err(Status::BufferTooSmall);
        }
        let base = buffer as *mut u8;
        // SAFETY: the caller lends `len >= HANDLE_BYTES` bytes for the life
        // of the scene (the `'static` here is that contract); the arrays
        // start after the handle and do not overlap it.
        let rest: &'static mut [u8] =
            unsafe { core::slice::from_raw_parts_mut(base.add(HANDLE_BYTES), len - HANDLE_BYTES) };
        let s = Scene::init_in(rest, caps, p, cell)?;
        let h = base as *mut dem2d_scene;
        // SAFETY: aligned (checked, and the handle's alignment is <= 8),
        // inside the buffer, not overlapping `rest`.
        unsafe {
            h.write(dem2d_scene {
                magic: MAGIC,
                owned: false,
                scene: s,
            })
        };
        *dst = h;
        Ok(())
    })
}

/// A live handle, or `InvalidHandle` / `NullPointer`.
///
/// Caller's obligations:
/// A non-null `s` must point to a handle from `dem2d_scene_new` or
/// `dem2d_scene_init_in` (released or not), not used elsewhere meanwhile.
pub(super) unsafe fn handle<'a>(s: *mut dem2d_scene) -> Result<&'a mut Scene<'static>> {
    // SAFETY: per the callers' contracts, a non-null `s` points to a handle.
    let h = unsafe { s.as_mut().ok_or(Status::NullPointer)? };
    if h.magic != MAGIC {
        return Err(Status::InvalidHandle);
    }
    Ok(&mut h.scene)
}

/// A live handle for a read-only query, or `InvalidHandle` /
/// `NullPointer`.
///
/// Caller's obligations:
/// A non-null `s` must point to a handle from `dem2d_scene_new` or
/// `dem2d_scene_init_in` (released or not), not written meanwhile.
pub(super) unsafe fn handle_ref<'a>(s: *const dem2d_scene) -> Result<&'a Scene<'static>> {
    // SAFETY: per the callers' contracts, a non-null `s` points to a handle.
    let h = unsafe { s.as_ref().ok_or(Status::NullPointer)? };
    if h.magic != MAGIC {
        return Err(Status::InvalidHandle);
    }
    Ok(&h.scene)
}

/// Adds a disk at rest at `(x, y)` with `radius` and `density`; `*id`
/// receives its identifier (0, 1, 2, ... in insertion order; `id` may be
/// NULL). Its mass is `m = density * pi * radius^2 * thickness` (the
/// configuration's `thickness`: `density` is per volume) and its moment of
/// inertia `m * radius^2 / 2`, a uniform disk's. In a periodic cell the
/// position is wrapped into the cell here (the scene reports the wrapped
/// position). Non-finite values: `DEM2D_STATUS_NON_FINITE_INPUT`; radius
/// or density <= 0: `DEM2D_STATUS_NON_POSITIVE_VALUE`; a mass or moment of
/// inertia that underflows to 0 or overflows, or a position more than
/// 2^20 cell lengths from a periodic cell: `DEM2D_STATUS_INVALID_ARGUMENT`;
/// a full scene: `DEM2D_STATUS_CAPACITY_EXCEEDED` (scene unchanged). Not
/// thread-safe on one scene.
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
pub unsafe extern "C" fn dem2d_scene_add_disk(
    scene: *mut dem2d_scene,
    x: f64,
    y: f64,
    radius: f64,
    density: f64,
    id: *mut u32,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let k = s.add_disk(&Disk::at_rest(Vec2::new(x, y), radius, density))?;
        if !id.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe { *id = k };
        }
        Ok(())
    })
}

/// Number of particles, into `*len`. Not thread-safe on one scene.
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
pub unsafe extern "C" fn dem2d_scene_len(scene: *const dem2d_scene, len: *mut usize) -> Status {
    guard(|| {
        // SAFETY: handle and out-pointer contracts.
        unsafe {
            let s = handle_ref(scene)?;
            *out(len)? = s.len();
        }
        Ok(())
    })
}

/// Sets the velocity `(vx, vy)` and spin `omega` of particle `id`.
/// Unknown id: `DEM2D_STATUS_INDEX_OUT_OF_RANGE`.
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
pub unsafe extern "C" fn dem2d_scene_set_motion(
    scene: *mut dem2d_scene,
    id: u32,
    vx: f64,
    vy: f64,
    omega: f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let k = s
            .ids()
            .iter()
            .position(|&i| i == id)
            .ok_or(Status::IndexOutOfRange)?;
        s.set_motion(k, Vec2::new(vx, vy), omega)
    })
}

/// Advances the scene by `dt`; `stats` (may be NULL) receives what the step
/// measured. On error nothing is written and the scene is as before the
/// step, bit for bit: every particle's position, velocity, angle and spin,
/// the cell, the time and the step count. The first step after a change
/// (disks added, motion, cell or parameters set) first evaluates the
/// forces of the current state, which moves nothing; that evaluation
/// (forces, contacts, the internal particle order) stays committed when
/// the step itself then fails. Not thread-safe on one scene.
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
pub unsafe extern "C" fn dem2d_scene_step(
    scene: *mut dem2d_scene,
    dt: f64,
    stats: *mut dem2d_step_stats,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let st = s.step(dt)?;
        if !stats.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe { *stats = st.into() };
        }
        Ok(())
    })
}

/// Advances the scene by up to `steps` steps of `dt` in one call, each a
/// transaction as in `dem2d_scene_step`, and stops at the first step that
/// fails. Only the last step computes the
/// statistics that cost a pass of their own (kinetic energies, unbalanced
/// and mean contact force); the state is bit for bit that of the same
/// steps taken one by one. `done` (may be NULL) receives the number of
/// steps that succeeded, 0 on any error before the first step, and also
/// when a step fails (the scene is then as after those steps, and the
/// means and energies of its last statistics read NaN unless none
/// succeeded); `stats` (may be NULL) receives the last step's statistics
/// on success only.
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
pub unsafe extern "C" fn dem2d_scene_run(
    scene: *mut dem2d_scene,
    dt: f64,
    steps: usize,
    done: *mut usize,
    stats: *mut dem2d_step_stats,
) -> Status {
    guard(|| {
        if !done.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe { *done = 0 };
        }
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let r = s.run(dt, steps);
        if !done.is_null() {
            let k = match r {
                Ok(r) => r.steps,
                Err(e) => e.done,
            };
            // SAFETY: non-null, borrowed for the call.
            unsafe { *done = k };
        }
        let r = r.map_err(|e| e.status)?;
        if !stats.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe { *stats = r.last.into() };
        }
        Ok(())
    })
}

/// The pair (two-disk) critical time step of the scene, for its two
/// smallest masses, into `*dt` (time).
///
/// This is the bound of one isolated contact, not of a packing: a disk with
/// z contacts vibrates faster, and on the hexagonal lattice with kt = kn
/// (every disk spinning the same way) the limit is half this value, so any
/// fraction above about 0.5 of it blows up in a dense packing. For a
/// packing use `dem2d_scene_packing_critical_time_step` (a rigorous bound
/// on the contact network) or `dem2d_scene_packing_stability_limit` (the
/// limit itself); this one suits a scene before its contacts form.
///
/// Infinity for an empty scene. For a scene with disks, a step that is
/// infinite or rounds to zero (extreme masses or stiffness) gives
/// `DEM2D_STATUS_NON_FINITE_STATE`.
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
pub unsafe extern "C" fn dem2d_scene_critical_time_step(
    scene: *const dem2d_scene,
    dt: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: handle and out-pointer contracts.
        unsafe {
            let s = handle_ref(scene)?;
            let d = out(dt)?;
            let step = s.critical_time_step();
            if !(s.is_empty() || step.is_finite() && step > 0.0) {
                return Err(Status::NonFiniteState);
            }
            *d = step;
        }
        Ok(())
    })
}

/// Copies positions into `xy` as `x0, y0, x1, y1, ...` in id order.
/// `len` must be exactly `2 * n` (`DEM2D_STATUS_LENGTH_MISMATCH`
/// otherwise; nothing written). `xy` is borrowed for the call.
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
pub unsafe extern "C" fn dem2d_scene_get_positions(
    scene: *const dem2d_scene,
    xy: *mut f64,
    len: usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle_ref(scene)? };
        // SAFETY: caller lends `len` doubles.
        let dst = unsafe { slice_mut(xy, len)? };
        copy_by_id(s.ids(), s.positions(), dst)
    })
}

/// Copies fluctuating velocities into `v` as `vx0, vy0, ...` in id order;
/// `len` must be `2 * n`.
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
pub unsafe extern "C" fn dem2d_scene_get_velocities(
    scene: *const dem2d_scene,
    v: *mut f64,
    len: usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle_ref(scene)? };
        // SAFETY: caller lends `len` doubles.
        let dst = unsafe { slice_mut(v, len)? };
        copy_by_id(s.ids(), s.velocities(), dst)
    })
}

/// The average contact stress (tension positive), row-major into
/// `sigma[4]`; with `kinetic != 0` the kinetic term is included. It is the
/// stress of the forces last evaluated: before the first step, or after
/// disks were added or moved, call `dem2d_scene_compute_forces` first
/// (otherwise it reads zeros, or the forces of the last step).
/// A stress that is not finite gives `DEM2D_STATUS_NON_FINITE_STATE`
/// (nothing written).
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
pub unsafe extern "C" fn dem2d_scene_stress(
    scene: *const dem2d_scene,
    kinetic: i32,
    sigma: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; caller lends 4 doubles.
        let s = unsafe { handle_ref(scene)? };
        let dst = unsafe { slice_mut(sigma, 4)? };
        let m = s.stress(kinetic != 0);
        let sigma = [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]];
        if !sigma.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteState);
        }
        dst.copy_from_slice(&sigma);
        Ok(())
    })
}

/// Replaces the contact law (the other step parameters are kept). A law
/// with more history per contact than the scene was created with (a
/// frictional law in a scene created frictionless) is refused with
/// `DEM2D_STATUS_CAPACITY_EXCEEDED`; a change of law restarts the contact
/// histories. Errors leave the scene unchanged. `law` is borrowed for the
/// call. Not thread-safe on one scene.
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
pub unsafe extern "C" fn dem2d_scene_set_contact_law(
    scene: *mut dem2d_scene,
    law: *const dem2d_contact_law,
) -> Status {
    guard(|| {
        // SAFETY: handle and input contracts.
        let (s, l) = unsafe { (handle(scene)?, *input(law)?) };
        let mut p = *s.params();
        p.model = l.to_model()?;
        s.set_params(p)
    })
}

/// Sets the cell's velocity gradient `L` from `l[4]`, row-major
/// (`L[p][q] = dv_p / dx_q`, 1 / time): the periodic cell then deforms as
/// `dh/dt = L h` and the particles follow affinely. An open box may not
/// deform (`DEM2D_STATUS_INVALID_ARGUMENT`); NaN or infinity gives
/// `DEM2D_STATUS_NON_FINITE_INPUT`. `l` is borrowed for the call. Not
/// thread-safe on one scene.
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
pub unsafe extern "C" fn dem2d_scene_set_velocity_gradient(
    scene: *mut dem2d_scene,
    l: *const f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; a non-null `l` lends 4 doubles.
        let (s, l) = unsafe { (handle(scene)?, *input(l as *const [f64; 4])?) };
        s.set_velocity_gradient(mat2(&l))
    })
}

/// Copies the current cell matrix `h` (row-major, its columns the cell
/// vectors) into `h[4]`. `h` is borrowed for the call. Not thread-safe on
/// one scene.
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
pub unsafe extern "C" fn dem2d_scene_get_cell(scene: *const dem2d_scene, h: *mut f64) -> Status {
    guard(|| {
        // SAFETY: handle contract; a non-null `h` lends 4 doubles.
        unsafe {
            let s = handle_ref(scene)?;
            *out(h as *mut [f64; 4])? = rows(&s.cell().h);
        }
        Ok(())
    })
}

/// Copies spins (counter-clockwise positive) into `omega` in id order;
/// `len` must be exactly `n` (`DEM2D_STATUS_LENGTH_MISMATCH` otherwise;
/// nothing written). `omega` is borrowed for the call. Not thread-safe on
/// one scene.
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
pub unsafe extern "C" fn dem2d_scene_get_spins(
    scene: *const dem2d_scene,
    omega: *mut f64,
    len: usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; caller lends `len` doubles.
        let s = unsafe { handle_ref(scene)? };
        let dst = unsafe { slice_mut(omega, len)? };
        if dst.len() != s.len() {
            return Err(Status::LengthMismatch);
        }
        for (id, w) in s.ids().iter().zip(s.spins()) {
            dst[*id as usize] = *w;
        }
        Ok(())
    })
}

fn copy_by_id(ids: &[u32], v: &[Vec2], dst: &mut [f64]) -> Result<()> {
    if dst.len() != 2 * v.len() {
        return Err(Status::LengthMismatch);
    }
    for (id, p) in ids.iter().zip(v) {
        let k = *id as usize;
        dst[2 * k] = p.x;
        dst[2 * k + 1] = p.y;
    }
    Ok(())
}

/// Copies the touching contacts (listed pairs whose normal force is
/// positive) in particle ids: `pairs` gets `2 n` ids `(i, j)`, `shifts`
/// `2 n` image shifts (`j` is seen at `x_j + h shift` from `i`), `forces`
/// `2 n` values `(f_n, f_t)`: the force on `j` is `f_n n + f_t t`, with `n`
/// the unit branch vector from `i` to `j` and `t` = `n` turned a quarter
/// turn counter-clockwise (`f_n > 0` pushes apart). `capacity` is the
/// number of contacts each array holds (`2 capacity` values). `*n_contacts`
/// always receives the count; when it exceeds `capacity` the call returns
/// `DEM2D_STATUS_BUFFER_TOO_SMALL` and writes nothing else (a size query:
/// NULL arrays with capacity 0). The arrays are borrowed for the call;
/// they feed `dem2d_voidcell_analyse` directly, with `dem2d_scene_get_positions`
/// for the positions.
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
pub unsafe extern "C" fn dem2d_scene_get_contacts(
    scene: *const dem2d_scene,
    pairs: *mut u32,
    shifts: *mut i32,
    forces: *mut f64,
    capacity: usize,
    n_contacts: *mut usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; a non-null `n_contacts` lends one size_t.
        let s = unsafe { handle_ref(scene)? };
        let count = unsafe { out(n_contacts)? };
        let touching = s.pair_forces().iter().filter(|f| f[0] > 0.0).count();
        let two = capacity.checked_mul(2).ok_or(Status::InvalidArgument)?;
        // SAFETY: the caller lends `2 capacity` values in each array.
        let (p, sh, f) = unsafe {
            (
                slice_mut(pairs, two)?,
                slice_mut(shifts, two)?,
                slice_mut(forces, two)?,
            )
        };
        *count = touching;
        if touching > capacity {
            return Err(Status::BufferTooSmall);
        }
        let ids = s.ids();
        let (list, image) = s.pairs();
        let mut k = 0;
        for ((pair, n), fv) in list.iter().zip(image).zip(s.pair_forces()) {
            if fv[0] <= 0.0 {
                continue;
            }
            p[2 * k] = ids[pair[0] as usize];
            p[2 * k + 1] = ids[pair[1] as usize];
            sh[2 * k] = n[0];
            sh[2 * k + 1] = n[1];
            f[2 * k] = fv[0];
            f[2 * k + 1] = fv[1];
            k += 1;
        }
        Ok(())
    })
}
