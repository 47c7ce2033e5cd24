//! Walls of a `dem2d_scene`: adding and driving them, reading them back,
//! their forces and contacts, and the stresses they give.

use super::boundary::{disjoint, guard, out, range, slice_mut};
use super::scene::{dem2d_scene, handle, handle_ref};
use super::types::rows;
use crate::geom::Vec2;
use crate::status::{Result, Status};
use crate::wall::Wall;

/// A wall of a scene, as `dem2d_scene_get_walls` reads it back: a line
/// (`length` is `INFINITY`) or a segment from `point` to `end`.
///
/// A wall is one-sided: a disk touches it from the side `normal` points
/// to. A segment's normal is to the left of `point -> end`, so a polygon
/// whose vertices are listed counter-clockwise faces inward; beyond its
/// ends a segment touches with its end points (end caps). A line moves at
/// `velocity`; a segment's ends move at `velocity` and `end_velocity` (it
/// may translate, turn and stretch), and the step moves the walls. The
/// disks do not push the walls: their forces are recorded only.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct dem2d_wall {
    /// A point of the line, or the first end of a segment (length).
    pub point: [f64; 2],
    /// The second end of a segment (length); equal to `point` for a line.
    pub end: [f64; 2],
    /// Unit normal into the domain (for a segment, to the left of
    /// `point -> end`).
    pub normal: [f64; 2],
    /// Velocity of the line, or of the first end of a segment
    /// (length / time).
    pub velocity: [f64; 2],
    /// Velocity of the second end of a segment (length / time); equal to
    /// `velocity` for a line.
    pub end_velocity: [f64; 2],
    /// Length of a segment, `|end - point|` (length); `INFINITY` for a
    /// line (the test `isinf(length)` tells a line from a segment).
    pub length: f64,
}

impl From<&Wall> for dem2d_wall {
    fn from(w: &Wall) -> Self {
        let v = |p: Vec2| [p.x, p.y];
        let seg = w.is_segment();
        dem2d_wall {
            point: v(w.point),
            end: v(if seg { w.end } else { w.point }),
            normal: v(w.normal),
            velocity: v(w.velocity),
            end_velocity: v(if seg { w.end_velocity } else { w.velocity }),
            length: w.length,
        }
    }
}

/// Writes a new wall's index through `index` (NULL allowed).
///
/// Caller's obligations:
/// A non-null `index` must be valid for a write of a `uint32_t`.
unsafe fn added(k: usize, index: *mut u32) -> Result<()> {
    let k = u32::try_from(k).map_err(|_| Status::CapacityExceeded)?;
    if !index.is_null() {
        // SAFETY: non-null, borrowed for the call.
        unsafe { *index = k };
    }
    Ok(())
}

/// Adds a fixed infinite line wall through `(x, y)` with normal
/// `(nx, ny)`, which points into the domain (normalised here; it need not
/// be a unit vector). `*index` receives the wall's index (0, 1, 2, ... in
/// the order walls are added, shared with segments; `index` may be NULL).
/// Set its velocity with `dem2d_scene_set_wall_velocity`.
///
/// Errors (scene unchanged, `*index` not written): a non-finite value
/// `DEM2D_STATUS_NON_FINITE_INPUT`; a zero normal
/// `DEM2D_STATUS_INVALID_ARGUMENT`; a scene that already holds its largest
/// number of walls (8 for a scene made from a `dem2d_scene_config`)
/// `DEM2D_STATUS_CAPACITY_EXCEEDED`.
///
/// Handle calls: the scene stays owned by whoever created it; every other
/// pointer is borrowed for the call only. A NULL scene gives
/// `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable); on any error nothing
/// is written. Not thread-safe on one scene; distinct scenes may be used
/// from distinct threads.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_add_line_wall(
    scene: *mut dem2d_scene,
    x: f64,
    y: f64,
    nx: f64,
    ny: f64,
    index: *mut u32,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let k = s.add_wall(Wall::new(Vec2::new(x, y), Vec2::new(nx, ny))?)?;
        // SAFETY: a non-null `index` lends one uint32_t.
        unsafe { added(k, index) }
    })
}

