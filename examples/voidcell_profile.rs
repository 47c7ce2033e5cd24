//! Times the void-cell analysis of a perturbed periodic lattice of `n x n`
//! disks: `cargo run --release --example voidcell_profile -- [n] [repeats]`
//! (medians; a quick look between criterion runs of `benches/voidcell.rs`).
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::voidcell::Options;
#[path = "../tests/voidcell_common/mod.rs"]
mod voidcell_common;
use voidcell_common::{perturbed, run, Rng, Workspace};
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let reps: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let s = perturbed(n, n, 0.1, 0.2, 1);
    let l = Mat2::new(-1e-3, 2e-4, 0.0, 1e-3);
    let mut rng = Rng(2);
    let u: Vec<Vec2> =
        s.x.iter()
            .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 1e-4)
            .collect();
    let w: Vec<Real> = s.x.iter().map(|_| rng.sym() * 1e-3).collect();
    let mut ws = Workspace::for_scene(&s);
    let opts = Options::default();
    let mut times = vec![];
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let c = run(&s, &u, &w, l, &opts, &mut ws).unwrap();
        std::hint::black_box(c.means.gradient);
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} disks: median {:.3} s, min {:.3} s",
        s.x.len(),
        times[reps / 2],
        times[0]
    );
}
