//! Contact detection: a bin grid in scaled coordinates (valid on sheared
//! and stretched cells), a particle order along the bins, and a half
//! Verlet pair list with a skin.
//!
//! A pair `(i, j, n)` is listed when `|x_j + h n - x_i| < r_i + r_j + skin`
//! at the rebuild. Pairs are stored once (`i < j`) and sorted by `(i, j)`.
//! The list stays valid while the rebuild criterion of
//! [`list_still_valid`] holds.

use crate::cell::BinGrid;
use crate::geom::{shift_vec, singular_values, Mat2, Real, Shift, Vec2};
use crate::status::{Result, Status};
use crate::wall::Wall;

/// Orders particles by bin (row-major in scaled coordinates) with a
/// counting sort: `perm[new] = old`. `bin` (one per particle) and `counts`
/// (`grid.len() + 1` entries) are scratch; on return `counts[b]..counts[b+1]`
/// is the range of new indices in bin `b`.
pub fn sort_by_bin(
    grid: &BinGrid,
    x: &[Vec2],
    bin: &mut [u32],
    counts: &mut [u32],
    perm: &mut [u32],
) {
    let nb = grid.len();
    counts[..nb + 1].fill(0);
    for (k, p) in x.iter().enumerate() {
        let (bx, by) = grid.bin_of(*p);
        let b = by * grid.nx + bx;
        bin[k] = b;
        counts[b as usize + 1] += 1;
    }
    for b in 0..nb {
        counts[b + 1] += counts[b];
    }
    // Place using counts[b] as a cursor, then restore the starts.
    for (k, &b) in bin[..x.len()].iter().enumerate() {
        let c = &mut counts[b as usize];
        perm[*c as usize] = k as u32;
        *c += 1;
    }
    for b in (1..=nb).rev() {
        counts[b] = counts[b - 1];
    }
    counts[0] = 0;
}

/// Builds the half pair list of particles already ordered by
/// [`sort_by_bin`] (`starts` is its `counts`). Returns the number of pairs,
/// or [`Status::CapacityExceeded`] when `pairs` is too short.
///
/// Each particle scans the full 3x3 stencil (each row's bins as one index
/// range where no image shift splits it) and keeps the partners with a
/// larger index, so the list comes out sorted by `(i, j)` without a global
/// sort (each particle's few partners are insertion-sorted). A periodic grid
/// has at least three bins per direction, so the stencil bins are distinct
/// and every pair has exactly one image within range.
#[allow(clippy::too_many_arguments)]
pub fn build_pairs(
    grid: &BinGrid,
    h: &Mat2,
    x: &[Vec2],
    radius: &[Real],
    skin: Real,
    starts: &[u32],
    pairs: &mut [[u32; 2]],
    shifts: &mut [Shift],
) -> Result<usize> {
    let nx = grid.nx as i64;
    let ny = grid.ny as i64;
    let periodic = grid.periodic();
    let cap = pairs.len().min(shifts.len());
    let n = x.len().min(radius.len());
    let (x, radius) = (&x[..n], &radius[..n]);
    let mut np = 0usize;
    for by in 0..ny {
        for bx in 0..nx {
            let b = (by * nx + bx) as usize;
            let (k0, k1) = (starts[b] as usize, starts[b + 1] as usize);
            if k0 == k1 {
                continue;
            }
            // The stencil of this bin, once for all its particles: in each
            // of the three rows, the runs of neighbour bins with the same
            // image shift, whose particles are contiguous (bins are ordered
            // row by row), as index ranges with their shift vectors.
            let mut stencil = [(0usize, 0usize, [0i32; 2], Vec2::zeros()); 9];
            let mut ns = 0;
            for oy in -1i64..=1 {
                let mut cy = by + oy;
                let mut sy = 0;
                if periodic {
                    if cy < 0 {
                        cy += ny;
                        sy = -1;
                    } else if cy >= ny {
                        cy -= ny;
                        sy = 1;
                    }
                } else if cy < 0 || cy >= ny {
                    continue;
                }
                let row = cy * nx;
                // Columns bx-1..=bx+1 as runs (first column, last column,
                // x shift): the wrapped ends of a periodic row are runs of
                // their own.
                let mut runs = [(0i64, 0i64, 0i32); 3];
                let mut nr = 0;
                let (mut lo, mut hi) = (bx - 1, bx + 1);
                if bx == 0 {
                    if periodic {
                        runs[nr] = (nx - 1, nx - 1, -1);
                        nr += 1;
                    }
                    lo = 0;
                }
                let wrap_right = bx + 1 >= nx;
                if wrap_right {
                    hi = nx - 1;
                }
                runs[nr] = (lo, hi, 0);
                nr += 1;
                if wrap_right && periodic {
                    runs[nr] = (0, 0, 1);
                    nr += 1;
                }
                for &(c0, c1, sx) in &runs[..nr] {
                    let (l0, l1) = (
                        starts[(row + c0) as usize] as usize,
                        (starts[(row + c1) as usize + 1] as usize).min(n),
                    );
                    // Only partners with a larger index are kept.
                    if l1 > k0 + 1 {
                        let sh = [sx, sy];
                        stencil[ns] = (l0, l1, sh, shift_vec(h, sh));
                        ns += 1;
                    }
                }
            }
            for k in k0..k1.min(n) {
                let (xk, rk) = (x[k], radius[k]);
                let first = np;
                for &(l0, l1, sh, sv) in &stencil[..ns] {
                    for l in l0.max(k + 1)..l1 {
                        let d = x[l] + sv - xk;
                        let reach = rk + radius[l] + skin;
                        // Written always, kept when in reach: whether a
                        // candidate is in reach is not predictable, so it
                        // is not a branch.
                        if np < cap {
                            pairs[np] = [k as u32, l as u32];
                            shifts[np] = sh;
                        }
                        np += (d.norm_squared() < reach * reach) as usize;
                    }
                }
                if np > cap {
                    return Err(Status::CapacityExceeded);
                }
                sort_pairs(&mut pairs[first..np], &mut shifts[first..np]);
            }
        }
    }
    Ok(np)
}

