//! The walled-specimen experiment of Li et al., "On the internal structure
//! quantification for granular constitutive modelling": disks deposited
//! under gravity in a rectangular box, the deposit trimmed by a convex
//! polygon (a hexagon, or a dodecagon), consolidated to a mean pressure by
//! the polygon's walls, then sheared in the vertical direction at constant
//! mean pressure in quasi-static increments.
//!
//! The polygon's sides are wall segments ([`Wall::segment`]) whose vertices
//! follow one homogeneous deformation about the polygon's centre: each
//! vertex `x` moves at `L (x - c)`, so the walls stay a polygon and the
//! specimen's deformation gradient is `L` (the boundary control of Li, Yu
//! et al. 2013, which the paper uses). `L = diag(L11, L22)`: the vertical
//! rate is programmed, the horizontal one is servo-controlled from the
//! stress the walls carry so that `p = (sigma1 + sigma2) / 2` stays at its
//! target.
//!
//! Signs: the crate's stress is tension-positive; the records give Li's
//! compression-positive principal stresses and strains beside it.
//! Strains are engineering strains of the homogeneous deformation `F =
//! diag(f11, f22)` from the state where shearing starts: `eps1 = 1 - f22`
//! (vertical), `eps2 = 1 - f11`, `eps_v = 1 - f11 f22 = 1 - A / A0`
//! (exactly the area change), `eps_q = eps1 - eps2`.

use super::servo::{Equilibrium, Servo};
use crate::geom::{Mat2, Real, Vec2};
use crate::scene::Scene;
use crate::status::{Result, Status};
use crate::wall::Wall;

/// Most sides a specimen polygon may have.
pub const MAX_SIDES: usize = 12;

/// The vertices of a regular polygon of `sides` sides with circumradius
/// `radius` about `centre`, counter-clockwise and with a flat top and
/// bottom (a side across the top for any even count), into `out[..sides]`.
/// `InvalidArgument` for fewer than three sides or more than
/// [`MAX_SIDES`] (or than `out` holds), `NonPositiveValue` for a radius
/// that is not positive.
pub fn regular_polygon(sides: usize, radius: Real, centre: Vec2, out: &mut [Vec2]) -> Result<()> {
    if !(3..=MAX_SIDES).contains(&sides) || out.len() < sides {
        return Err(Status::InvalidArgument);
    }
    if !radius.is_finite() || !centre.x.is_finite() || !centre.y.is_finite() {
        return Err(Status::NonFiniteInput);
    }
    if radius <= 0.0 {
        return Err(Status::NonPositiveValue);
    }
    let pi = core::f64::consts::PI;
    let first = 0.5 * pi - pi / sides as Real;
    for (k, v) in out[..sides].iter_mut().enumerate() {
        let t = first + 2.0 * pi * k as Real / sides as Real;
        *v = centre + Vec2::new(libm::cos(t), libm::sin(t)) * radius;
    }
    Ok(())
}

/// Signed area of a polygon (positive counter-clockwise), by the shoelace
/// formula relative to its first vertex.
pub fn polygon_area(v: &[Vec2]) -> Real {
    if v.len() < 3 {
        return 0.0;
    }
    let o = v[0];
    let mut s = 0.0;
    for k in 1..v.len() - 1 {
        let (a, b) = (v[k] - o, v[k + 1] - o);
        s += a.x * b.y - a.y * b.x;
    }
    0.5 * s
}

/// Whether a disk at `x` of radius `r` lies entirely inside the convex,
/// counter-clockwise polygon `v` (clear of every side's line).
pub fn disk_inside(v: &[Vec2], x: Vec2, r: Real) -> bool {
    (0..v.len()).all(|k| {
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        let t = b - a;
        let n = Vec2::new(-t.y, t.x) / crate::geom::norm(t);
        (x - a).dot(&n) >= r
    })
}

/// Diameters uniformly distributed in number over `(d_min, d_max)`, from
/// `seed`, into `out`.
pub fn uniform_diameters(d_min: Real, d_max: Real, seed: u64, out: &mut [Real]) -> Result<()> {
    if !d_min.is_finite() || !d_max.is_finite() {
        return Err(Status::NonFiniteInput);
    }
    if d_min <= 0.0 {
        return Err(Status::NonPositiveValue);
    }
    if d_max < d_min {
        return Err(Status::InvalidArgument);
    }
    let mut rng = super::rng::SplitMix64::new(seed);
    for d in out {
        *d = d_min + (d_max - d_min) * rng.uniform();
    }
    Ok(())
}

