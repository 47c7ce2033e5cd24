//! A whole simulation: particles, cell, walls, contact model, integrator,
//! with every array sized once at creation.
//!
//! A scene lives either in a buffer it owns ([`Scene::new`], feature
//! `alloc`) or in a caller's 8-byte aligned buffer ([`Scene::init_in`], no
//! allocation at all; [`Scene::size_bytes`] says how large it must be).
//!
//! # Transactional steps
//! Every array a step changes is double-buffered: the step reads the
//! committed state and writes the next one, and only a step that succeeds
//! swaps them. A step that meets a non-finite value, a capacity overflow or
//! an overlap beyond the limit returns its error with the committed state
//! untouched, bit for bit, so the caller may shrink `dt` and retry. Inside
//! [`Scene::run`] a third buffer holds the next step's drift, which a
//! step's plain kick in a still cell writes ahead and the next step takes
//! unless it rebuilds (in scenes of up to 24 000 disks, where that is
//! faster).
//!
//! # Particle order
//! At each pair-list rebuild the particles are wrapped into the cell and
//! re-ordered along the bins for memory locality. Use [`Scene::ids`] (the
//! identifier given at [`Scene::add_disk`], its insertion index) to follow a
//! particle.

mod access;
mod checkpoint;
mod config;
mod contact_sums;
mod kick_drift;
mod measure;
mod moduli;
mod step;
mod sweeps;
mod walls;

pub use checkpoint::{checkpoint_checksum, CHECKPOINT_MAGIC, CHECKPOINT_VERSION};
pub use config::{Capacities, ContactModel, StepParams};
pub use measure::Momentum;
pub use step::{RunError, RunStats, StepStats};
pub use walls::WallTouch;

use crate::arena::Arena;
use crate::cell::Cell;
use crate::geom::{inverse, Mat2, Real, Shift, Vec2};
use crate::lanes::Lanes;
use crate::status::{Result, Status};
use crate::wall::Wall;

/// Per-particle arrays that change every step.
struct Dynamic<'a> {
    x: &'a mut [Vec2],
    v: &'a mut [Vec2],
    theta: &'a mut [Real],
    omega: &'a mut [Real],
    f: &'a mut [Vec2],
    torque: &'a mut [Real],
}

/// Per-particle arrays that change only when particles are re-ordered.
struct Static<'a> {
    radius: &'a mut [Real],
    inv_mass: &'a mut [Real],
    inv_inertia: &'a mut [Real],
    /// `1 / inv_mass` and `1 / inv_inertia`, kept so that the step divides
    /// nothing per particle.
    mass: &'a mut [Real],
    inertia: &'a mut [Real],
    id: &'a mut [u32],
    x_ref: &'a mut [Vec2],
}

/// A pair list with its histories and recorded forces.
struct PairList<'a> {
    pairs: &'a mut [[u32; 2]],
    shifts: &'a mut [Shift],
    /// The contact law's constant of each pair, set at the rebuild.
    consts: &'a mut [Real],
    len: usize,
}

/// Per-pair values written every step.
struct PairValues<'a> {
    hist: &'a mut [Real],
    force: &'a mut [[Real; 2]],
    wall_hist: &'a mut [Real],
    wall_force: &'a mut [[Real; 2]],
    wall_total: &'a mut [Vec2],
}

/// Wall pairs.
struct WallPairs<'a> {
    pairs: &'a mut [[u32; 2]],
    len: usize,
}

struct Scratch<'a> {
    /// `dt a_old` and `dt alpha_old` of each particle (new order), for the
    /// integrators that need the old acceleration after the drift.
    acc: &'a mut [Vec2],
    acc_w: &'a mut [Real],
    bin: &'a mut [u32],
    counts: &'a mut [u32],
    perm: &'a mut [u32],
    /// Start of each particle's pairs in a new list (`n + 1` entries), for
    /// the history transfer at rebuilds.
    rows: &'a mut [u32],
    /// Squared unbalanced forces (one per particle), whose roots the step
    /// sums apart from the loop that produces them.
    mag2: &'a mut [Real],
}

