//! The samples of the study: polydisperse periodic packings prepared once
//! and rebuilt (or tiled) from their captured state, so that every setting
//! of a sweep starts from the same bits.

use super::err;
use crate::experiment::prepare;
use crate::scene_file::SceneFile;
use dem2d::cell::Cell;
use dem2d::contact::{Frictionless, LinearCoulomb};
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::integrate::Damping;
use dem2d::protocol::{compact, hold_pressure, Compaction, CompactionTarget, Equilibrium, Servo};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

/// Normal (and tangential) stiffness of the study's packings (force /
/// length), the papers' scale.
pub const KN: Real = 1.0e5;

/// A captured periodic state in particle-id order.
#[derive(Clone, Debug)]
pub struct Packing {
    /// Cell side lengths (rectangular cell at the origin).
    pub side: (Real, Real),
    /// Positions.
    pub x: Vec<Vec2>,
    /// Radii.
    pub r: Vec<Real>,
    /// Velocities.
    pub v: Vec<Vec2>,
    /// Density of every disk.
    pub density: Real,
}

impl Packing {
    /// Captures a periodic rectangular scene.
    pub fn capture(scene: &Scene, density: Real) -> Packing {
        let n = scene.len();
        let mut p = Packing {
            side: (scene.cell().h[(0, 0)], scene.cell().h[(1, 1)]),
            x: vec![Vec2::zeros(); n],
            r: vec![0.0; n],
            v: vec![Vec2::zeros(); n],
            density,
        };
        for (k, &id) in scene.ids().iter().enumerate() {
            let i = id as usize;
            p.x[i] = scene.positions()[k];
            p.r[i] = scene.radii()[k];
            p.v[i] = scene.velocities()[k];
        }
        p
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Packing fraction.
    pub fn fraction(&self) -> Real {
        let solid: Real = self.r.iter().map(|r| std::f64::consts::PI * r * r).sum();
        solid / (self.side.0 * self.side.1)
    }

    /// A new periodic scene of `tiles x tiles` copies of this packing (the
    /// copies of a periodic packing are a periodic packing in the same
    /// state), at rest unless `moving`, with `params`.
    pub fn scene(
        &self,
        params: StepParams,
        tiles: usize,
        moving: bool,
    ) -> Result<Scene<'static>, String> {
        let n = self.len() * tiles * tiles;
        self.scene_with(params, tiles, moving, Capacities::for_particles(n))
    }

    /// [`Packing::scene`] with explicit capacities.
    pub fn scene_with(
        &self,
        params: StepParams,
        tiles: usize,
        moving: bool,
        caps: Capacities,
    ) -> Result<Scene<'static>, String> {
        let (lx, ly) = self.side;
        let t = tiles as Real;
        let mut sc =
            Scene::new(caps, params, Cell::periodic_rect(t * lx, t * ly)).map_err(err("scene"))?;
        for a in 0..tiles {
            for b in 0..tiles {
                let off = Vec2::new(a as Real * lx, b as Real * ly);
                for k in 0..self.len() {
                    let mut x = self.x[k];
                    // Wrap into the base cell before shifting.
                    x.x = x.x.rem_euclid(lx);
                    x.y = x.y.rem_euclid(ly);
                    let v = if moving { self.v[k] } else { Vec2::zeros() };
                    sc.add_disk(&Disk {
                        v,
                        ..Disk::at_rest(x + off, self.r[k], self.density)
                    })
                    .map_err(err("adding a disk"))?;
                }
            }
        }
        Ok(sc)
    }
}

/// The frictional contact model of the papers with `mu` and damping ratio
/// `zeta`.
pub fn coulomb(mu: Real, zeta: Real) -> ContactModel {
    ContactModel::LinearCoulomb(LinearCoulomb {
        kn: KN,
        kt: KN,
        mu,
        damping_ratio: zeta,
    })
}

/// The frictionless model with damping ratio `zeta`.
pub fn frictionless(zeta: Real) -> ContactModel {
    ContactModel::Frictionless(Frictionless {
        kn: KN,
        damping_ratio: zeta,
    })
}

/// Step parameters of the study's packings: the model, skin 0.1 D50, the
/// given damping.
pub fn params(model: ContactModel, local: Real) -> StepParams {
    let mut p = StepParams::new(model);
    p.skin = 0.1;
    p.damping = Damping {
        local,
        viscous: 0.0,
    };
    p
}