/// The triangular grid of [`place_in_rectangle`] for disks up to `d_max` in
/// a `w` x `h` rectangle: `(columns, rows)`, rows `sqrt(3)/2 d_max` apart
/// and every other row shifted by half a pitch.
pub fn rectangle_grid(d_max: Real, w: Real, h: Real) -> (usize, usize) {
    let row = 0.5 * libm::sqrt(3.0) * d_max;
    let cols = libm::floor((w - 0.5 * d_max) / d_max).max(0.0) as usize;
    let rows = if h >= d_max {
        1 + libm::floor((h - d_max) / row) as usize
    } else {
        0
    };
    (cols, rows)
}

/// Positions for `diameters` in the rectangle `[x0, x0 + w] x [y0, y0 + h]`
/// without overlap: a triangular grid of pitch `max(diameters)`
/// ([`rectangle_grid`]), its slots taken in a seeded random order, each disk
/// jittered at random within the room its slot leaves it. `slots` is
/// scratch of `columns * rows` entries; `CapacityExceeded` when the grid
/// holds fewer slots than disks.
pub fn place_in_rectangle(
    diameters: &[Real],
    corner: Vec2,
    w: Real,
    h: Real,
    seed: u64,
    slots: &mut [u32],
    out: &mut [Vec2],
) -> Result<()> {
    if out.len() != diameters.len() {
        return Err(Status::LengthMismatch);
    }
    let d_max = diameters.iter().cloned().fold(0.0, Real::max);
    if !(d_max > 0.0 && d_max.is_finite() && w.is_finite() && h.is_finite()) {
        return Err(Status::InvalidArgument);
    }
    let (cols, rows) = rectangle_grid(d_max, w, h);
    if slots.len() != cols * rows {
        return Err(Status::LengthMismatch);
    }
    if diameters.len() > cols * rows {
        return Err(Status::CapacityExceeded);
    }
    for (k, s) in slots.iter_mut().enumerate() {
        *s = k as u32;
    }
    let mut rng = super::rng::SplitMix64::new(seed);
    rng.shuffle(slots);
    let row_pitch = 0.5 * libm::sqrt(3.0) * d_max;
    for ((d, x), &s) in diameters.iter().zip(out.iter_mut()).zip(slots.iter()) {
        let (col, row) = (s as usize % cols, s as usize / cols);
        let shift = if row % 2 == 1 { 0.5 * d_max } else { 0.0 };
        let centre = corner
            + Vec2::new(
                0.5 * d_max + shift + col as Real * d_max,
                0.5 * d_max + row as Real * row_pitch,
            );
        // Neighbours on the triangular grid are `d_max` apart: a disk may
        // move by half of what its diameter leaves of that in any direction.
        let room = 0.5 * (d_max - d);
        let (a, rho) = (
            2.0 * core::f64::consts::PI * rng.uniform(),
            room * libm::sqrt(rng.uniform()),
        );
        *x = centre + Vec2::new(libm::cos(a), libm::sin(a)) * rho;
    }
    Ok(())
}

/// A polygon specimen in a scene: its sides are the scene's walls
/// `first_wall..first_wall + sides`, side `k` running from vertex `k` to
/// vertex `k + 1`. It is plain data (`Copy`), so a checkpoint stores it
/// beside the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Specimen {
    /// Number of sides.
    pub sides: usize,
    /// Index of the first side's wall.
    pub first_wall: usize,
    /// The centre the vertices move about (length).
    pub centre: Vec2,
    /// Vertices of the reference state of the strains (length).
    pub reference: [Vec2; MAX_SIDES],
}

