//! Shared helpers of the void-cell tests: lattice assemblies, workspaces,
//! a small deterministic random generator.
#![allow(dead_code)]

use dem2d::geom::{Mat2, Real, Shift, Vec2};
use dem2d::graph::{Assembly, Domain};
use dem2d::voidcell::{self, Motion, Options, VoidCells};
use dem2d::Result;

/// SplitMix64: deterministic, seedable.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> Real {
        (self.next_u64() >> 11) as Real / (1u64 << 53) as Real
    }
    /// Uniform in [-1, 1).
    pub fn sym(&mut self) -> Real {
        2.0 * self.unit() - 1.0
    }
}

/// An assembly owned by the test.
#[derive(Clone, Debug)]
pub struct Scene {
    pub x: Vec<Vec2>,
    pub r: Vec<Real>,
    pub pairs: Vec<[u32; 2]>,
    pub shifts: Vec<Shift>,
    pub forces: Vec<Real>,
    pub domain: Domain,
}

impl Scene {
    pub fn assembly(&self) -> Assembly<'_> {
        Assembly {
            positions: &self.x,
            radii: &self.r,
            pairs: &self.pairs,
            shifts: &self.shifts,
            forces: &self.forces,
            domain: self.domain,
        }
    }

    pub fn h(&self) -> Mat2 {
        self.domain.cell()
    }

    /// The same assembly as an open patch: the contacts across the periodic
    /// boundary dropped.
    pub fn open_patch(&self) -> Scene {
        let keep: Vec<usize> = (0..self.pairs.len())
            .filter(|c| self.shifts[*c] == [0, 0])
            .collect();
        Scene {
            pairs: keep.iter().map(|c| self.pairs[*c]).collect(),
            forces: keep.iter().map(|c| self.forces[*c]).collect(),
            shifts: Vec::new(),
            domain: Domain::Open,
            ..self.clone()
        }
    }

    /// Adds a contact bearing force `f`.
    pub fn contact(&mut self, i: u32, j: u32, n: Shift, f: Real) {
        self.pairs.push([i, j]);
        self.shifts.push(n);
        self.forces.push(f);
    }

    /// Applies `x -> F x` (and `h -> F h`).
    pub fn map(&mut self, f: &Mat2) {
        for x in &mut self.x {
            *x = f * *x;
        }
        if let Domain::Periodic(h) = self.domain {
            self.domain = Domain::Periodic(f * h);
        }
    }

    /// Open scene from positions (radius 0.5 each) and unit-force contacts.
    pub fn open(x: &[(Real, Real)], pairs: &[[u32; 2]]) -> Scene {
        Scene {
            x: x.iter().map(|p| Vec2::new(p.0, p.1)).collect(),
            r: vec![0.5; x.len()],
            pairs: pairs.to_vec(),
            shifts: vec![[0, 0]; pairs.len()],
            forces: vec![1.0; pairs.len()],
            domain: Domain::Open,
        }
    }
}

/// An 8-byte aligned workspace of at least `bytes` bytes.
pub struct Workspace(Vec<u64>);

impl Workspace {
    pub fn new(bytes: usize) -> Self {
        Workspace(vec![0u64; bytes.div_ceil(8)])
    }
    pub fn for_scene(s: &Scene) -> Self {
        Self::new(voidcell::workspace_size(s.x.len(), s.pairs.len()))
    }
    pub fn bytes(&mut self) -> &mut [u8] {
        let n = self.0.len() * 8;
        // SAFETY: a u64 buffer viewed as bytes: same memory, u8 has no
        // alignment or validity requirements.
        unsafe { core::slice::from_raw_parts_mut(self.0.as_mut_ptr() as *mut u8, n) }
    }
}

/// Runs the analysis on `s` with motion `u`, spins `w`, cell gradient `l`.
pub fn run<'a>(
    s: &'a Scene,
    u: &'a [Vec2],
    w: &'a [Real],
    l: Mat2,
    opts: &Options,
    ws: &'a mut Workspace,
) -> Result<VoidCells<'a>> {
    let m = Motion {
        motion: u,
        spins: w,
        cell_gradient: l,
    };
    voidcell::analyse(&s.assembly(), &m, opts, ws.bytes())
}

