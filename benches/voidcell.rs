//! Full void-cell analysis (filter, faces, geometry, kinematics, structures)
//! on perturbed triangular-lattice periodic assemblies with 20 % of the
//! contacts non-bearing. Inputs and workspaces are built outside the timed
//! closure.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::voidcell::Options;

#[path = "../tests/voidcell_common/mod.rs"]
mod voidcell_common;
use voidcell_common::{perturbed, run, Rng, Workspace};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("voidcell_analyse");
    for (nx, ny, samples) in [
        (80usize, 50usize, 30usize),
        (320, 200, 10),
        (1000, 1000, 10),
    ] {
        let s = perturbed(nx, ny, 0.1, 0.2, 1);
        let l = Mat2::new(-1e-3, 2e-4, 0.0, 1e-3);
        let mut rng = Rng(2);
        let u: Vec<Vec2> =
            s.x.iter()
                .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 1e-4)
                .collect();
        let w: Vec<Real> = s.x.iter().map(|_| rng.sym() * 1e-3).collect();
        let mut ws = Workspace::for_scene(&s);
        eprintln!(
            "{} disks, {} contacts: workspace {:.1} MB",
            s.x.len(),
            s.pairs.len(),
            dem2d::voidcell::workspace_size(s.x.len(), s.pairs.len()) as f64 / 1e6
        );
        let opts = Options::default();
        group.sample_size(samples);
        group.bench_with_input(BenchmarkId::from_parameter(nx * ny), &nx, |b, _| {
            b.iter(|| {
                let cells = run(&s, &u, &w, l, &opts, &mut ws).expect("analysis");
                black_box(cells.means.gradient);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