impl Specimen {
    /// Adds the sides of the convex, counter-clockwise polygon `vertices`
    /// to `scene` as wall segments; the reference state is this one and the
    /// centre the polygon's centroid. `InvalidArgument` for a polygon with
    /// fewer than three or more than [`MAX_SIDES`] vertices, a clockwise or
    /// a non-convex one; `CapacityExceeded` when the scene has no room for
    /// every side. On an error no wall is added.
    pub fn add_to(scene: &mut Scene, vertices: &[Vec2]) -> Result<Specimen> {
        let k = vertices.len();
        if !(3..=MAX_SIDES).contains(&k) {
            return Err(Status::InvalidArgument);
        }
        for i in 0..k {
            let (a, b, c) = (vertices[i], vertices[(i + 1) % k], vertices[(i + 2) % k]);
            let (u, v) = (b - a, c - b);
            if u.x * v.y - u.y * v.x <= 0.0 {
                return Err(Status::InvalidArgument);
            }
        }
        if scene.capacities().walls - scene.walls().len() < k {
            return Err(Status::CapacityExceeded);
        }
        let mut reference = [Vec2::zeros(); MAX_SIDES];
        reference[..k].copy_from_slice(vertices);
        let centre = centroid(vertices);
        let first_wall = scene.walls().len();
        for i in 0..k {
            scene.add_wall(Wall::segment(vertices[i], vertices[(i + 1) % k])?)?;
        }
        Ok(Specimen {
            sides: k,
            first_wall,
            centre,
            reference,
        })
    }

    /// The current vertices into `out[..sides]`.
    pub fn vertices(&self, scene: &Scene, out: &mut [Vec2]) {
        let w = &scene.walls()[self.first_wall..self.first_wall + self.sides];
        for (o, w) in out.iter_mut().zip(w) {
            *o = w.point;
        }
    }

    /// Area of the polygon now (length^2).
    pub fn area(&self, scene: &Scene) -> Real {
        let mut v = [Vec2::zeros(); MAX_SIDES];
        self.vertices(scene, &mut v);
        polygon_area(&v[..self.sides])
    }

    /// Area of the reference polygon (length^2).
    pub fn reference_area(&self) -> Real {
        polygon_area(&self.reference[..self.sides])
    }

    /// Makes the current state the reference of the strains.
    pub fn set_reference(&mut self, scene: &Scene) {
        let mut v = [Vec2::zeros(); MAX_SIDES];
        self.vertices(scene, &mut v);
        self.reference = v;
    }

    /// The stretches `(f11, f22)` of the homogeneous deformation from the
    /// reference: the polygon's widths and heights over the reference ones.
    pub fn stretch(&self, scene: &Scene) -> (Real, Real) {
        let mut v = [Vec2::zeros(); MAX_SIDES];
        self.vertices(scene, &mut v);
        let ext = |p: &[Vec2]| {
            let (mut lo, mut hi) = (p[0], p[0]);
            for q in p {
                lo = Vec2::new(lo.x.min(q.x), lo.y.min(q.y));
                hi = Vec2::new(hi.x.max(q.x), hi.y.max(q.y));
            }
            hi - lo
        };
        let (now, then) = (ext(&v[..self.sides]), ext(&self.reference[..self.sides]));
        (now.x / then.x, now.y / then.y)
    }

    /// Moves every vertex at `l (x - centre)` from the next step on (a
    /// homogeneous deformation of velocity gradient `l`, 1 / time).
    pub fn drive(&self, scene: &mut Scene, l: Mat2) -> Result<()> {
        for k in 0..self.sides {
            let w = scene.walls()[self.first_wall + k];
            let (va, vb) = (l * (w.point - self.centre), l * (w.end - self.centre));
            scene.set_wall_end_velocities(self.first_wall + k, va, vb)?;
        }
        Ok(())
    }

    /// What the walls' servos read: the average stress from every contact
    /// over the polygon ([`Scene::stress_in_area`], tension positive) and
    /// the moduli `(C11, C22)` its error is divided by: the affine modulus
    /// of the disk-disk contacts plus the instant response of the wall
    /// contacts' own terms, `(1 / V) sum kn rho |(x_c - c)_i n_i| n_i^2`
    /// (`rho` the lever from the contact point to the disk's centre).
    ///
    /// The servos read the contact stress, not the stress the walls carry
    /// ([`Specimen::wall_stress`]; the two agree in equilibrium). The wall
    /// stress answers a move of the walls at once, through the wall
    /// contacts alone, `R / d` times more stiffly than the packing (30 to
    /// 70 times for these specimens), and only later, when the disks have
    /// followed (a wave's crossing, hundreds of steps), with the packing's
    /// stiffness. Against the packing's modulus the servo overshot every
    /// step; against the walls' own it was stable step by step but, summed
    /// over that delay, overshot again in the paper's specimen and never
    /// settled (2 10^6 steps of consolidation at 5 % off the target). The
    /// contact stress weighs each wall contact by its lever `rho`, so its
    /// instant response is of the packing's order, and the affine modulus
    /// bounds the rest, as for the periodic cell's servo.
    pub fn servo_state(&self, scene: &Scene) -> (Mat2, (Real, Real)) {
        let area = self.area(scene);
        let (s, (c1, c2)) = scene.stress_and_moduli_in_area(area);
        let (w1, w2) = self.wall_moduli(scene, area);
        (s, (c1 + w1, c2 + w2))
    }