/// Periodic triangular lattice of `nx` by `ny` (even) disks of diameter
/// `d`, every nearest-neighbour pair in contact with unit force.
pub fn triangular(nx: usize, ny: usize, d: Real) -> Scene {
    assert!(ny % 2 == 0 && nx >= 3 && ny >= 4);
    let dy = d * 3f64.sqrt() / 2.0;
    let mut s = Scene {
        x: Vec::new(),
        r: vec![0.5 * d; nx * ny],
        pairs: Vec::new(),
        shifts: Vec::new(),
        forces: Vec::new(),
        domain: Domain::Periodic(Mat2::new(nx as Real * d, 0.0, 0.0, ny as Real * dy)),
    };
    let id = |i: i64, j: i64| -> (u32, Shift) {
        let (si, sj) = (i.div_euclid(nx as i64), j.div_euclid(ny as i64));
        let (ii, jj) = (i.rem_euclid(nx as i64), j.rem_euclid(ny as i64));
        (
            (jj as usize * nx + ii as usize) as u32,
            [si as i32, sj as i32],
        )
    };
    for j in 0..ny {
        for i in 0..nx {
            let off = if j % 2 == 1 { 0.5 } else { 0.0 };
            s.x.push(Vec2::new((i as Real + off) * d, j as Real * dy));
        }
    }
    for j in 0..ny as i64 {
        for i in 0..nx as i64 {
            let (a, _) = id(i, j);
            let ups = if j % 2 == 0 { [i - 1, i] } else { [i, i + 1] };
            for (ti, tj) in [(i + 1, j), (ups[0], j + 1), (ups[1], j + 1)] {
                let (b, n) = id(ti, tj);
                s.contact(a, b, n, 1.0);
            }
        }
    }
    s
}

/// [`triangular`] with each centre moved by up to `jitter * d` in each
/// coordinate, radii varied by up to 20 %, forces random in (0.5, 1.5) and
/// a fraction `drop` of the contacts made non-bearing (force 0).
pub fn perturbed(nx: usize, ny: usize, jitter: Real, drop: Real, seed: u64) -> Scene {
    let d = 1.0;
    let mut s = triangular(nx, ny, d);
    let mut rng = Rng(seed);
    for x in &mut s.x {
        *x += Vec2::new(rng.sym(), rng.sym()) * (jitter * d);
    }
    for r in &mut s.r {
        *r *= 1.0 + 0.2 * rng.sym();
    }
    for f in &mut s.forces {
        *f = if rng.unit() < drop {
            0.0
        } else {
            1.0 + 0.5 * rng.sym()
        };
    }
    s
}

/// Periodic square lattice of `n` by `n` unit-spaced disks with contacts to
/// the right and up neighbours.
pub fn square(n: usize) -> Scene {
    let mut s = Scene {
        x: Vec::new(),
        r: vec![0.5; n * n],
        pairs: Vec::new(),
        shifts: Vec::new(),
        forces: Vec::new(),
        domain: Domain::Periodic(Mat2::new(n as Real, 0.0, 0.0, n as Real)),
    };
    for j in 0..n {
        for i in 0..n {
            s.x.push(Vec2::new(i as Real, j as Real));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = (j * n + i) as u32;
            let right = (j * n + (i + 1) % n) as u32;
            let up = (((j + 1) % n) * n + i) as u32;
            s.contact(a, right, [(i + 1 == n) as i32, 0], 1.0);
            s.contact(a, up, [0, (j + 1 == n) as i32], 1.0);
        }
    }
    s
}

/// Affine motion `u = L x + c` of every particle.
pub fn affine(s: &Scene, l: &Mat2, c: Vec2) -> Vec<Vec2> {
    s.x.iter().map(|x| l * x + c).collect()
}

/// Frobenius norm of `a - b` over that of `b`.
pub fn rel_err(a: &Mat2, b: &Mat2) -> Real {
    (a - b).norm() / b.norm()
}