struct Storage<'a> {
    cur: Dynamic<'a>,
    nxt: Dynamic<'a>,
    /// The next step's drift, written ahead by the steps of a run
    /// ([`kick_drift`]); free otherwise. Empty above
    /// [`kick_drift::MAX_DISKS`] disks.
    ahead: Dynamic<'a>,
    stat: Static<'a>,
    stat_nxt: Static<'a>,
    list: PairList<'a>,
    list_nxt: PairList<'a>,
    vals: PairValues<'a>,
    vals_nxt: PairValues<'a>,
    wpairs: WallPairs<'a>,
    wpairs_nxt: WallPairs<'a>,
    walls: &'a mut [Wall],
    walls_nxt: &'a mut [Wall],
    wall_ref: &'a mut [Wall],
    scratch: Scratch<'a>,
}

fn dynamic<'a>(a: &mut Arena<'a>, n: usize) -> Result<Dynamic<'a>> {
    Ok(Dynamic {
        x: a.take(n)?,
        v: a.take(n)?,
        theta: a.take(n)?,
        omega: a.take(n)?,
        f: a.take(n)?,
        torque: a.take(n)?,
    })
}

fn statics<'a>(a: &mut Arena<'a>, n: usize) -> Result<Static<'a>> {
    Ok(Static {
        radius: a.take(n)?,
        inv_mass: a.take(n)?,
        inv_inertia: a.take(n)?,
        mass: a.take(n)?,
        inertia: a.take(n)?,
        id: a.take(n)?,
        x_ref: a.take(n)?,
    })
}

fn pair_values<'a>(a: &mut Arena<'a>, c: &Capacities, hl: usize) -> Result<PairValues<'a>> {
    Ok(PairValues {
        hist: a.take(c.pairs.checked_mul(hl).ok_or(Status::CapacityExceeded)?)?,
        force: a.take(c.pairs)?,
        wall_hist: a.take(
            c.wall_pairs
                .checked_mul(hl)
                .ok_or(Status::CapacityExceeded)?,
        )?,
        wall_force: a.take(c.wall_pairs)?,
        wall_total: a.take(c.walls)?,
    })
}

fn layout<'a>(a: &mut Arena<'a>, c: &Capacities, hl: usize) -> Result<Storage<'a>> {
    let n = c.particles;
    Ok(Storage {
        cur: dynamic(a, n)?,
        nxt: dynamic(a, n)?,
        ahead: dynamic(a, if n <= kick_drift::MAX_DISKS { n } else { 0 })?,
        stat: statics(a, n)?,
        stat_nxt: statics(a, n)?,
        list: PairList {
            pairs: a.take(c.pairs)?,
            shifts: a.take(c.pairs)?,
            consts: a.take(c.pairs)?,
            len: 0,
        },
        list_nxt: PairList {
            pairs: a.take(c.pairs)?,
            shifts: a.take(c.pairs)?,
            consts: a.take(c.pairs)?,
            len: 0,
        },
        vals: pair_values(a, c, hl)?,
        vals_nxt: pair_values(a, c, hl)?,
        wpairs: WallPairs {
            pairs: a.take(c.wall_pairs)?,
            len: 0,
        },
        wpairs_nxt: WallPairs {
            pairs: a.take(c.wall_pairs)?,
            len: 0,
        },
        walls: a.take(c.walls)?,
        walls_nxt: a.take(c.walls)?,
        wall_ref: a.take(c.walls)?,
        scratch: Scratch {
            acc: a.take(n)?,
            acc_w: a.take(n)?,
            bin: a.take(n)?,
            counts: a.take(
                c.bins
                    .max(9)
                    .checked_add(1)
                    .ok_or(Status::CapacityExceeded)?,
            )?,
            perm: a.take(n)?,
            rows: a.take(n.checked_add(1).ok_or(Status::CapacityExceeded)?)?,
            mag2: a.take(n)?,
        },
    })
}