    /// The moduli of [`Specimen::servo_state`] alone.
    pub fn servo_moduli(&self, scene: &Scene) -> (Real, Real) {
        let area = self.area(scene);
        let (c1, c2) = scene.affine_moduli_in_area(area);
        let (w1, w2) = self.wall_moduli(scene, area);
        (c1 + w1, c2 + w2)
    }

    fn wall_moduli(&self, scene: &Scene, area: Real) -> (Real, Real) {
        let (kn, _) = scene.params().model.stiffness();
        let vol = area * scene.params().thickness;
        let x = scene.positions();
        let (mut w1, mut w2) = (0.0, 0.0);
        for t in scene.wall_touches() {
            let r = t.point - self.centre;
            let rho = (x[t.disk] - t.point).dot(&t.normal);
            let n = t.normal;
            w1 += kn * rho * (r.x * n.x).abs() * n.x * n.x;
            w2 += kn * rho * (r.y * n.y).abs() * n.y * n.y;
        }
        (w1 / vol, w2 / vol)
    }

    /// Average stress from the walls' contacts over the polygon
    /// ([`Scene::wall_stress`] about the centre), tension positive.
    pub fn wall_stress(&self, scene: &Scene) -> Mat2 {
        scene.wall_stress(self.centre, self.area(scene))
    }

    /// Average stress from every contact over the polygon
    /// ([`Scene::stress_in_area`]), tension positive.
    pub fn contact_stress(&self, scene: &Scene) -> Mat2 {
        scene.stress_in_area(self.area(scene))
    }
}

fn centroid(v: &[Vec2]) -> Vec2 {
    let o = v[0];
    let (mut a, mut c) = (0.0, Vec2::zeros());
    for k in 1..v.len() - 1 {
        let (p, q) = (v[k] - o, v[k + 1] - o);
        let t = p.x * q.y - p.y * q.x;
        a += t;
        c += (p + q) * t;
    }
    o + c / (3.0 * a)
}

/// Li's stress measures of a tension-positive stress `s`: the principal
/// stresses compression positive, `sigma1 >= sigma2`, `p = (sigma1 +
/// sigma2) / 2`, `q = sigma1 - sigma2` and `eta = q / p` (0 when `p` is
/// not positive).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StressMeasures {
    /// Major principal stress, compression positive.
    pub sigma1: Real,
    /// Minor principal stress, compression positive.
    pub sigma2: Real,
    /// Mean stress `(sigma1 + sigma2) / 2`.
    pub p: Real,
    /// Deviator `sigma1 - sigma2`.
    pub q: Real,
    /// Stress ratio `q / p = 2 sin(phi)`.
    pub eta: Real,
}

impl StressMeasures {
    /// The measures of the symmetric part of `s` (tension positive).
    pub fn of(s: &Mat2) -> StressMeasures {
        let (a, b, c) = (-s[(0, 0)], -0.5 * (s[(0, 1)] + s[(1, 0)]), -s[(1, 1)]);
        let mean = 0.5 * (a + c);
        let rad = libm::hypot(0.5 * (a - c), b);
        let (s1, s2) = (mean + rad, mean - rad);
        StressMeasures {
            sigma1: s1,
            sigma2: s2,
            p: mean,
            q: s1 - s2,
            eta: if mean > 0.0 { (s1 - s2) / mean } else { 0.0 },
        }
    }

    /// The mobilised friction angle `asin(eta / 2)` (radians).
    pub fn friction_angle(&self) -> Real {
        libm::asin((0.5 * self.eta).clamp(-1.0, 1.0))
    }
}

/// Progress of a servo-controlled phase, for a caller's display.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallProgress {
    /// Steps so far.
    pub steps: u64,
    /// Mean stress from the contacts (compression positive).
    pub pressure: Real,
    /// Unbalanced-force ratio of the last step.
    pub unbalanced_ratio: Real,
}

/// Where a servo-controlled phase ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallReport {
    /// Steps taken.
    pub steps: u64,
    /// Mean stress from the contacts at the end (compression positive).
    pub pressure: Real,
    /// Unbalanced-force ratio at the end.
    pub unbalanced_ratio: Real,
    /// Whether the equilibrium criterion was met within the step cap.
    pub converged: bool,
}

