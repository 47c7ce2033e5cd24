//! Rigid walls: infinite lines (planar walls) and segments with their end
//! points, such as the sides of a polygon specimen.
//!
//! A wall is one-sided: its unit normal points into the domain. A disk of
//! radius `r` at `x` touches a line when `(x - point) . normal < r`. A
//! segment from `point` (`a`) to `end` (`b`) has its normal to the left of
//! `a -> b`, so a polygon listed counter-clockwise has every normal pointing
//! inward. Where the disk's centre projects inside the segment the contact is
//! the line's; beyond an end point the contact is with that point, along
//! the line from it to the centre (the end caps of PFC's wall segments).
//! So a disk in a convex corner may touch both sides, and a disk at the
//! outer side of an end touches the end point.
//!
//! A wall is moved by the step at its own velocity: a line translates at
//! `velocity`; a segment's ends move at `velocity` and `end_velocity`, so a
//! segment may translate, rotate and stretch (each side of a polygon whose
//! vertices follow a homogeneous deformation), and the wall's velocity at a
//! point of it is interpolated linearly between its ends. The force on a
//! wall is recorded, not applied: walls are driven, not pushed.

use crate::geom::{Real, Vec2};
use crate::status::{Result, Status};

/// A rigid wall: a line (`length` infinite) or a segment from `point` to
/// `end`. Build it with [`Wall::new`] or [`Wall::segment`]; a scene checks
/// it with [`Wall::validated`] when it is added.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// A point on the line, or the first end of a segment (length).
    pub point: Vec2,
    /// Unit normal into the domain (for a segment, to the left of
    /// `point -> end`).
    pub normal: Vec2,
    /// Velocity of the line, or of the first end of a segment
    /// (length / time).
    pub velocity: Vec2,
    /// The second end of a segment (length); `point` for a line.
    pub end: Vec2,
    /// Velocity of the second end of a segment (length / time); unused for
    /// a line.
    pub end_velocity: Vec2,
    /// Length of a segment, `|end - point|` (length); infinite for a line.
    pub length: Real,
}

/// Where a disk's centre lies against a wall: the distance to the nearest
/// point of the wall and the unit normal from that point towards the
/// centre (for the interior of a wall, its normal and the signed distance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// Distance of the centre from the wall, negative behind a line or the
    /// interior of a segment (length).
    pub distance: Real,
    /// Unit normal from the wall towards the centre.
    pub normal: Vec2,
    /// Position along a segment as a fraction of its length, in [0, 1]
    /// (0 for a line): the weight of `end_velocity` in the wall's velocity
    /// at the contact.
    pub along: Real,
}

impl Wall {
    /// A fixed line through `point` with normal `normal` (normalised here).
    pub fn new(point: Vec2, normal: Vec2) -> Result<Wall> {
        let w = Wall {
            point,
            normal,
            velocity: Vec2::zeros(),
            end: point,
            end_velocity: Vec2::zeros(),
            length: Real::INFINITY,
        };
        w.validated()
    }

    /// A fixed segment from `a` to `b`, its normal to the left of `a -> b`
    /// (inward for a polygon listed counter-clockwise). `InvalidArgument`
    /// when the ends coincide, `NonFiniteInput` for a non-finite end.
    pub fn segment(a: Vec2, b: Vec2) -> Result<Wall> {
        let w = Wall {
            point: a,
            normal: Vec2::zeros(),
            velocity: Vec2::zeros(),
            end: b,
            end_velocity: Vec2::zeros(),
            length: 0.0,
        };
        w.validated()
    }

    /// Whether the wall is a segment (a finite length) rather than a line.
    #[inline(always)]
    pub fn is_segment(&self) -> bool {
        self.length.is_finite()
    }