/// A disk as the caller describes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Position (length).
    pub x: Vec2,
    /// Radius (length, > 0).
    pub radius: Real,
    /// Density (mass / length^3, > 0); mass is `density pi r^2 thickness`.
    pub density: Real,
    /// Initial velocity (length / time), the part beyond the cell's affine
    /// field.
    pub v: Vec2,
    /// Initial spin, counter-clockwise positive (1 / time).
    pub omega: Real,
}

impl Disk {
    /// A disk at rest.
    pub fn at_rest(x: Vec2, radius: Real, density: Real) -> Disk {
        Disk {
            x,
            radius,
            density,
            v: Vec2::zeros(),
            omega: 0.0,
        }
    }
}

#[cfg(feature = "alloc")]
struct Owned {
    ptr: *mut u64,
    words: usize,
}

/// A DEM scene. See the module documentation.
pub struct Scene<'a> {
    s: Storage<'a>,
    caps: Capacities,
    hist_len: usize,
    params: StepParams,
    cell: Cell,
    h_ref: Mat2,
    n: usize,
    n_walls: usize,
    time: Real,
    steps: u64,
    forces_valid: bool,
    list_valid: bool,
    // Bounds maintained by the last committed step, for the rebuild test.
    delta_bound: Real,
    v_max: Real,
    a_max: Real,
    wall_shift: Real,
    r_max: Real,
    last: StepStats,
    /// The stability check of the step ([`Scene::set_stability_check`]).
    stability: step::StabilityCheck,
    /// The pair loop's width for roots and normals (the processor's, found
    /// when the scene is made; every width gives the same bits).
    lanes: Lanes,
    #[cfg(feature = "alloc")]
    owned: Option<Owned>,
}

impl<'a> Scene<'a> {
    /// How far from a periodic cell, in cell lengths (scaled coordinates),
    /// [`Scene::add_disk`] accepts a position: `2^20`, so that the integer
    /// image shift of the wrap is exact and the wrapped position keeps all
    /// but 20 bits of its precision.
    pub const MAX_CELLS_AWAY: Real = (1u32 << 20) as Real;

    /// Bytes a caller buffer must have for [`Scene::init_in`].
    /// `CapacityExceeded` for more particles than [`Scene::init_in`] takes
    /// (`u32::MAX / 2`) or a size that overflows `usize`.
    pub fn size_bytes(caps: &Capacities, params: &StepParams) -> Result<usize> {
        if caps.particles > u32::MAX as usize / 2 {
            return Err(Status::CapacityExceeded);
        }
        let mut a = Arena::counting();
        layout(&mut a, caps, params.model.history_len())?;
        Ok(a.used())
    }

    /// A scene in the caller's buffer (8-byte aligned, at least
    /// [`Scene::size_bytes`] long). Nothing is allocated; the buffer is
    /// borrowed for the life of the scene.
    pub fn init_in(
        buf: &'a mut [u8],
        caps: Capacities,
        params: StepParams,
        cell: Cell,
    ) -> Result<Scene<'a>> {
        params.validate()?;
        cell.validate()?;
        if caps.particles > u32::MAX as usize / 2 {
            return Err(Status::CapacityExceeded);
        }
        let need = Scene::size_bytes(&caps, &params)?;
        if buf.len() < need {
            return Err(Status::BufferTooSmall);
        }
        let mut a = Arena::new(buf)?;
        let s = layout(&mut a, &caps, params.model.history_len())?;
        Ok(Scene {
            s,
            caps,
            hist_len: params.model.history_len(),
            params,
            cell,
            h_ref: cell.h,
            n: 0,
            n_walls: 0,
            time: 0.0,
            steps: 0,
            forces_valid: false,
            list_valid: false,
            delta_bound: 0.0,
            v_max: 0.0,
            a_max: 0.0,
            wall_shift: 0.0,
            r_max: 0.0,
            last: StepStats::default(),
            stability: step::StabilityCheck::new(),
            lanes: Lanes::detect(),
            #[cfg(feature = "alloc")]
            owned: None,
        })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when the scene has no particles.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The capacities fixed at creation.
    pub fn capacities(&self) -> &Capacities {
        &self.caps
    }