/// Consolidation of a specimen to an isotropic stress by its walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Consolidation {
    /// Target stress, the same in both directions (compression positive).
    pub pressure: Real,
    /// The servo on each direction's rate, against the moduli of
    /// [`Specimen::servo_state`] (see [`Servo`]).
    pub servo: Servo,
    /// The equilibrium to reach: met in two successive steps after
    /// `min_steps`, both normal stresses within `stress_tolerance` of the
    /// target.
    pub equilibrium: Equilibrium,
    /// Most steps of the whole consolidation (its own cap: the approach
    /// from a trimmed deposit takes longer than a relaxation).
    pub max_steps: u64,
}

/// Brings the specimen to an isotropic stress `c.pressure` and on to
/// equilibrium: two servos, one per direction, steer the walls' rates
/// `L11` and `L22` from the contact stress's `sigma11` and `sigma22`
/// ([`Specimen::servo_state`]) every step (a deposit is anisotropic, and an isotropic strain would keep its
/// anisotropy); equilibrium holds both within `stress_tolerance` of the
/// target. `progress` is
/// called every 100 steps. The walls are at rest when it returns.
pub fn consolidate<F: FnMut(&WallProgress)>(
    scene: &mut Scene,
    spec: &Specimen,
    c: &Consolidation,
    dt: Real,
    mut progress: F,
) -> Result<WallReport> {
    let (p_target, servo, eq, max_steps) = (c.pressure, &c.servo, &c.equilibrium, c.max_steps);
    servo.validate()?;
    eq.validate()?;
    if !(p_target.is_finite() && dt.is_finite()) {
        return Err(Status::NonFiniteInput);
    }
    if p_target <= 0.0 || dt <= 0.0 {
        return Err(Status::NonPositiveValue);
    }
    let r = (|| {
        let mut steps = 0u64;
        let mut settled = 0u32;
        loop {
            let (ws, (c1, c2)) = spec.servo_state(scene);
            let p = StressMeasures::of(&ws).p;
            let st = *scene.last_stats();
            // Both normal stresses on the target: an isotropic state.
            let err = (-ws[(0, 0)] - p_target)
                .abs()
                .max((-ws[(1, 1)] - p_target).abs())
                / p_target;
            if steps >= eq.min_steps && steps > 0 && eq.met(&st, err) {
                settled += 1;
                if settled >= 2 {
                    return Ok(report(steps, p, &st, true));
                }
            } else {
                settled = 0;
            }
            if steps >= max_steps {
                return Ok(report(steps, p, &st, false));
            }
            let r1 = servo.rate(ws[(0, 0)], -p_target, c1, dt);
            let r2 = servo.rate(ws[(1, 1)], -p_target, c2, dt);
            spec.drive(scene, Mat2::new(r1, 0.0, 0.0, r2))?;
            let st = scene.step(dt)?;
            steps += 1;
            if steps % 100 == 0 {
                progress(&WallProgress {
                    steps,
                    pressure: p,
                    unbalanced_ratio: st.unbalanced_ratio,
                });
            }
        }
    })();
    spec.drive(scene, Mat2::zeros())?;
    r
}

fn report(steps: u64, p: Real, st: &crate::scene::StepStats, converged: bool) -> WallReport {
    WallReport {
        steps,
        pressure: p,
        unbalanced_ratio: st.unbalanced_ratio,
        converged,
    }
}

/// The shearing program: vertical compression in equal increments at
/// constant mean pressure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shearing {
    /// Vertical compressive strain per increment (`eps1`, > 0).
    pub increment: Real,
    /// Steps over which one increment is applied (>= 1).
    pub apply_steps: u32,
    /// The pressure servo on the horizontal rate.
    pub servo: Servo,
    /// Equilibrium after each increment (the pressure error relative to
    /// the target).
    pub equilibrium: Equilibrium,
}

impl Shearing {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        super::servo::validate_increments(
            self.increment,
            self.apply_steps,
            &self.servo,
            &self.equilibrium,
        )
    }
}