/// Adds a fixed segment wall from `(ax, ay)` to `(bx, by)`, with end caps;
/// its normal is to the left of `a -> b`, so the sides of a polygon listed
/// counter-clockwise face inward. `*index` receives the wall's index (0,
/// 1, 2, ... in the order walls are added, shared with lines; `index` may
/// be NULL). Drive it with `dem2d_scene_set_wall_velocity` (a translation)
/// or `dem2d_scene_set_wall_end_velocities`.
///
/// Errors (scene unchanged, `*index` not written): a non-finite value
/// `DEM2D_STATUS_NON_FINITE_INPUT`; ends that coincide
/// `DEM2D_STATUS_INVALID_ARGUMENT`; a scene that already holds its largest
/// number of walls (8 for a scene made from a `dem2d_scene_config`)
/// `DEM2D_STATUS_CAPACITY_EXCEEDED`.
///
/// Handle calls: the scene stays owned by whoever created it; every other
/// pointer is borrowed for the call only. A NULL scene gives
/// `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable); on any error nothing
/// is written. Not thread-safe on one scene; distinct scenes may be used
/// from distinct threads.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call; a scene pointer
/// must come from `dem2d_scene_new` or `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_add_segment_wall(
    scene: *mut dem2d_scene,
    ax: f64,
    ay: f64,
    bx: f64,
    by: f64,
    index: *mut u32,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        let k = s.add_wall(Wall::segment(Vec2::new(ax, ay), Vec2::new(bx, by))?)?;
        // SAFETY: a non-null `index` lends one uint32_t.
        unsafe { added(k, index) }
    })
}

/// Sets the velocity `(vx, vy)` (length / time) of wall `wall`: a line's,
/// or both ends' of a segment (a translation). The walls move with the
/// following steps.
///
/// Errors (scene unchanged): an unknown wall
/// `DEM2D_STATUS_INDEX_OUT_OF_RANGE`; a non-finite value
/// `DEM2D_STATUS_NON_FINITE_INPUT`.
///
/// Handle calls: the scene stays owned by whoever created it. A NULL scene
/// gives `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable); on any error nothing
/// changes. Not thread-safe on one scene; distinct scenes may be used from
/// distinct threads.
///
/// Caller's obligations:
/// A scene pointer must come from `dem2d_scene_new` or
/// `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_set_wall_velocity(
    scene: *mut dem2d_scene,
    wall: u32,
    vx: f64,
    vy: f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        s.set_wall_velocity(wall as usize, Vec2::new(vx, vy))
    })
}

/// Sets the velocities (length / time) of a segment wall's first end
/// (`point`), `(ax, ay)`, and second end (`end`), `(bx, by)`: the segment
/// then translates, turns and stretches, the velocity of a point of it
/// interpolated linearly between its ends (the sides of a polygon whose
/// vertices follow a homogeneous deformation). A line takes only equal
/// velocities (then as `dem2d_scene_set_wall_velocity`). A step whose
/// motion would make a segment's ends meet fails with
/// `DEM2D_STATUS_DEGENERATE_CELL` (scene restored).
///
/// Errors (scene unchanged): an unknown wall
/// `DEM2D_STATUS_INDEX_OUT_OF_RANGE`; a non-finite value
/// `DEM2D_STATUS_NON_FINITE_INPUT`; a line given two different velocities
/// `DEM2D_STATUS_INVALID_ARGUMENT`.
///
/// Handle calls: the scene stays owned by whoever created it. A NULL scene
/// gives `DEM2D_STATUS_NULL_POINTER`, a released or never-initialised one
/// `DEM2D_STATUS_INVALID_HANDLE` (where detectable); on any error nothing
/// changes. Not thread-safe on one scene; distinct scenes may be used from
/// distinct threads.
///
/// Caller's obligations:
/// A scene pointer must come from `dem2d_scene_new` or
/// `dem2d_scene_init_in`.
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_set_wall_end_velocities(
    scene: *mut dem2d_scene,
    wall: u32,
    ax: f64,
    ay: f64,
    bx: f64,
    by: f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract.
        let s = unsafe { handle(scene)? };
        s.set_wall_end_velocities(wall as usize, Vec2::new(ax, ay), Vec2::new(bx, by))
    })
}