/// A jammed periodic packing of `n` polydisperse disks (0.45-1.40 D50):
/// frictionless compaction to `p / kn = p_over_kn` as the experiment does
/// it (undamped to a loose equilibrium, then with local damping 0.7 to
/// an unbalanced-force ratio `tolerance`), captured at rest.
pub fn dense(n: usize, seed: u64, p_over_kn: Real, tolerance: Real) -> Result<Packing, String> {
    let mut sf = SceneFile::default();
    sf.particles.count = n;
    sf.seed = seed;
    sf.contact.kn = KN;
    sf.contact.kt = KN;
    sf.compaction.mu = 0.0;
    let (mut scene, d50) = prepare(&sf)?;
    let dt = scene.default_time_step();
    let p0 = p_over_kn * KN;
    let servo = Servo::default();
    let eq = Equilibrium {
        unbalanced_ratio: tolerance,
        stress_tolerance: 1e-3,
        min_steps: 20,
        max_steps: 400_000,
    };
    let comp = Compaction {
        target: CompactionTarget::Pressure(p0),
        max_rate: sf.compaction.max_rate,
        approach_rate: (1e-3 * (p0 / sf.particles.density).sqrt() / d50).min(0.2),
        taper: Compaction::TAPER,
        servo,
        equilibrium: eq.relaxed(),
        max_steps: 2_000_000,
    };
    compact(&mut scene, &comp, dt, |_| {}).map_err(err("compaction"))?;
    let mut p = *scene.params();
    p.damping.local = 0.7;
    scene.set_params(p).map_err(err("parameters"))?;
    let held = hold_pressure(&mut scene, p0, &servo, &eq, dt, |_| {})
        .map_err(err("compaction equilibrium"))?;
    if !held.converged {
        return Err(format!(
            "the {n}-disk packing did not reach an unbalanced ratio of {tolerance:e} ({:e})",
            held.unbalanced_ratio
        ));
    }
    let mut pk = Packing::capture(&scene, sf.particles.density);
    pk.v.iter_mut().for_each(|v| *v = Vec2::zeros());
    Ok(pk)
}

/// A dilute gas of `n` polydisperse disks at packing fraction `phi`:
/// placed loose, compressed isotropically with local damping (the step
/// bench's recipe), then given random velocities (uniform in
/// [-1/2, 1/2]^2, zero mean) and left to collide elastically for 0.5 time
/// units.
pub fn gas(n: usize, seed: u64, phi: Real) -> Result<Packing, String> {
    let mut sf = SceneFile::default();
    sf.particles.count = n;
    sf.seed = seed;
    sf.compaction.mu = 0.0;
    let (mut scene, _) = prepare(&sf)?;
    let mut p = *scene.params();
    p.damping.local = 0.7;
    scene.set_params(p).map_err(err("parameters"))?;
    let dt = scene.default_time_step();
    scene
        .set_velocity_gradient(Mat2::identity() * -0.5)
        .map_err(err("compression"))?;
    let solid = scene.solid_area();
    let mut guard = 0u64;
    while solid / scene.cell().area() < phi {
        scene.step(dt).map_err(err("compression"))?;
        guard += 1;
        if guard > 1_000_000 {
            return Err("gas compression did not reach its fraction".into());
        }
    }
    scene
        .set_velocity_gradient(Mat2::zeros())
        .map_err(err("compression"))?;
    // Random velocities, then 0.5 time units of elastic frictionless
    // collisions so the contacts left by the compression open and the
    // sample is a gas (about 0.5 contacts per disk).
    let mut p = *scene.params();
    p.damping.local = 0.0;
    p.model = frictionless(0.0);
    scene.set_params(p).map_err(err("parameters"))?;
    let mut v = vec![Vec2::zeros(); n];
    randomise(&mut v, seed ^ 0xa5a5);
    let ids: Vec<u32> = scene.ids().to_vec();
    for (k, id) in ids.iter().enumerate() {
        scene
            .set_motion(k, v[*id as usize], 0.0)
            .map_err(err("gas velocities"))?;
    }
    let steps = (0.5 / dt).ceil() as u64;
    for _ in 0..steps {
        scene.step(dt).map_err(err("gas"))?;
    }
    Ok(Packing::capture(&scene, sf.particles.density))
}

/// Random velocities uniform in `[-1/2, 1/2]^2` with zero mean.
pub fn randomise(v: &mut [Vec2], seed: u64) {
    let mut rng = dem2d::protocol::SplitMix64::new(seed);
    for x in v.iter_mut() {
        *x = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
    }
    let mean = v.iter().fold(Vec2::zeros(), |a, x| a + x) / v.len().max(1) as Real;
    v.iter_mut().for_each(|x| *x -= mean);
}
