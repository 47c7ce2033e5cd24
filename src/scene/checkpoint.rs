//! Checkpoints: the whole committed state of a scene as bytes, read back
//! bit for bit.
//!
//! Layout (version 2; version 1 held a wall's reference as a point, before
//! walls could be segments): the magic `DEM2DCK1`, the format version, an
//! endianness marker, the capacities, the counts (particles, walls, pairs,
//! wall pairs, history length), then the parameters, the cell, the scalars
//! of the step and every committed array in storage order, and last an
//! FNV-1a 64 checksum of all bytes before it. Numbers are in the machine's
//! byte order; a checkpoint from a machine of the other order is refused
//! (`Unsupported`). A restored scene continues exactly as the original
//! would have: same particle order, pair list, histories, forces and
//! rebuild bounds.

use super::{ContactModel, Scene, StepParams, StepStats};
use crate::arena::Plain;
use crate::cell::Cell;
use crate::contact::{Frictionless, LinearCoulomb};
use crate::geom::{Mat2, Real, Vec2};
use crate::integrate::{Damping, Integrator};
use crate::status::{Result, Status};

/// First bytes of every checkpoint.
pub const CHECKPOINT_MAGIC: [u8; 8] = *b"DEM2DCK1";
/// Format version written by this build.
pub const CHECKPOINT_VERSION: u32 = 2;
const ENDIAN: u32 = 0x0102_0304;
const HEADER: usize = 8 + 4 + 4 + 5 * 8 + 5 * 8;

/// The FNV-1a 64-bit hash of `bytes`: the checksum that ends a scene
/// checkpoint, for callers that wrap one in a file of their own.
pub fn checkpoint_checksum(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn as_bytes<T: Plain>(s: &[T]) -> &[u8] {
    // SAFETY: `Plain` types are `Copy` data without padding or pointers
    // (the trait's contract); viewing them as bytes reads initialised memory.
    unsafe { core::slice::from_raw_parts(s.as_ptr() as *const u8, core::mem::size_of_val(s)) }
}

/// Where bytes go: a counter or a buffer.
struct Sink<'b> {
    out: Option<&'b mut [u8]>,
    at: usize,
}

impl Sink<'_> {
    fn bytes(&mut self, b: &[u8]) {
        if let Some(o) = self.out.as_deref_mut() {
            o[self.at..self.at + b.len()].copy_from_slice(b);
        }
        self.at += b.len();
    }
    fn plain<T: Plain>(&mut self, s: &[T]) {
        self.bytes(as_bytes(s));
    }
    fn u64(&mut self, v: u64) {
        self.bytes(&v.to_ne_bytes());
    }
}

/// Reads what a [`Sink`] wrote.
struct Source<'b> {
    bytes: &'b [u8],
    at: usize,
}

impl Source<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        let end = self.at.checked_add(n).ok_or(Status::InvalidArgument)?;
        let b = self.bytes.get(self.at..end).ok_or(Status::BufferTooSmall)?;
        self.at = end;
        Ok(b)
    }
    fn plain<T: Plain>(&mut self, dst: &mut [T]) -> Result<()> {
        let n = core::mem::size_of_val(dst);
        let src = self.take(n)?;
        // SAFETY: `dst` is `n` bytes of `Plain` data; the checkpoint was
        // written from values of the same type (checked by the checksum and
        // the header), so the copied bytes form valid values.
        let d = unsafe { core::slice::from_raw_parts_mut(dst.as_mut_ptr() as *mut u8, n) };
        d.copy_from_slice(src);
        Ok(())
    }
    fn u64(&mut self) -> Result<u64> {
        let b = self.take(8)?;
        Ok(u64::from_ne_bytes(
            b.try_into().map_err(|_| Status::InvalidArgument)?,
        ))
    }
}