/// Number of walls, into `*n_walls`.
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
pub unsafe extern "C" fn dem2d_scene_wall_count(
    scene: *const dem2d_scene,
    n_walls: *mut usize,
) -> Status {
    guard(|| {
        // SAFETY: handle and out-pointer contracts.
        unsafe {
            let s = handle_ref(scene)?;
            *out(n_walls)? = s.walls().len();
        }
        Ok(())
    })
}

/// Copies the walls as they are now (moved by the steps so far) into
/// `walls`, in index order; `len` must be exactly the number of walls
/// (`dem2d_scene_wall_count`; `DEM2D_STATUS_LENGTH_MISMATCH` otherwise,
/// nothing written). `{NULL, 0}` is accepted for a scene without walls.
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
pub unsafe extern "C" fn dem2d_scene_get_walls(
    scene: *const dem2d_scene,
    walls: *mut dem2d_wall,
    len: usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; the caller lends `len` structs.
        let s = unsafe { handle_ref(scene)? };
        let dst = unsafe { slice_mut(walls, len)? };
        if dst.len() != s.walls().len() {
            return Err(Status::LengthMismatch);
        }
        for (d, w) in dst.iter_mut().zip(s.walls()) {
            *d = w.into();
        }
        Ok(())
    })
}

/// Copies the net contact force the disks exert on each wall in the last
/// step (force; zero before the first step) into `f` as `fx0, fy0, fx1,
/// fy1, ...` in wall order; `len` must be exactly `2 * n_walls`
/// (`DEM2D_STATUS_LENGTH_MISMATCH` otherwise; nothing written). The force
/// is recorded only: walls move at their set velocities whatever it is.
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
pub unsafe extern "C" fn dem2d_scene_get_wall_forces(
    scene: *const dem2d_scene,
    f: *mut f64,
    len: usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; the caller lends `len` doubles.
        let s = unsafe { handle_ref(scene)? };
        let dst = unsafe { slice_mut(f, len)? };
        let forces = s.wall_forces();
        if Some(dst.len()) != forces.len().checked_mul(2) {
            return Err(Status::LengthMismatch);
        }
        for (d, v) in dst.chunks_exact_mut(2).zip(forces) {
            d[0] = v.x;
            d[1] = v.y;
        }
        Ok(())
    })
}

/// Copies the touching disk-wall contacts of the last step's force
/// evaluation (none before the first step), in the scene's order of wall
/// pairs: `disks` gets each contact's disk id (as `dem2d_scene_add_disk`
/// gave it), `walls` its wall index, `points` `2 n` values, the contact
/// point `(x, y)` (the middle of the overlap), `normals` `2 n` values, the
/// unit normal from the wall towards the disk's centre, and `forces` `2 n`
/// values, the force `(fx, fy)` of the wall on the disk (the disk's on the
/// wall is its opposite). `capacity` is the number of contacts each array
/// holds (`disks` and `walls` `capacity` values, the others `2 capacity`).
/// `*n_contacts` always receives the count once the arguments are valid;
/// when it exceeds `capacity` the call returns
/// `DEM2D_STATUS_BUFFER_TOO_SMALL` and writes nothing else (a size query:
/// NULL arrays with capacity 0). The arrays must not overlap
/// (`DEM2D_STATUS_INVALID_ARGUMENT`, nothing written).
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
#[allow(clippy::too_many_arguments)]
#[no_mangle]
pub unsafe extern "C" fn dem2d_scene_get_wall_contacts(
    scene: *const dem2d_scene,
    disks: *mut u32,
    walls: *mut u32,
    points: *mut f64,
    normals: *mut f64,
    forces: *mut f64,
    capacity: usize,
    n_contacts: *mut usize,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; a non-null `n_contacts` lends one size_t.
        let s = unsafe { handle_ref(scene)? };
        let count = unsafe { out(n_contacts)? };
        let two = capacity.checked_mul(2).ok_or(Status::InvalidArgument)?;
        // SAFETY: the caller lends `capacity` or `2 capacity` values in
        // each array; they are checked disjoint before any is written.
        let (d, w, p, n, f) = unsafe {
            (
                slice_mut(disks, capacity)?,
                slice_mut(walls, capacity)?,
                slice_mut(points, two)?,
                slice_mut(normals, two)?,
                slice_mut(forces, two)?,
            )
        };
        let counted = (count as *mut usize as usize, core::mem::size_of::<usize>());
        disjoint(
            &[range(d), range(w), range(p), range(n), range(f), counted],
            &[],
        )?;
        let touching = s.wall_touches().count();
        *count = touching;
        if touching > capacity {
            return Err(Status::BufferTooSmall);
        }
        let ids = s.ids();
        for (k, t) in s.wall_touches().enumerate() {
            d[k] = ids[t.disk];
            w[k] = t.wall as u32;
            p[2 * k] = t.point.x;
            p[2 * k + 1] = t.point.y;
            n[2 * k] = t.normal.x;
            n[2 * k + 1] = t.normal.y;
            f[2 * k] = t.force.x;
            f[2 * k + 1] = t.force.y;
        }
        Ok(())
    })
}

