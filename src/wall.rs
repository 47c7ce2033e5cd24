//! Rigid planar walls: infinite lines that push disks back into the domain.

use crate::geom::{Real, Vec2};
use crate::status::{Result, Status};

/// A planar wall: the line through `point` with unit `normal` pointing into
/// the domain. A disk of radius `r` at `x` touches it when
/// `(x - point) . normal < r`. The wall moves at `velocity` (it is not
/// pushed by the disks: the force on it is recorded, not applied).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// A point on the wall (length).
    pub point: Vec2,
    /// Unit normal into the domain.
    pub normal: Vec2,
    /// Velocity of the wall (length / time).
    pub velocity: Vec2,
}

impl Wall {
    /// A fixed wall through `point` with normal `normal` (normalised here).
    pub fn new(point: Vec2, normal: Vec2) -> Result<Wall> {
        let w = Wall {
            point,
            normal,
            velocity: Vec2::zeros(),
        };
        w.validated()
    }

    /// Checks finiteness and normalises the normal.
    pub fn validated(mut self) -> Result<Wall> {
        let vals = [
            self.point.x,
            self.point.y,
            self.normal.x,
            self.normal.y,
            self.velocity.x,
            self.velocity.y,
        ];
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        let len = crate::geom::norm(self.normal);
        if len == 0.0 {
            return Err(Status::InvalidArgument);
        }
        self.normal /= len;
        Ok(self)
    }

    /// Signed distance of `x` from the wall, positive inside the domain.
    #[inline(always)]
    pub fn distance(&self, x: Vec2) -> Real {
        (x - self.point).dot(&self.normal)
    }
}