fn write_params(w: &mut Sink, p: &StepParams) {
    let (tag, v) = match p.model {
        ContactModel::Frictionless(f) => (0u64, [f.kn, 0.0, 0.0, f.damping_ratio]),
        ContactModel::LinearCoulomb(l) => (1u64, [l.kn, l.kt, l.mu, l.damping_ratio]),
    };
    w.u64(tag);
    w.plain(&v);
    w.u64(p.integrator as i32 as u64);
    w.plain(&[
        p.damping.local,
        p.damping.viscous,
        p.gravity.x,
        p.gravity.y,
        p.skin,
        p.max_overlap_fraction,
        p.thickness,
    ]);
}

fn read_params(r: &mut Source) -> Result<StepParams> {
    let tag = r.u64()?;
    let mut v = [0.0; 4];
    r.plain(&mut v)?;
    let model = match tag {
        0 => ContactModel::Frictionless(Frictionless {
            kn: v[0],
            damping_ratio: v[3],
        }),
        1 => ContactModel::LinearCoulomb(LinearCoulomb {
            kn: v[0],
            kt: v[1],
            mu: v[2],
            damping_ratio: v[3],
        }),
        _ => return Err(Status::Unsupported),
    };
    let integrator = Integrator::from_raw(r.u64()? as i32)?;
    let mut d = [0.0; 7];
    r.plain(&mut d)?;
    let p = StepParams {
        model,
        integrator,
        damping: Damping {
            local: d[0],
            viscous: d[1],
        },
        gravity: Vec2::new(d[2], d[3]),
        skin: d[4],
        max_overlap_fraction: d[5],
        thickness: d[6],
    };
    p.validate()?;
    Ok(p)
}

fn write_stats(w: &mut Sink, s: &StepStats) {
    w.u64(s.contacts as u64);
    w.u64(s.wall_contacts as u64);
    w.plain(&[
        s.mean_contact_force,
        s.mean_unbalanced_force,
        s.unbalanced_ratio,
        s.kinetic_translational,
        s.kinetic_rotational,
        s.max_overlap_ratio,
    ]);
    w.u64(s.rebuilt as u64);
}

fn read_stats(r: &mut Source) -> Result<StepStats> {
    let contacts = r.u64()? as usize;
    let wall_contacts = r.u64()? as usize;
    let mut v = [0.0; 6];
    r.plain(&mut v)?;
    let rebuilt = r.u64()? != 0;
    Ok(StepStats {
        contacts,
        wall_contacts,
        mean_contact_force: v[0],
        mean_unbalanced_force: v[1],
        unbalanced_ratio: v[2],
        kinetic_translational: v[3],
        kinetic_rotational: v[4],
        max_overlap_ratio: v[5],
        rebuilt,
    })
}

const V2: usize = core::mem::size_of::<Vec2>();
/// Bytes per particle of the state arrays before the pair list (the
/// dynamic and the static ones), and of the scratch arrays after the walls.
const PER_PARTICLE: usize = 3 * V2 + 3 * 8 + 5 * 8 + 4 + V2;
const PER_PARTICLE_SCRATCH: usize = V2 + 8;

/// Bytes per listed pair: the pair, its shift and constant, its histories
/// and its force.
fn pair_bytes(hl: usize) -> usize {
    8 + 8 + 8 + 8 * hl + 16
}

/// Bytes per wall pair of its histories and force (the pairs themselves
/// come after the walls' totals).
fn wall_pair_value_bytes(hl: usize) -> usize {
    8 * hl + 16
}

/// Bytes of the arrays `write_state` writes, for the given counts (kept
/// next to it: a new array goes into both).
fn array_bytes(n: usize, nw: usize, np: usize, nwp: usize, hl: usize) -> usize {
    let wall = core::mem::size_of::<crate::wall::Wall>();
    n * (PER_PARTICLE + PER_PARTICLE_SCRATCH)
        + np * pair_bytes(hl)
        + nwp * (wall_pair_value_bytes(hl) + 8)
        + nw * (V2 + 2 * wall)
}