    /// Checks finiteness; normalises a line's normal, or derives a
    /// segment's normal and length from its ends. A wall whose `length` is
    /// infinite is a line, any other a segment.
    pub fn validated(mut self) -> Result<Wall> {
        let vals = [
            self.point.x,
            self.point.y,
            self.velocity.x,
            self.velocity.y,
            self.end.x,
            self.end.y,
            self.end_velocity.x,
            self.end_velocity.y,
        ];
        if vals.iter().any(|v| !v.is_finite()) || self.length.is_nan() {
            return Err(Status::NonFiniteInput);
        }
        if self.length == Real::INFINITY {
            if !(self.normal.x.is_finite() && self.normal.y.is_finite()) {
                return Err(Status::NonFiniteInput);
            }
            let len = crate::geom::norm(self.normal);
            if len == 0.0 {
                return Err(Status::InvalidArgument);
            }
            self.normal /= len;
            self.end = self.point;
            return Ok(self);
        }
        self.reshape()?;
        Ok(self)
    }

    /// A segment's normal and length from its ends.
    fn reshape(&mut self) -> Result<()> {
        let t = self.end - self.point;
        let len = crate::geom::norm(t);
        if !(len > 0.0 && len.is_finite()) {
            return Err(Status::InvalidArgument);
        }
        self.length = len;
        self.normal = Vec2::new(-t.y, t.x) / len;
        Ok(())
    }

    /// The unit tangent from `point` towards `end` (for a line, the normal
    /// turned clockwise).
    #[inline(always)]
    pub fn tangent(&self) -> Vec2 {
        Vec2::new(self.normal.y, -self.normal.x)
    }

    /// Signed distance of `x` from the wall's line, positive inside the
    /// domain (for a segment, from the line through it; the contact
    /// distance is [`Wall::contact`]'s).
    #[inline(always)]
    pub fn distance(&self, x: Vec2) -> Real {
        (x - self.point).dot(&self.normal)
    }

    /// The nearest point of the wall to `x`: its distance, the normal from
    /// it to `x` and its place along a segment.
    #[inline(always)]
    pub fn contact(&self, x: Vec2) -> WallContact {
        let rel = x - self.point;
        if self.is_segment() {
            let s = rel.dot(&self.tangent());
            let end_of = |d: Vec2, along: Real| {
                let dist = crate::geom::norm(d);
                WallContact {
                    distance: dist,
                    normal: if dist > 0.0 { d / dist } else { self.normal },
                    along,
                }
            };
            if s <= 0.0 {
                return end_of(rel, 0.0);
            }
            if s >= self.length {
                return end_of(x - self.end, 1.0);
            }
            return WallContact {
                distance: rel.dot(&self.normal),
                normal: self.normal,
                along: s / self.length,
            };
        }
        WallContact {
            distance: rel.dot(&self.normal),
            normal: self.normal,
            along: 0.0,
        }
    }

    /// The wall's velocity at the contact `c` (length / time).
    #[inline(always)]
    pub fn velocity_at(&self, c: &WallContact) -> Vec2 {
        if self.is_segment() {
            self.velocity + (self.end_velocity - self.velocity) * c.along
        } else {
            self.velocity
        }
    }

    /// The largest speed of any point of the wall (length / time).
    #[inline(always)]
    pub fn speed_bound(&self) -> Real {
        let v = crate::geom::norm(self.velocity);
        if self.is_segment() {
            v.max(crate::geom::norm(self.end_velocity))
        } else {
            v
        }
    }

    /// The wall after a step of `dt` at its velocities. A segment whose
    /// ends would meet is refused (`DegenerateCell`).
    #[inline(always)]
    pub fn advanced(&self, dt: Real) -> Result<Wall> {
        let mut w = *self;
        w.point += w.velocity * dt;
        if w.is_segment() {
            w.end += w.end_velocity * dt;
            w.reshape().map_err(|_| Status::DegenerateCell)?;
        } else {
            w.end = w.point;
        }
        Ok(w)
    }