/// Insertion-sorts a short pair list by `(i, j)`, keeping each shift with
/// its pair.
pub fn sort_pairs(pairs: &mut [[u32; 2]], shifts: &mut [Shift]) {
    for k in 1..pairs.len() {
        let key = pairs[k];
        let sh = shifts[k];
        let mut m = k;
        while m > 0 && pairs[m - 1] > key {
            pairs[m] = pairs[m - 1];
            shifts[m] = shifts[m - 1];
            m -= 1;
        }
        pairs[m] = key;
        shifts[m] = sh;
    }
}

/// Index of pair `(i, j)` in a sorted list, by binary search.
#[inline]
pub fn find_pair(pairs: &[[u32; 2]], i: u32, j: u32) -> Option<usize> {
    pairs.binary_search(&[i, j]).ok()
}

/// Builds the disk-wall pair list: disks within `r + skin` of a wall (of
/// its nearest point, [`Wall::contact`]).
pub fn build_wall_pairs(
    walls: &[Wall],
    x: &[Vec2],
    radius: &[Real],
    skin: Real,
    pairs: &mut [[u32; 2]],
) -> Result<usize> {
    let mut np = 0;
    for (k, (p, r)) in x.iter().zip(radius).enumerate() {
        for (w, wall) in walls.iter().enumerate() {
            if wall.contact(*p).distance < r + skin {
                if np == pairs.len() {
                    return Err(Status::CapacityExceeded);
                }
                pairs[np] = [k as u32, w as u32];
                np += 1;
            }
        }
    }
    Ok(np)
}

/// The rebuild criterion. Since the last rebuild the cell map is
/// `F = h h_ref^-1` and every particle has moved by at most `delta` beyond
/// the affine map (`|x_i - F x_i,ref| <= delta`) and every wall by at most
/// `wall_shift`. A pair that was not listed had `|b_ref| >= r_i + r_j + skin`;
/// now `|b| >= s_min(F) |b_ref| - 2 delta`, so no new contact can have formed
/// while `s_min skin - max(0, 1 - s_min) 2 r_max >= 2 delta` (with `s_min` the
/// smallest singular value of `F`), and no disk-wall contact while
/// `delta + wall_shift <= skin`.
pub fn list_still_valid(f: &Mat2, r_max: Real, skin: Real, delta: Real, wall_shift: Real) -> bool {
    let (_, s_min) = singular_values(f);
    let slack = s_min * skin - (1.0 - s_min).max(0.0) * 2.0 * r_max;
    slack >= 2.0 * delta && delta + wall_shift <= skin
}

/// The smallest skin for which a list built now passes
/// [`list_still_valid`] after a step with cell map `f`, particle
/// displacements beyond the affine map of at most `delta` and wall
/// displacements of at most `wall_shift` (widened by a relative 1e-9 so that
/// rounding does not undo it).
pub fn skin_for_step(f: &Mat2, r_max: Real, delta: Real, wall_shift: Real) -> Real {
    let (_, s_min) = singular_values(f);
    let shrink = (1.0 - s_min).max(0.0) * 2.0 * r_max;
    let s = ((2.0 * delta + shrink) / s_min).max(delta + wall_shift);
    s * (1.0 + 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sort_pairs_orders_with_shifts() {
        let mut p = [[3, 4], [0, 2], [0, 1], [3, 1]];
        let mut s = [[1, 0], [0, 1], [0, 0], [-1, -1]];
        sort_pairs(&mut p, &mut s);
        assert_eq!(p, [[0, 1], [0, 2], [3, 1], [3, 4]]);
        assert_eq!(s, [[0, 0], [0, 1], [-1, -1], [1, 0]]);
        assert_eq!(find_pair(&p, 3, 1), Some(2));
        assert_eq!(find_pair(&p, 2, 3), None);
    }

    #[test]
    fn the_skin_for_a_step_passes_the_criterion() {
        for (f, r_max, delta, wall) in [
            (Mat2::identity(), 0.7, 1e-3, 0.0),
            (Mat2::identity(), 0.7, 0.0, 0.0),
            (Mat2::new(0.99, 0.01, 0.0, 1.02), 0.7, 3e-2, 0.0),
            (Mat2::new(1.0, 0.0, 0.0, 0.999), 0.5, 1e-4, 0.2),
        ] {
            let s = skin_for_step(&f, r_max, delta, wall);
            assert!(list_still_valid(&f, r_max, s, delta, wall));
            // And hardly more than needed.
            let less = s * (1.0 - 1e-6);
            assert!(s == 0.0 || !list_still_valid(&f, r_max, less, delta, wall));
        }
    }

    #[test]
    fn criterion_is_conservative_under_compression() {
        let id = Mat2::identity();
        assert!(list_still_valid(&id, 1.0, 0.2, 0.09, 0.0));
        assert!(!list_still_valid(&id, 1.0, 0.2, 0.11, 0.0));
        // 1 % compression eats 0.02 of the 0.2 skin for r_max = 1.
        let c = Mat2::new(0.99, 0.0, 0.0, 1.0);
        assert!(!list_still_valid(&c, 1.0, 0.2, 0.09, 0.0));
        assert!(list_still_valid(&c, 1.0, 0.2, 0.08, 0.0));
    }
}