/// Whether the `count` index pairs (two `u32` each) at `at` in `body` are
/// below `limits`.
fn indices_below(body: &[u8], at: usize, count: usize, limits: [usize; 2]) -> bool {
    body.get(at..at + 8 * count).is_some_and(|b| {
        b.chunks_exact(8).all(|p| {
            let word = |k: usize| u32::from_ne_bytes([p[k], p[k + 1], p[k + 2], p[k + 3]]);
            (word(0) as usize) < limits[0] && (word(4) as usize) < limits[1]
        })
    })
}

/// Whether the `u32` ids in `bytes` are each below their count and
/// distinct; `marks` (one per id) is scratch.
fn ids_are_a_permutation(bytes: &[u8], marks: &mut [u32]) -> bool {
    marks.fill(0);
    for b in bytes.chunks_exact(4) {
        let id = u32::from_ne_bytes([b[0], b[1], b[2], b[3]]) as usize;
        match marks.get_mut(id) {
            Some(m) if *m == 0 => *m = 1,
            _ => return false,
        }
    }
    true
}

impl<'a> Scene<'a> {
    fn write_state(&self, w: &mut Sink) {
        let c = &self.caps;
        let s = &self.s;
        let (n, nw, np, nwp, hl) = (
            self.n,
            self.n_walls,
            s.list.len,
            s.wpairs.len,
            self.hist_len,
        );
        w.bytes(&CHECKPOINT_MAGIC);
        w.bytes(&CHECKPOINT_VERSION.to_ne_bytes());
        w.bytes(&ENDIAN.to_ne_bytes());
        for v in [c.particles, c.pairs, c.walls, c.wall_pairs, c.bins] {
            w.u64(v as u64);
        }
        for v in [n, nw, np, nwp, hl] {
            w.u64(v as u64);
        }
        write_params(w, &self.params);
        w.plain(&[self.cell.h, self.cell.l, self.h_ref]);
        w.plain(&[self.cell.origin]);
        w.u64(self.cell.periodic as u64);
        w.plain(&[
            self.time,
            self.delta_bound,
            self.v_max,
            self.a_max,
            self.wall_shift,
            self.r_max,
        ]);
        w.u64(self.steps);
        w.u64(self.forces_valid as u64 | (self.list_valid as u64) << 1);
        write_stats(w, &self.last);
        let d = &s.cur;
        w.plain(&d.x[..n]);
        w.plain(&d.v[..n]);
        w.plain(&d.theta[..n]);
        w.plain(&d.omega[..n]);
        w.plain(&d.f[..n]);
        w.plain(&d.torque[..n]);
        let st = &s.stat;
        w.plain(&st.radius[..n]);
        w.plain(&st.inv_mass[..n]);
        w.plain(&st.inv_inertia[..n]);
        w.plain(&st.mass[..n]);
        w.plain(&st.inertia[..n]);
        w.plain(&st.id[..n]);
        w.plain(&st.x_ref[..n]);
        w.plain(&s.list.pairs[..np]);
        w.plain(&s.list.shifts[..np]);
        w.plain(&s.list.consts[..np]);
        w.plain(&s.vals.hist[..np * hl]);
        w.plain(&s.vals.force[..np]);
        w.plain(&s.vals.wall_hist[..nwp * hl]);
        w.plain(&s.vals.wall_force[..nwp]);
        w.plain(&s.vals.wall_total[..nw]);
        w.plain(&s.wpairs.pairs[..nwp]);
        w.plain(&s.walls[..nw]);
        w.plain(&s.wall_ref[..nw]);
        w.plain(&s.scratch.acc[..n]);
        w.plain(&s.scratch.acc_w[..n]);
    }

    /// Exact size in bytes of this scene's checkpoint now.
    pub fn checkpoint_size(&self) -> usize {
        let mut w = Sink { out: None, at: 0 };
        self.write_state(&mut w);
        w.at + 8
    }