/// An area for the stresses: finite and positive.
fn area_of(area: f64) -> Result<f64> {
    if !area.is_finite() {
        return Err(Status::NonFiniteInput);
    }
    if area <= 0.0 {
        return Err(Status::NonPositiveValue);
    }
    Ok(area)
}

/// The average stress from the wall contacts of the last step over a
/// domain of `area` (length^2; the volume is `area * thickness`), row-major
/// into `sigma[4]`, tension positive (force / length^2): `sigma = (1 / V)
/// sum (x_c - o) (x) f_c` over the touching wall contacts, `x_c` the
/// contact point, `f_c` the wall's force on the disk, `o = (origin_x,
/// origin_y)`. For walls that enclose the disks in static equilibrium
/// without gravity the forces sum to zero, the origin drops out and this
/// equals `dem2d_scene_stress_in_area` over the same area.
///
/// Errors (nothing written): a non-finite origin or area
/// `DEM2D_STATUS_NON_FINITE_INPUT`; an area <= 0
/// `DEM2D_STATUS_NON_POSITIVE_VALUE`; a stress that is not finite (an area
/// so small that it overflows) `DEM2D_STATUS_NON_FINITE_STATE`.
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
pub unsafe extern "C" fn dem2d_scene_wall_stress(
    scene: *const dem2d_scene,
    origin_x: f64,
    origin_y: f64,
    area: f64,
    sigma: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; the caller lends 4 doubles.
        let s = unsafe { handle_ref(scene)? };
        let dst = unsafe { slice_mut(sigma, 4)? };
        if !(origin_x.is_finite() && origin_y.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        let m = s.wall_stress(Vec2::new(origin_x, origin_y), area_of(area)?);
        let m = rows(&m);
        if !m.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteState);
        }
        dst.copy_from_slice(&m);
        Ok(())
    })
}

/// The average stress from every contact of the last step (Love-Weber)
/// over a domain of `area` that the walls enclose (length^2; the volume is
/// `area * thickness`), row-major into `sigma[4]`, tension positive
/// (force / length^2): the disk-disk terms of `dem2d_scene_stress` and, for
/// each wall contact, `-(x_i - x_c) (x) f_c` (from the contact point to the
/// disk's centre, counted once); no kinetic term.
///
/// Errors (nothing written): a non-finite area
/// `DEM2D_STATUS_NON_FINITE_INPUT`; an area <= 0
/// `DEM2D_STATUS_NON_POSITIVE_VALUE`; a stress that is not finite (an area
/// so small that it overflows) `DEM2D_STATUS_NON_FINITE_STATE`.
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
pub unsafe extern "C" fn dem2d_scene_stress_in_area(
    scene: *const dem2d_scene,
    area: f64,
    sigma: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: handle contract; the caller lends 4 doubles.
        let s = unsafe { handle_ref(scene)? };
        let dst = unsafe { slice_mut(sigma, 4)? };
        let m = s.stress_in_area(area_of(area)?);
        let m = rows(&m);
        if !m.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteState);
        }
        dst.copy_from_slice(&m);
        Ok(())
    })
}
