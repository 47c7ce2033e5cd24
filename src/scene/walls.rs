//! The scene's walls: adding and driving them, and what their contacts
//! carry (contact points, forces, the stress they give).

use super::Scene;
use crate::geom::{outer, Mat2, Real, Vec2};
use crate::status::{Result, Status};
use crate::wall::Wall;

/// A touching disk-wall contact of the last force evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallTouch {
    /// The disk (index in the scene's current order).
    pub disk: usize,
    /// The wall.
    pub wall: usize,
    /// Contact point, the middle of the overlap: the disk's centre less
    /// `(r - delta / 2)` along `normal` (length).
    pub point: Vec2,
    /// Unit normal from the wall towards the disk's centre.
    pub normal: Vec2,
    /// Force of the wall on the disk (force).
    pub force: Vec2,
    /// Overlap (length).
    pub overlap: Real,
}

impl<'a> Scene<'a> {
    /// Adds a wall (a line or a segment, [`Wall`]); returns its index.
    pub fn add_wall(&mut self, w: Wall) -> Result<usize> {
        let w = w.validated()?;
        if self.n_walls == self.caps.walls {
            return Err(Status::CapacityExceeded);
        }
        self.s.walls[self.n_walls] = w;
        self.n_walls += 1;
        self.invalidate();
        Ok(self.n_walls - 1)
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall] {
        &self.s.walls[..self.n_walls]
    }

    /// Sets a wall's velocity (length / time): a line's, or both ends' of a
    /// segment (a translation).
    pub fn set_wall_velocity(&mut self, w: usize, v: Vec2) -> Result<()> {
        self.set_wall_end_velocities(w, v, v)
    }

    /// Sets the velocities of a segment's two ends (length / time), so that
    /// it may also turn and stretch; for a line, `start` is its velocity and
    /// `end` must equal it. `IndexOutOfRange`, `NonFiniteInput`, or
    /// `InvalidArgument` (a line given two velocities); nothing changes on
    /// an error.
    pub fn set_wall_end_velocities(&mut self, w: usize, start: Vec2, end: Vec2) -> Result<()> {
        if w >= self.n_walls {
            return Err(Status::IndexOutOfRange);
        }
        if ![start.x, start.y, end.x, end.y]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(Status::NonFiniteInput);
        }
        let wall = &mut self.s.walls[w];
        if !wall.is_segment() && start != end {
            return Err(Status::InvalidArgument);
        }
        wall.velocity = start;
        wall.end_velocity = end;
        Ok(())
    }

    /// Net contact force the disks exert on each wall in the last step.
    pub fn wall_forces(&self) -> &[Vec2] {
        &self.s.vals.wall_total[..self.n_walls]
    }

    /// The touching disk-wall contacts of the last force evaluation, with
    /// their points and forces.
    pub fn wall_touches(&self) -> impl Iterator<Item = WallTouch> + '_ {
        let walls = &self.s.walls[..self.n_walls];
        let x = &self.s.cur.x;
        let r = &self.s.stat.radius;
        let forces = &self.s.vals.wall_force[..self.s.wpairs.len];
        self.s.wpairs.pairs[..self.s.wpairs.len]
            .iter()
            .zip(forces)
            .filter_map(move |(p, f)| {
                let (i, w) = (p[0] as usize, p[1] as usize);
                let c = walls[w].contact(x[i]);
                let overlap = r[i] - c.distance;
                (overlap > 0.0).then(|| {
                    let tan = Vec2::new(-c.normal.y, c.normal.x);
                    WallTouch {
                        disk: i,
                        wall: w,
                        point: x[i] - c.normal * (r[i] - 0.5 * overlap),
                        normal: c.normal,
                        force: c.normal * f[0] + tan * f[1],
                        overlap,
                    }
                })
            })
    }

    /// Average stress from the wall contacts (the boundary form of the
    /// average stress), `sigma = (1 / V) sum (x_c - origin) (x) f_c` over the
    /// touching wall contacts, `f_c` the wall's force on the disk and `V =
    /// area * thickness`; tension positive (force / length^2). For walls
    /// that enclose the disks, in static equilibrium without gravity the
    /// forces sum to zero, the origin drops out and this equals
    /// [`Scene::stress_in_area`]: both use the same contact points.
    pub fn wall_stress(&self, origin: Vec2, area: Real) -> Mat2 {
        let mut s = Mat2::zeros();
        for t in self.wall_touches() {
            s += outer(t.point - origin, t.force);
        }
        s / (area * self.params.thickness)
    }

    /// Average stress from every contact (Love-Weber) over a domain of
    /// `area` that the walls enclose: the disk-disk terms of
    /// [`Scene::stress`] and, for each wall contact, `-(x_i - x_c) (x) f_c`
    /// (the contact vector from the contact point to the disk's centre,
    /// counted once); tension positive (force / length^2).
    pub fn stress_in_area(&self, area: Real) -> Mat2 {
        let (mut s, _, _) = self.contact_pass(true, false);
        for t in self.wall_touches() {
            s -= outer(self.s.cur.x[t.disk] - t.point, t.force);
        }
        s / (area * self.params.thickness)
    }

    /// [`Scene::stress_in_area`] and [`Scene::affine_moduli_in_area`] from
    /// one pass over the contacts, for servos that need both every step;
    /// the same numbers, bit for bit.
    pub fn stress_and_moduli_in_area(&self, area: Real) -> (Mat2, (Real, Real)) {
        let (mut s, c1, c2) = self.contact_pass(true, true);
        for t in self.wall_touches() {
            s -= outer(self.s.cur.x[t.disk] - t.point, t.force);
        }
        let vol = area * self.params.thickness;
        (s / vol, (c1 / vol, c2 / vol))
    }

    /// The affine (Voigt) moduli of [`Scene::affine_moduli`] over a domain
    /// of `area` rather than the cell's (stress).
    pub fn affine_moduli_in_area(&self, area: Real) -> (Real, Real) {
        let (_, c1, c2) = self.contact_pass(false, true);
        let vol = area * self.params.thickness;
        (c1 / vol, c2 / vol)
    }
}