/// What one shearing increment did and where it ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearRecord {
    /// Increment number, from 1 (0: the state shearing starts from).
    pub index: u64,
    /// Vertical strain `eps1 = 1 - f22`, compression positive.
    pub eps1: Real,
    /// Horizontal strain `eps2 = 1 - f11`, compression positive.
    pub eps2: Real,
    /// Volumetric strain `1 - A / A0`, compression positive.
    pub eps_v: Real,
    /// Deviatoric strain `eps1 - eps2`.
    pub eps_q: Real,
    /// Average stress from the walls (tension positive).
    pub wall_stress: Mat2,
    /// Average stress from the contacts over the polygon (tension positive).
    pub contact_stress: Mat2,
    /// Li's measures of the contact stress (the stress the servos hold).
    pub measures: StressMeasures,
    /// Void ratio `A / A_solid - 1`.
    pub void_ratio: Real,
    /// Steps taken in this increment (apply plus relaxation).
    pub steps: u64,
    /// Unbalanced-force ratio at the end.
    pub unbalanced_ratio: Real,
    /// Coordination number `2 N_c / N` of the disk-disk contacts with a
    /// normal force (all disks counted).
    pub coordination: Real,
    /// Kinetic energy at the end.
    pub kinetic_energy: Real,
    /// Relative error of `p` against its target at the end.
    pub pressure_error: Real,
    /// Whether the equilibrium criterion was met within the step cap.
    pub converged: bool,
    /// Contact-normal anisotropy `d^c` and its major direction (radians
    /// from the x axis) of the disk-disk contacts (Li et al., eq. 3, Fig.
    /// 4a); NaN when there are too few contacts for a fit.
    pub contact_anisotropy: (Real, Real),
    /// Force anisotropy `B^f` and its major direction (Li et al., eq. 2,
    /// Fig. 4b), from the stress-force-fabric decomposition of the
    /// disk-disk contacts.
    pub force_anisotropy: (Real, Real),
    /// Fraction of the touching disk-disk contacts that slide, `|f_t| >=
    /// (1 - 1e-9) mu f_n` (0 for frictionless disks, whose contacts carry
    /// no tangential force).
    pub sliding_fraction: Real,
}

/// The contact-normal and force anisotropies of the disk-disk contacts,
/// NaN where the decomposition refuses them.
fn anisotropies(scene: &Scene, area: Real) -> ((Real, Real), (Real, Real)) {
    let vol = area * scene.params().thickness;
    match crate::fabric::stress_force_fabric(&scene.contacts(), vol) {
        Ok(d) => (
            (d.normal.anisotropy.magnitude, d.normal.anisotropy.direction),
            (d.force.anisotropy.magnitude, d.force.anisotropy.direction),
        ),
        Err(_) => ((Real::NAN, Real::NAN), (Real::NAN, Real::NAN)),
    }
}

/// Fraction of the disk-disk contacts with a normal force that slide.
fn sliding_fraction(scene: &Scene) -> Real {
    let mu = match scene.params().model {
        crate::scene::ContactModel::LinearCoulomb(l) => l.mu,
        crate::scene::ContactModel::Frictionless(_) => return 0.0,
    };
    let (mut n, mut sliding) = (0usize, 0usize);
    for f in scene.pair_forces() {
        if f[0] > 0.0 {
            n += 1;
            if f[1].abs() >= (1.0 - 1e-9) * mu * f[0] {
                sliding += 1;
            }
        }
    }
    if n == 0 {
        0.0
    } else {
        sliding as Real / n as Real
    }
}

/// A shearing test in progress; plain data (`Copy`), so a checkpoint
/// stores it beside the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearRun {
    /// The program.
    pub program: Shearing,
    /// The specimen (its reference is the state shearing started from).
    pub specimen: Specimen,
    /// Target mean stress (compression positive).
    pub p_target: Real,
    /// Increments done.
    pub done: u64,
}

impl ShearRun {
    /// Starts a test from the scene's current (consolidated) state, which
    /// becomes the reference of the strains; the target mean stress is
    /// `p_target`.
    pub fn start(
        scene: &Scene,
        mut specimen: Specimen,
        program: Shearing,
        p_target: Real,
    ) -> Result<ShearRun> {
        program.validate()?;
        if !p_target.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if p_target <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        specimen.set_reference(scene);
        Ok(ShearRun {
            program,
            specimen,
            p_target,
            done: 0,
        })
    }