    /// Writes the checkpoint into `out` (at least [`Scene::checkpoint_size`]
    /// bytes) and returns its length; `BufferTooSmall` writes nothing.
    pub fn write_checkpoint(&self, out: &mut [u8]) -> Result<usize> {
        let len = self.checkpoint_size();
        if out.len() < len {
            return Err(Status::BufferTooSmall);
        }
        let mut w = Sink {
            out: Some(&mut out[..len - 8]),
            at: 0,
        };
        self.write_state(&mut w);
        let sum = checkpoint_checksum(&out[..len - 8]);
        out[len - 8..len].copy_from_slice(&sum.to_ne_bytes());
        Ok(len)
    }

    /// Replaces this scene's state with a checkpoint's. The scene must have
    /// been created with the same capacities (and a history length at least
    /// the checkpoint's). Errors, with the scene unchanged: `InvalidArgument`
    /// for a wrong magic, a bad checksum, an inconsistent size, a pair that
    /// names a disk or wall beyond the checkpoint's, particle ids that are
    /// not a permutation of `0..n`, a non-finite motion or reference
    /// position, or a radius, mass or inertia that is not positive,
    /// `Unsupported` for another format version or byte order,
    /// `CapacityExceeded` for other capacities.
    pub fn restore_checkpoint(&mut self, bytes: &[u8]) -> Result<()> {
        if bytes.len() < HEADER + 8 || bytes[..8] != CHECKPOINT_MAGIC {
            return Err(Status::InvalidArgument);
        }
        let body = &bytes[..bytes.len() - 8];
        let sum = u64::from_ne_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
        if checkpoint_checksum(body) != sum {
            return Err(Status::InvalidArgument);
        }
        let mut r = Source { bytes: body, at: 8 };
        let word = |r: &mut Source| -> Result<u32> {
            Ok(u32::from_ne_bytes(
                r.take(4)?.try_into().map_err(|_| Status::InvalidArgument)?,
            ))
        };
        if word(&mut r)? != CHECKPOINT_VERSION || word(&mut r)? != ENDIAN {
            return Err(Status::Unsupported);
        }
        let mut caps = [0u64; 5];
        for c in caps.iter_mut() {
            *c = r.u64()?;
        }
        let c = &self.caps;
        if caps != [c.particles, c.pairs, c.walls, c.wall_pairs, c.bins].map(|v| v as u64) {
            return Err(Status::CapacityExceeded);
        }
        let mut counts = [0usize; 5];
        for v in counts.iter_mut() {
            *v = r.u64()? as usize;
        }
        let [n, nw, np, nwp, hl] = counts;
        if n > c.particles
            || nw > c.walls
            || np > c.pairs
            || nwp > c.wall_pairs
            || hl > self.hist_len
        {
            return Err(Status::CapacityExceeded);
        }
        // Parse the scalars first: nothing is changed until they are valid
        // and the size matches exactly.
        let params = read_params(&mut r)?;
        if params.model.history_len() != hl {
            return Err(Status::InvalidArgument);
        }
        let mut m = [Mat2::zeros(); 3];
        r.plain(&mut m)?;
        let mut origin = [Vec2::zeros()];
        r.plain(&mut origin)?;
        let periodic = r.u64()? != 0;
        let cell = Cell {
            h: m[0],
            origin: origin[0],
            l: m[1],
            periodic,
        };
        cell.validate()?;
        let mut sc = [0.0; 6];
        r.plain(&mut sc)?;
        let steps = r.u64()?;
        let flags = r.u64()?;
        let last = read_stats(&mut r)?;
        if body.len() - r.at != array_bytes(n, nw, np, nwp, hl) {
            return Err(Status::InvalidArgument);
        }
        // Every pair names disks (and walls) the checkpoint holds: the
        // checksum catches damage, not a checkpoint written wrong.
        let pairs_at = r.at + n * PER_PARTICLE;
        let wall_pairs_at =
            pairs_at + np * pair_bytes(hl) + nwp * wall_pair_value_bytes(hl) + nw * V2;
        if !indices_below(body, pairs_at, np, [n, n])
            || !indices_below(body, wall_pairs_at, nwp, [n, nw])
        {
            return Err(Status::InvalidArgument);
        }
        // So does every particle: its motion and reference position are
        // finite, its radius, masses and inertias positive and finite, and
        // the ids a permutation of 0..n (a checkpoint crafted with a
        // recomputed checksum would otherwise make the scene index beyond
        // its arrays or step NaNs).
        let at = r.at;
        let real = |off: usize| {
            let b = &body[off..off + 8];
            Real::from_ne_bytes(b.try_into().expect("8 bytes"))
        };
        // x, v, theta, omega, f, torque (9 n reals), then radius, the
        // masses and inertias and their inverses (5 n), the ids, x_ref.
        let (motion, statics) = (at + 8 * 9 * n, at + 8 * 14 * n);
        let ids_at = statics;
        let x_ref = ids_at + 4 * n;
        let fine = (at..statics).step_by(8).all(|o| real(o).is_finite())
            && (motion..statics).step_by(8).all(|o| real(o) > 0.0)
            && (x_ref..x_ref + 16 * n)
                .step_by(8)
                .all(|o| real(o).is_finite());
        if !fine
            || !ids_are_a_permutation(&body[ids_at..ids_at + 4 * n], &mut self.s.scratch.bin[..n])
        {
            return Err(Status::InvalidArgument);
        }
        // Commit.
        self.params = params;
        self.cell = cell;
        self.h_ref = m[2];
        self.time = sc[0];
        self.delta_bound = sc[1];
        self.v_max = sc[2];
        self.a_max = sc[3];
        self.wall_shift = sc[4];
        self.r_max = sc[5];
        self.steps = steps;
        self.forces_valid = flags & 1 != 0;
        self.list_valid = flags & 2 != 0;
        // Another network: the step's stability check starts afresh (its
        // state is not part of the checkpoint; it changes no bit).
        self.stability.reset();
        self.last = last;
        self.n = n;
        self.n_walls = nw;
        let s = &mut self.s;
        s.list.len = np;
        s.wpairs.len = nwp;
        let d = &mut s.cur;
        r.plain(&mut d.x[..n])?;
        r.plain(&mut d.v[..n])?;
        r.plain(&mut d.theta[..n])?;
        r.plain(&mut d.omega[..n])?;
        r.plain(&mut d.f[..n])?;
        r.plain(&mut d.torque[..n])?;
        let st = &mut s.stat;
        r.plain(&mut st.radius[..n])?;
        r.plain(&mut st.inv_mass[..n])?;
        r.plain(&mut st.inv_inertia[..n])?;
        r.plain(&mut st.mass[..n])?;
        r.plain(&mut st.inertia[..n])?;
        r.plain(&mut st.id[..n])?;
        r.plain(&mut st.x_ref[..n])?;
        r.plain(&mut s.list.pairs[..np])?;
        r.plain(&mut s.list.shifts[..np])?;
        r.plain(&mut s.list.consts[..np])?;
        r.plain(&mut s.vals.hist[..np * hl])?;
        r.plain(&mut s.vals.force[..np])?;
        r.plain(&mut s.vals.wall_hist[..nwp * hl])?;
        r.plain(&mut s.vals.wall_force[..nwp])?;
        r.plain(&mut s.vals.wall_total[..nw])?;
        r.plain(&mut s.wpairs.pairs[..nwp])?;
        r.plain(&mut s.walls[..nw])?;
        r.plain(&mut s.wall_ref[..nw])?;
        r.plain(&mut s.scratch.acc[..n])?;
        r.plain(&mut s.scratch.acc_w[..n])?;
        Ok(())
    }
}