    /// The largest displacement of any point of the wall since `reference`
    /// (the same wall earlier): a segment moves linearly between its ends,
    /// so the larger of its ends' displacements bounds every point's.
    #[inline(always)]
    pub fn shift_from(&self, reference: &Wall) -> Real {
        let a = crate::geom::norm(self.point - reference.point);
        if self.is_segment() {
            a.max(crate::geom::norm(self.end - reference.end))
        } else {
            a
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_counter_clockwise_segment_faces_inward() {
        let w = Wall::segment(Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0)).unwrap();
        assert_eq!(w.normal, Vec2::new(0.0, 1.0));
        assert_eq!(w.length, 2.0);
        assert_eq!(w.tangent(), Vec2::new(1.0, 0.0));
        let c = w.contact(Vec2::new(0.5, 0.3));
        assert_eq!((c.distance, c.normal, c.along), (0.3, w.normal, 0.25));
        // Behind the interior: a negative distance (a deep overlap).
        assert_eq!(w.contact(Vec2::new(1.0, -0.1)).distance, -0.1);
    }

    #[test]
    fn beyond_an_end_the_contact_is_with_the_end_point() {
        let w = Wall::segment(Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0)).unwrap();
        let c = w.contact(Vec2::new(2.3, 0.4));
        assert!((c.distance - 0.5).abs() < 1e-15);
        assert!((c.normal - Vec2::new(0.6, 0.8)).norm() < 1e-15);
        assert_eq!(c.along, 1.0);
        let c = w.contact(Vec2::new(-0.3, -0.4));
        assert!((c.distance - 0.5).abs() < 1e-15);
        assert!((c.normal - Vec2::new(-0.6, -0.8)).norm() < 1e-15);
        assert_eq!(c.along, 0.0);
    }

    #[test]
    fn a_segment_moves_rotates_and_stretches_with_its_ends() {
        let mut w = Wall::segment(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)).unwrap();
        w.end_velocity = Vec2::new(1.0, 1.0);
        let c = w.contact(Vec2::new(0.5, 0.2));
        assert_eq!(w.velocity_at(&c), Vec2::new(0.5, 0.5));
        assert_eq!(w.speed_bound(), core::f64::consts::SQRT_2);
        let m = w.advanced(1.0).unwrap();
        assert_eq!(m.end, Vec2::new(2.0, 1.0));
        assert!((m.length - 5f64.sqrt()).abs() < 1e-15);
        assert!((m.normal - Vec2::new(-1.0, 2.0) / 5f64.sqrt()).norm() < 1e-15);
        assert!((m.shift_from(&w) - core::f64::consts::SQRT_2).abs() < 1e-15);
        // Ends that meet make a degenerate wall.
        w.end_velocity = Vec2::new(-1.0, 0.0);
        assert_eq!(w.advanced(1.0), Err(Status::DegenerateCell));
    }

    #[test]
    fn a_line_keeps_its_arithmetic() {
        let mut w = Wall::new(Vec2::new(0.0, 1.0), Vec2::new(0.0, 2.0)).unwrap();
        assert!(!w.is_segment());
        assert_eq!(w.normal, Vec2::new(0.0, 1.0));
        w.velocity = Vec2::new(0.25, -0.5);
        let x = Vec2::new(3.0, 1.7);
        let c = w.contact(x);
        assert_eq!(c.distance, (x - w.point).dot(&w.normal));
        assert_eq!(w.velocity_at(&c), w.velocity);
        let m = w.advanced(0.1).unwrap();
        assert_eq!(m.point, w.point + w.velocity * 0.1);
        assert_eq!(m.shift_from(&w), crate::geom::norm(m.point - w.point));
    }

    #[test]
    fn bad_walls_are_refused() {
        let z = Vec2::zeros();
        assert_eq!(Wall::segment(z, z), Err(Status::InvalidArgument));
        assert_eq!(
            Wall::segment(z, Vec2::new(Real::NAN, 0.0)),
            Err(Status::NonFiniteInput)
        );
        assert_eq!(Wall::new(z, z), Err(Status::InvalidArgument));
    }
}