    /// The record of the scene's current state as increment `index`.
    pub fn record(&self, scene: &Scene, index: u64, steps: u64, converged: bool) -> ShearRecord {
        let sp = &self.specimen;
        let (f11, f22) = sp.stretch(scene);
        let area = sp.area(scene);
        let ws = sp.wall_stress(scene);
        let cs = sp.contact_stress(scene);
        let m = StressMeasures::of(&cs);
        let st = *scene.last_stats();
        let solid = scene.solid_area();
        let (contact_anisotropy, force_anisotropy) = anisotropies(scene, area);
        ShearRecord {
            index,
            eps1: 1.0 - f22,
            eps2: 1.0 - f11,
            eps_v: 1.0 - area / sp.reference_area(),
            eps_q: f11 - f22,
            wall_stress: ws,
            contact_stress: cs,
            measures: m,
            void_ratio: area / solid - 1.0,
            steps,
            unbalanced_ratio: st.unbalanced_ratio,
            coordination: scene.coordination(),
            kinetic_energy: st.kinetic_translational + st.kinetic_rotational,
            pressure_error: (m.p - self.p_target).abs() / self.p_target,
            converged,
            contact_anisotropy,
            force_anisotropy,
            sliding_fraction: sliding_fraction(scene),
        }
    }

    /// Applies the next increment and relaxes the scene (time step `dt`).
    /// The modulus the servo divides by ([`Specimen::servo_moduli`]) is
    /// taken once per increment (it changes little within one, and a pass
    /// over every contact per step would cost as much as the step's force
    /// loop). On a step error
    /// the scene is at its last good state, the walls are at rest and the
    /// increment is not counted.
    pub fn increment(&mut self, scene: &mut Scene, dt: Real) -> Result<ShearRecord> {
        let r = self.run_increment(scene, dt);
        self.specimen.drive(scene, Mat2::zeros())?;
        r
    }

    fn lateral_rate(&self, scene: &Scene, c11: Real, dt: Real) -> (Real, Real) {
        let p = StressMeasures::of(&self.specimen.contact_stress(scene)).p;
        let rate = self.program.servo.rate(-p, -self.p_target, 0.5 * c11, dt);
        (rate, (p - self.p_target).abs() / self.p_target)
    }

    fn run_increment(&mut self, scene: &mut Scene, dt: Real) -> Result<ShearRecord> {
        let pr = self.program;
        let sp = self.specimen;
        let k = self.done + 1;
        let f22_target = 1.0 - k as Real * pr.increment;
        if f22_target <= 0.0 {
            return Err(Status::InvalidArgument);
        }
        let (c11, _) = sp.servo_moduli(scene);
        let n = pr.apply_steps;
        let mut steps = 0u64;
        for i in 0..n {
            let (_, f22) = sp.stretch(scene);
            let l22 = (libm::pow(f22_target / f22, 1.0 / (n - i) as Real) - 1.0) / dt;
            let (l11, _) = self.lateral_rate(scene, c11, dt);
            sp.drive(scene, Mat2::new(l11, 0.0, 0.0, l22))?;
            scene.step(dt)?;
            steps += 1;
        }
        let eq = pr.equilibrium;
        let mut settled = 0u32;
        let mut relax = 0u64;
        let converged = loop {
            let (l11, err) = self.lateral_rate(scene, c11, dt);
            let st = *scene.last_stats();
            if relax >= eq.min_steps && eq.met(&st, err) {
                settled += 1;
                if settled >= 2 {
                    break true;
                }
            } else {
                settled = 0;
            }
            if relax >= eq.max_steps {
                break false;
            }
            sp.drive(scene, Mat2::new(l11, 0.0, 0.0, 0.0))?;
            scene.step(dt)?;
            relax += 1;
        };
        steps += relax;
        self.done = k;
        Ok(self.record(scene, k, steps, converged))
    }
}

/// When a deposit counts as settled: the kinetic energy per disk below
/// `kinetic_fraction` of the mean disk's weight times its diameter
/// (`m g d`), and the unbalanced-force ratio below `unbalanced_ratio`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settling {
    /// Kinetic energy per disk over `m g d` of the mean disk.
    pub kinetic_fraction: Real,
    /// Mean unbalanced force over mean contact force.
    pub unbalanced_ratio: Real,
    /// Fewest steps (the fall itself).
    pub min_steps: u64,
    /// Most steps; the deposit is reported as not settled beyond.
    pub max_steps: u64,
}

/// Where a deposition ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleReport {
    /// Steps taken.
    pub steps: u64,
    /// Kinetic energy per disk over `m g d` at the end.
    pub kinetic_fraction: Real,
    /// Unbalanced-force ratio at the end.
    pub unbalanced_ratio: Real,
    /// Whether the criterion was met within the step cap.
    pub settled: bool,
}