    /// Adds a disk; returns its identifier (the insertion index).
    /// Refuses non-finite values, non-positive radius or density, and a full
    /// scene ([`Status::CapacityExceeded`], scene unchanged).
    ///
    /// In a periodic cell the position is wrapped into the cell here (the
    /// scene stores and reports the wrapped position), so that no later
    /// step changes it by wrapping; a position more than
    /// [`Scene::MAX_CELLS_AWAY`] cell lengths from the cell is refused with
    /// [`Status::InvalidArgument`]. A radius and density whose mass or
    /// moment of inertia (or their inverses) underflow to zero or overflow
    /// give [`Status::InvalidArgument`].
    pub fn add_disk(&mut self, d: &Disk) -> Result<u32> {
        let vals = [d.x.x, d.x.y, d.radius, d.density, d.v.x, d.v.y, d.omega];
        if !vals.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        if d.radius <= 0.0 || d.density <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        if self.n == self.caps.particles {
            return Err(Status::CapacityExceeded);
        }
        let k = self.n;
        let mass = d.density * core::f64::consts::PI * d.radius * d.radius * self.params.thickness;
        let inertia = 0.5 * mass * d.radius * d.radius;
        let usable = |m: Real| m.is_finite() && m > 0.0 && (1.0 / m).is_finite();
        if !(usable(mass) && usable(inertia)) {
            return Err(Status::InvalidArgument);
        }
        let x = if self.cell.periodic {
            let h_inv = inverse(&self.cell.h).ok_or(Status::DegenerateCell)?;
            let s = h_inv * (d.x - self.cell.origin);
            if !(s.x.abs() <= Self::MAX_CELLS_AWAY && s.y.abs() <= Self::MAX_CELLS_AWAY) {
                return Err(Status::InvalidArgument);
            }
            // Wrapped until the wrap leaves it in place: a shift can round
            // onto the far edge of the cell, which the next wrap (the
            // first rebuild's) would move again.
            let mut x = self.cell.wrap(&h_inv, d.x).0;
            for _ in 0..4 {
                let (y, m) = self.cell.wrap(&h_inv, x);
                if m == [0, 0] {
                    break;
                }
                x = y;
            }
            if self.cell.wrap(&h_inv, x).1 != [0, 0] {
                return Err(Status::InvalidArgument);
            }
            x
        } else {
            d.x
        };
        let c = &mut self.s.cur;
        c.x[k] = x;
        c.v[k] = d.v;
        c.theta[k] = 0.0;
        c.omega[k] = d.omega;
        c.f[k] = Vec2::zeros();
        c.torque[k] = 0.0;
        let st = &mut self.s.stat;
        st.radius[k] = d.radius;
        st.inv_mass[k] = 1.0 / mass;
        st.inv_inertia[k] = 2.0 / (mass * d.radius * d.radius);
        st.mass[k] = 1.0 / st.inv_mass[k];
        st.inertia[k] = 1.0 / st.inv_inertia[k];
        st.id[k] = k as u32;
        st.x_ref[k] = x;
        self.n += 1;
        self.r_max = self.r_max.max(d.radius);
        self.invalidate();
        Ok(k as u32)
    }

    fn invalidate(&mut self) {
        self.forces_valid = false;
        self.list_valid = false;
        self.stability.reset();
    }

    /// The step parameters.
    pub fn params(&self) -> &StepParams {
        &self.params
    }