/// Steps `scene` (under its gravity) until the deposit settles by
/// `criterion`, checking every 100 steps; `progress` is called at each
/// check with the steps so far and the kinetic fraction.
pub fn deposit<F: FnMut(u64, Real)>(
    scene: &mut Scene,
    criterion: &Settling,
    dt: Real,
    mut progress: F,
) -> Result<SettleReport> {
    let g = crate::geom::norm(scene.params().gravity);
    let n = scene.len();
    if n == 0 || g <= 0.0 {
        return Err(Status::InvalidArgument);
    }
    let mass: Real = scene
        .inverse_masses()
        .iter()
        .map(|im| 1.0 / im)
        .sum::<Real>()
        / n as Real;
    let d: Real = 2.0 * scene.radii().iter().sum::<Real>() / n as Real;
    let scale = mass * g * d;
    let mut steps = 0u64;
    loop {
        let st = scene.run(dt, 100).map_err(|e| e.status)?.last;
        // `run` gives the statistics of its last step only.
        steps += 100;
        let kin = (st.kinetic_translational + st.kinetic_rotational) / (n as Real * scale);
        progress(steps, kin);
        let done = steps >= criterion.min_steps
            && kin <= criterion.kinetic_fraction
            && st.unbalanced_ratio <= criterion.unbalanced_ratio;
        if done || steps >= criterion.max_steps {
            return Ok(SettleReport {
                steps,
                kinetic_fraction: kin,
                unbalanced_ratio: st.unbalanced_ratio,
                settled: done,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_polygons_are_flat_topped_with_the_right_area() {
        let mut v = [Vec2::zeros(); MAX_SIDES];
        for k in [6usize, 12] {
            regular_polygon(k, 2.0, Vec2::new(1.0, -1.0), &mut v).unwrap();
            let p = &v[..k];
            let area = 0.5 * k as Real * 4.0 * libm::sin(2.0 * core::f64::consts::PI / k as Real);
            assert!((polygon_area(p) - area).abs() < 1e-12 * area);
            // The top side is horizontal.
            let top = p.iter().map(|q| q.y).fold(Real::MIN, Real::max);
            assert_eq!(p.iter().filter(|q| (q.y - top).abs() < 1e-12).count(), 2);
            assert!((centroid(p) - Vec2::new(1.0, -1.0)).norm() < 1e-12);
        }
        assert_eq!(
            regular_polygon(2, 1.0, Vec2::zeros(), &mut v),
            Err(Status::InvalidArgument)
        );
        assert_eq!(
            regular_polygon(6, -1.0, Vec2::zeros(), &mut v),
            Err(Status::NonPositiveValue)
        );
    }

    #[test]
    fn stress_measures_follow_li() {
        // sigma1 = 3 (vertical), sigma2 = 1, compression positive.
        let m = StressMeasures::of(&Mat2::new(-1.0, 0.0, 0.0, -3.0));
        assert_eq!(
            (m.sigma1, m.sigma2, m.p, m.q, m.eta),
            (3.0, 1.0, 2.0, 2.0, 1.0)
        );
        assert!((m.friction_angle() - core::f64::consts::FRAC_PI_6).abs() < 1e-15);
    }

    #[test]
    fn the_rectangle_grid_holds_its_disks_apart() {
        let d: [Real; 40] = core::array::from_fn(|k| 0.1 + 0.2 * (k as Real / 39.0));
        let (c, r) = rectangle_grid(0.3, 3.0, 2.0);
        let mut slots = [0u32; 200];
        let mut x = [Vec2::zeros(); 40];
        place_in_rectangle(
            &d,
            Vec2::new(1.0, 1.0),
            3.0,
            2.0,
            5,
            &mut slots[..c * r],
            &mut x,
        )
        .unwrap();
        for i in 0..40 {
            assert!(x[i].x - 0.5 * d[i] >= 1.0 && x[i].x + 0.5 * d[i] <= 4.0 + 1e-12);
            assert!(x[i].y - 0.5 * d[i] >= 1.0 && x[i].y + 0.5 * d[i] <= 3.0 + 1e-12);
            for j in 0..i {
                assert!((x[i] - x[j]).norm() >= 0.5 * (d[i] + d[j]) - 1e-12);
            }
        }
    }
}