    /// How many roots and normals the pair loop takes at once: the widest
    /// the processor has, found when the scene was made. With
    /// [`Lanes::Four`] (AVX) the per-disk sweeps of the step use AVX too.
    pub fn lanes(&self) -> Lanes {
        self.lanes
    }

    /// Sets the width of [`Scene::lanes`], for comparisons: every width
    /// gives the same bits. `InvalidArgument` for a width the processor
    /// does not have ([`Lanes::detect`]).
    pub fn set_lanes(&mut self, lanes: Lanes) -> Result<()> {
        let widest = Lanes::detect();
        let ok = match lanes {
            Lanes::One => true,
            Lanes::Two => widest != Lanes::One,
            Lanes::Four => widest == Lanes::Four,
        };
        if !ok {
            return Err(Status::InvalidArgument);
        }
        self.lanes = lanes;
        Ok(())
    }

    /// Replaces the step parameters. The contact model may change only to
    /// one with no more history per contact than the scene was created for.
    pub fn set_params(&mut self, p: StepParams) -> Result<()> {
        p.validate()?;
        if p.model.history_len() > self.hist_len {
            return Err(Status::CapacityExceeded);
        }
        if p.thickness != self.params.thickness && self.n > 0 {
            return Err(Status::InvalidArgument);
        }
        if p.model.history_len() != self.params.model.history_len() {
            // Histories of another layout are meaningless: start afresh.
            self.s.vals.hist.fill(0.0);
            self.s.vals.wall_hist.fill(0.0);
        }
        self.hist_len = self.hist_len.max(p.model.history_len());
        self.params = p;
        self.invalidate();
        Ok(())
    }

    /// The cell.
    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    /// Sets the cell's velocity gradient `L` (1 / time); only a periodic cell
    /// may deform.
    pub fn set_velocity_gradient(&mut self, l: Mat2) -> Result<()> {
        if !l.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        if !self.cell.periodic && l != Mat2::zeros() {
            return Err(Status::InvalidArgument);
        }
        // The forces of the current state stay valid: the affine velocity
        // enters the relative velocity at the next force evaluation, which
        // uses the new `L`. A servo may change `L` every step at no extra cost.
        self.cell.l = l;
        Ok(())
    }

    /// Replaces the cell matrix (particles are not moved).
    pub fn set_cell_matrix(&mut self, h: Mat2) -> Result<()> {
        let c = Cell { h, ..self.cell };
        c.validate()?;
        inverse(&h).ok_or(Status::DegenerateCell)?;
        self.cell = c;
        self.invalidate();
        Ok(())
    }

    /// Simulated time (time).
    pub fn time(&self) -> Real {
        self.time
    }

    /// Committed steps.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Statistics of the last committed step.
    pub fn last_stats(&self) -> &StepStats {
        &self.last
    }

    /// Positions, in the current particle order (length).
    pub fn positions(&self) -> &[Vec2] {
        &self.s.cur.x[..self.n]
    }

    /// Fluctuating velocities `v - L x` (length / time).
    pub fn velocities(&self) -> &[Vec2] {
        &self.s.cur.v[..self.n]
    }

    /// Rotation angles, counter-clockwise positive (radians).
    pub fn angles(&self) -> &[Real] {
        &self.s.cur.theta[..self.n]
    }

    /// Spins, counter-clockwise positive (1 / time).
    pub fn spins(&self) -> &[Real] {
        &self.s.cur.omega[..self.n]
    }

    /// Forces of the last evaluation: contacts, gravity and damping (force).
    pub fn forces(&self) -> &[Vec2] {
        &self.s.cur.f[..self.n]
    }

    /// Torques of the last evaluation (force length).
    pub fn torques(&self) -> &[Real] {
        &self.s.cur.torque[..self.n]
    }

    /// Radii (length).
    pub fn radii(&self) -> &[Real] {
        &self.s.stat.radius[..self.n]
    }

    /// Inverse masses (1 / mass).
    pub fn inverse_masses(&self) -> &[Real] {
        &self.s.stat.inv_mass[..self.n]
    }

    /// Particle identifiers (insertion indices) in the current order.
    pub fn ids(&self) -> &[u32] {
        &self.s.stat.id[..self.n]
    }

    /// Sets the velocity and spin of the particle at index `k` (current
    /// order).
    pub fn set_motion(&mut self, k: usize, v: Vec2, omega: Real) -> Result<()> {
        if k >= self.n {
            return Err(Status::IndexOutOfRange);
        }
        if !(v.x.is_finite() && v.y.is_finite() && omega.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        self.s.cur.v[k] = v;
        self.s.cur.omega[k] = omega;
        self.forces_valid = false;
        Ok(())
    }

    /// The listed pairs `[i, j]` (current order) and their image shifts.
    pub fn pairs(&self) -> (&[[u32; 2]], &[Shift]) {
        let l = &self.s.list;
        (&l.pairs[..l.len], &l.shifts[..l.len])
    }

    /// Normal and tangential force on `j` of each listed pair in the last
    /// evaluation (zero for pairs not touching) (force).
    pub fn pair_forces(&self) -> &[[Real; 2]] {
        &self.s.vals.force[..self.s.list.len]
    }

    /// Contact histories, [`ContactModel::history_len`] values per pair.
    pub fn pair_histories(&self) -> &[Real] {
        &self.s.vals.hist[..self.s.list.len * self.params.model.history_len()]
    }
}

#[cfg(feature = "alloc")]
impl Scene<'static> {
    /// A scene owning its storage, allocated once here. A size that
    /// overflows gives `CapacityExceeded`, an allocation that fails
    /// `OutOfMemory` (never an abort).
    pub fn new(caps: Capacities, params: StepParams, cell: Cell) -> Result<Scene<'static>> {
        params.validate()?;
        cell.validate()?;
        let bytes = Scene::size_bytes(&caps, &params)?;
        let words = bytes.div_ceil(8).max(1);
        let layout =
            core::alloc::Layout::array::<u64>(words).map_err(|_| Status::CapacityExceeded)?;
        // SAFETY: `layout` has a non-zero size (`words >= 1`). The zeroed
        // block is then owned as a `Box<[u64]>` of `words` values: the
        // layout is exactly that of such a box, and zero is a valid u64.
        let ptr = unsafe { alloc::alloc::alloc_zeroed(layout) } as *mut u64;
        if ptr.is_null() {
            return Err(Status::OutOfMemory);
        }
        // SAFETY: the allocation lives until `Drop` frees it, after the last
        // use of the slices carved from it; it is 8-aligned (u64) and
        // `words * 8 >= bytes`.
        let buf: &'static mut [u8] =
            unsafe { core::slice::from_raw_parts_mut(ptr as *mut u8, words * 8) };
        match Scene::init_in(buf, caps, params, cell) {
            Ok(mut s) => {
                s.owned = Some(Owned { ptr, words });
                Ok(s)
            }
            Err(e) => {
                // SAFETY: reconstructs the box leaked above; no slice of it
                // survives the failed init.
                unsafe {
                    drop(alloc::boxed::Box::from_raw(
                        core::ptr::slice_from_raw_parts_mut(ptr, words),
                    ));
                }
                Err(e)
            }
        }
    }
}

// SAFETY: `Owned` is the sole owner of its allocation; moving it to another
// thread moves that ownership.
#[cfg(feature = "alloc")]
unsafe impl Send for Owned {}

#[cfg(feature = "alloc")]
impl Drop for Owned {
    fn drop(&mut self) {
        // SAFETY: `ptr`/`words` come from `Box::into_raw` in `Scene::new`;
        // the scene's slices into it are dropped with the scene and never
        // used again.
        unsafe {
            drop(alloc::boxed::Box::from_raw(
                core::ptr::slice_from_raw_parts_mut(self.ptr, self.words),
            ));
        }
    }
}
