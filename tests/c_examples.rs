//! The C examples are tests: the static library is built (with the
//! shipped `capi` profile, `panic = "abort"`), every example is compiled
//! with gcc / g++ at full warnings as errors, run, and checked.
//! `DEM2D_SANITIZE=1` adds `-fsanitize=address,undefined` (used by CI).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Builds the C library once with the shipped recipe (`make lib`, as
/// `make install` does), in its own target directory (so the outer
/// `cargo test` build lock is not contended); tests/install.rs shares it.
fn staticlib() -> &'static Path {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let target = root().join("target/capi");
        let status = Command::new("make")
            .current_dir(root())
            .arg("lib")
            .arg(format!("CARGO={}", env!("CARGO")))
            .arg(format!("CARGO_TARGET_DIR={}", target.display()))
            .status()
            .expect("make lib");
        assert!(status.success(), "building the C library failed");
        target.join("capi/libdem2d.a")
    })
}

fn sanitize() -> Vec<&'static str> {
    if std::env::var_os("DEM2D_SANITIZE").is_some() {
        vec![
            "-fsanitize=address,undefined",
            "-fno-omit-frame-pointer",
            "-g",
        ]
    } else {
        vec![]
    }
}

fn compile(src: &str, cxx: bool) -> PathBuf {
    compile_with(src, cxx, &[], &[], true)
}

/// Compiles an example with extra compiler flags (before the source) and
/// extra link arguments (after the library); `sanitized` allows the
/// sanitizers of `DEM2D_SANITIZE`.
fn compile_with(
    src: &str,
    cxx: bool,
    flags: &[String],
    libs: &[String],
    sanitized: bool,
) -> PathBuf {
    let lib = staticlib();
    let out_dir = root().join("target/capi/examples");
    std::fs::create_dir_all(&out_dir).unwrap();
    let exe = out_dir.join(Path::new(src).file_stem().unwrap());
    let mut cmd = Command::new(if cxx { "g++" } else { "gcc" });
    if cxx {
        cmd.args(["-Wall", "-Wextra", "-Werror"]);
    } else {
        cmd.args(["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]);
    }
    cmd.args(if sanitized { sanitize() } else { vec![] })
        .arg("-I")
        .arg(root().join("include"))
        .args(flags)
        .arg(root().join("examples-c").join(src))
        .arg("-o")
        .arg(&exe)
        .arg(lib)
        .args(libs)
        .args(["-lpthread", "-ldl", "-lm"]);
    let o = cmd.output().expect("compiler");
    assert!(
        o.status.success(),
        "compiling {src} failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    exe
}

fn run(exe: &Path) -> String {
    run_args(exe, &[])
}

fn run_args(exe: &Path, args: &[&std::ffi::OsStr]) -> String {
    let o = Command::new(exe)
        .current_dir(root().join("examples-c"))
        .args(args)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{} failed:\n{out}\n{}",
        exe.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

#[test]
fn two_disks_in_c_matches_rust_bit_for_bit() {
    let out = run(&compile("two_disks.c", false));
    let line = out
        .lines()
        .find(|l| l.starts_with("positions"))
        .expect("positions line");
    // The same scene through the Rust API.
    use dem2d::cell::Cell;
    use dem2d::contact::Frictionless;
    use dem2d::geom::Vec2;
    use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
    let mut p = StepParams::new(ContactModel::Frictionless(Frictionless {
        kn: 1.0e5,
        damping_ratio: 0.0,
    }));
    p.skin = 0.05;
    let mut sc = Scene::new(
        Capacities::for_particles(2),
        p,
        Cell::periodic_rect(20.0, 20.0),
    )
    .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(0.1, 0.0),
        ..Disk::at_rest(Vec2::new(9.475, 10.0), 0.5, 1.0)
    })
    .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(-0.1, 0.0),
        ..Disk::at_rest(Vec2::new(10.525, 10.0), 0.5, 1.0)
    })
    .unwrap();
    let pi = core::f64::consts::PI;
    let m = pi * 0.25;
    let dt = pi * (0.5 * m / 1.0e5_f64).sqrt() / 50.0;
    let mut touching = false;
    for _ in 0..4000 {
        let st = sc.step(dt).unwrap();
        if st.contacts > 0 {
            touching = true;
        } else if touching {
            break;
        }
    }
    let mut xy = [0.0; 4];
    for (id, x) in sc.ids().iter().zip(sc.positions()) {
        xy[2 * *id as usize] = x.x;
        xy[2 * *id as usize + 1] = x.y;
    }
    let c_vals: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .map(parse_hex_float)
        .collect();
    assert_eq!(c_vals.len(), 4);
    for (c, r) in c_vals.iter().zip(xy) {
        assert_eq!(c.to_bits(), r.to_bits(), "C {c} vs Rust {r}");
    }
}

#[test]
fn header_compiles_as_cpp_twice() {
    run(&compile("header_twice.cpp", true));
}

/// The periodic assembly through the handle (library and caller memory,
/// compared inside the C program) ends where the same scene through the
/// Rust API ends, bit for bit; the program also checks its bad inputs.
#[test]
fn periodic_assembly_in_c_matches_rust_bit_for_bit() {
    let out = run(&compile("periodic_assembly.c", false));
    let line = out
        .lines()
        .find(|l| l.starts_with("positions"))
        .expect("positions line");
    let c_vals: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .map(parse_hex_float)
        .collect();

    use dem2d::cell::Cell;
    use dem2d::contact::LinearCoulomb;
    use dem2d::geom::{Mat2, Vec2};
    use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
    const NX: usize = 7;
    const NY: usize = 7;
    let mut p = StepParams::new(ContactModel::LinearCoulomb(LinearCoulomb {
        kn: 1.0e4,
        kt: 1.0e4,
        mu: 0.3,
        damping_ratio: 0.1,
    }));
    p.skin = 0.1;
    let n = NX * NY;
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        p,
        Cell::periodic_rect(NX as f64, NY as f64),
    )
    .unwrap();
    let mut seed: u64 = 99;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / 9007199254740992.0 * 2.0 - 1.0
    };
    for k in 0..n {
        let x = ((k % NX) as f64 + 0.5) + 0.02 * rnd();
        let y = ((k / NX) as f64 + 0.5) + 0.02 * rnd();
        let r = 0.5 * (1.0 + 0.04 * rnd());
        let id = sc
            .add_disk(&Disk::at_rest(Vec2::new(x, y), r, 1.0))
            .unwrap();
        let vx = 0.05 * rnd();
        let vy = 0.05 * rnd();
        sc.set_motion(id as usize, Vec2::new(vx, vy), 0.0).unwrap();
    }
    sc.set_velocity_gradient(Mat2::new(0.0, 0.05, 0.0, 0.0))
        .unwrap();
    let dt = sc.critical_time_step() * 0.1;
    for _ in 0..1500 {
        sc.step(dt).unwrap();
    }
    let mut xy = vec![0.0; 2 * n];
    for (id, x) in sc.ids().iter().zip(sc.positions()) {
        xy[2 * *id as usize] = x.x;
        xy[2 * *id as usize + 1] = x.y;
    }
    assert_eq!(c_vals.len(), 2 * n);
    for (k, (c, r)) in c_vals.iter().zip(&xy).enumerate() {
        assert_eq!(c.to_bits(), r.to_bits(), "value {k}: C {c} vs Rust {r}");
    }
    let cell_line = out.lines().find(|l| l.starts_with("cell")).unwrap();
    let h: Vec<f64> = cell_line
        .split_whitespace()
        .skip(1)
        .map(parse_hex_float)
        .collect();
    let hr = sc.cell().h;
    assert_eq!(
        h.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        [hr[(0, 0)], hr[(0, 1)], hr[(1, 0)], hr[(1, 1)]]
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    );
}

/// The void-cell analysis of the committed data file through C gives the
/// Rust API's cells bit for bit (the program also checks its bad inputs).
#[test]
fn voidcell_file_in_c_matches_rust_bit_for_bit() {
    let out = run(&compile("voidcell_file.c", false));
    assert!(out.contains("bad input refused"));

    use dem2d::geom::{Mat2, Vec2};
    use dem2d::graph::{Assembly, Domain};
    use dem2d::voidcell::{self, slip_filter, Motion, Options, SlipSense};
    let text = std::fs::read_to_string(root().join("examples-c/data/hex_patch.txt")).unwrap();
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let nums = |l: &str| -> Vec<f64> {
        l.split_whitespace()
            .filter_map(|w| w.parse::<f64>().ok())
            .collect()
    };
    let h = nums(lines.next().unwrap());
    let l = nums(lines.next().unwrap());
    let n = nums(lines.next().unwrap())[0] as usize;
    let (mut x, mut r, mut u, mut w) = (vec![], vec![], vec![], vec![]);
    for _ in 0..n {
        let v = nums(lines.next().unwrap());
        x.push(Vec2::new(v[0], v[1]));
        r.push(v[2]);
        u.push(Vec2::new(v[3], v[4]));
        w.push(v[5]);
    }
    let nc = nums(lines.next().unwrap())[0] as usize;
    let (mut pairs, mut shifts, mut f) = (vec![], vec![], vec![]);
    for _ in 0..nc {
        let v = nums(lines.next().unwrap());
        pairs.push([v[0] as u32, v[1] as u32]);
        shifts.push([v[2] as i32, v[3] as i32]);
        f.push(v[4]);
    }
    let asm = Assembly {
        positions: &x,
        radii: &r,
        pairs: &pairs,
        shifts: &shifts,
        forces: &f,
        domain: Domain::Periodic(Mat2::new(h[0], h[1], h[2], h[3])),
    };
    let motion = Motion {
        motion: &u,
        spins: &w,
        cell_gradient: Mat2::new(l[0], l[1], l[2], l[3]),
    };
    let mut ws = vec![0u64; voidcell::workspace_size(n, nc) / 8 + 1];
    // SAFETY: the u64 buffer viewed as bytes.
    let bytes = unsafe { std::slice::from_raw_parts_mut(ws.as_mut_ptr() as *mut u8, ws.len() * 8) };
    let vc = voidcell::analyse(&asm, &motion, &Options::default(), bytes).unwrap();
    let nf = vc.area.len();
    let mut slip = vec![0.0; nf];
    slip_filter(&vc, 0.5, SlipSense::Minus, &mut slip).unwrap();
    let cells: Vec<&str> = out.lines().filter(|l| l.starts_with("cell ")).collect();
    assert_eq!(cells.len(), nf);
    for (k, line) in cells.iter().enumerate() {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words[1].parse::<usize>().unwrap(), k);
        assert_eq!(words[2].parse::<u32>().unwrap(), vc.valence[k]);
        let c: Vec<u64> = words[3..]
            .iter()
            .map(|s| parse_hex_float(s).to_bits())
            .collect();
        let g = vc.gradient[k];
        let want: Vec<u64> = [
            vc.area[k],
            vc.centroid[k].x,
            vc.centroid[k].y,
            g[(0, 0)],
            g[(0, 1)],
            g[(1, 0)],
            g[(1, 1)],
            vc.d_norm[k],
            vc.material_spin(k),
            slip[k],
        ]
        .iter()
        .map(|v| v.to_bits())
        .collect();
        assert_eq!(c, want, "cell {k}");
    }
    let means = out.lines().find(|l| l.starts_with("means")).unwrap();
    let m: Vec<u64> = means
        .split_whitespace()
        .skip(1)
        .map(|s| parse_hex_float(s).to_bits())
        .collect();
    let vm = vc.means;
    assert_eq!(
        m,
        [vm.area, vm.d_norm, vm.material_spin, vm.particle_spin]
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    );
}

/// A hexagon of segment walls squeezed by its ends' velocities, then held,
/// through the C ABI: the walls, positions, wall forces, wall contacts and
/// both stresses are those of the same scene through the Rust API, bit for
/// bit. The program itself checks that the two stresses agree at
/// equilibrium and that its bad input (NULL, NaN, a bad index, a line given
/// two end velocities, a small buffer, a ninth wall) is refused with the
/// documented code and nothing written.
#[test]
fn walled_box_in_c_matches_rust_bit_for_bit() {
    let out = run(&compile("walled_box.c", false));
    assert!(out.contains("bad input refused"), "{out}");
    let hex = |prefix: &str| -> Vec<Vec<u64>> {
        out.lines()
            .filter(|l| l.split_whitespace().next() == Some(prefix))
            .map(|l| {
                l.split_whitespace()
                    .skip(1)
                    .map(|w| {
                        if w.starts_with("0x") || w.starts_with("-0x") {
                            parse_hex_float(w).to_bits()
                        } else if w == "inf" {
                            f64::INFINITY.to_bits()
                        } else {
                            w.parse::<u64>().unwrap()
                        }
                    })
                    .collect()
            })
            .collect()
    };
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();

    use dem2d::cell::Cell;
    use dem2d::contact::LinearCoulomb;
    use dem2d::geom::{Mat2, Vec2};
    use dem2d::integrate::Damping;
    use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
    use dem2d::wall::Wall;
    const SIDES: usize = 6;
    const RATE: f64 = 0.13;
    let mut p = StepParams::new(ContactModel::LinearCoulomb(LinearCoulomb {
        kn: 1.0e4,
        kt: 1.0e4,
        mu: 0.3,
        damping_ratio: 0.2,
    }));
    p.damping = Damping {
        local: 0.1,
        viscous: 0.0,
    };
    p.skin = 0.1;
    let mut sc = Scene::new(
        Capacities::for_particles(40),
        p,
        Cell::open_box(-5.0, -5.0, 5.0, 5.0),
    )
    .unwrap();
    let r = 4.0;
    let h = 2.0 * 3f64.sqrt();
    let vertex = [
        Vec2::new(r, 0.0),
        Vec2::new(0.5 * r, h),
        Vec2::new(-0.5 * r, h),
        Vec2::new(-r, 0.0),
        Vec2::new(-0.5 * r, -h),
        Vec2::new(0.5 * r, -h),
    ];
    for k in 0..SIDES {
        let w = Wall::segment(vertex[k], vertex[(k + 1) % SIDES]).unwrap();
        assert_eq!(sc.add_wall(w).unwrap(), k);
    }
    let floor = Wall::new(Vec2::new(0.0, -4.5), Vec2::new(0.0, 3.0)).unwrap();
    assert_eq!(sc.add_wall(floor).unwrap(), SIDES);
    let mut seed: u64 = 7;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / 9007199254740992.0 * 2.0 - 1.0
    };
    for j in 0..5 {
        for i in 0..7 {
            let (x, y) = (-3.6 + 1.2 * i as f64, -2.4 + 1.2 * j as f64);
            let rad = 0.5 * (1.0 + 0.04 * rnd());
            let vx = 0.05 * rnd();
            let vy = 0.05 * rnd();
            if x.abs() + 0.6 + 0.5774 * y.abs() >= r {
                continue;
            }
            let id = sc
                .add_disk(&Disk::at_rest(Vec2::new(x, y), rad, 1.0))
                .unwrap();
            sc.set_motion(id as usize, Vec2::new(vx, vy), 0.0).unwrap();
        }
    }
    let dt = sc.critical_time_step() * 0.1;
    for k in 0..SIDES {
        let (a, b) = (vertex[k], vertex[(k + 1) % SIDES]);
        sc.set_wall_end_velocities(k, a * -RATE, b * -RATE).unwrap();
    }
    for _ in 0..3000 {
        sc.step(dt).unwrap();
    }
    for k in 0..SIDES {
        sc.set_wall_velocity(k, Vec2::zeros()).unwrap();
    }
    sc.run(dt, 4000).unwrap();

    // The walls, in index order, and the hexagon's area from them.
    let walls = hex("wall");
    assert_eq!(walls.len(), SIDES + 1);
    for (k, (c, w)) in walls.iter().zip(sc.walls()).enumerate() {
        let (end, end_v) = if w.is_segment() {
            (w.end, w.end_velocity)
        } else {
            (w.point, w.velocity)
        };
        let want = bits(&[
            w.point.x,
            w.point.y,
            end.x,
            end.y,
            w.normal.x,
            w.normal.y,
            w.velocity.x,
            w.velocity.y,
            end_v.x,
            end_v.y,
            w.length,
        ]);
        assert_eq!(c[0], k as u64);
        assert_eq!(c[1..], want[..], "wall {k}");
    }
    let mut area = 0.0;
    for k in 0..SIDES {
        let (a, b) = (sc.walls()[k].point, sc.walls()[(k + 1) % SIDES].point);
        area += a.x * b.y - b.x * a.y;
    }
    let area = 0.5 * area;
    assert_eq!(hex("area"), [bits(&[area])]);

    let mut xy = vec![0.0; 2 * sc.len()];
    for (id, x) in sc.ids().iter().zip(sc.positions()) {
        xy[2 * *id as usize] = x.x;
        xy[2 * *id as usize + 1] = x.y;
    }
    assert_eq!(hex("positions"), [bits(&xy)]);

    let f: Vec<f64> = sc.wall_forces().iter().flat_map(|v| [v.x, v.y]).collect();
    assert_eq!(hex("wall_forces"), [bits(&f)]);

    let touches: Vec<Vec<u64>> = sc
        .wall_touches()
        .map(|t| {
            let mut v = vec![sc.ids()[t.disk] as u64, t.wall as u64];
            v.extend(bits(&[
                t.point.x, t.point.y, t.normal.x, t.normal.y, t.force.x, t.force.y,
            ]));
            v
        })
        .collect();
    assert!(touches.len() >= 6, "the squeeze must load the walls");
    assert_eq!(hex("touch"), touches);

    let rows = |m: Mat2| bits(&[m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]);
    assert_eq!(
        hex("wall_stress"),
        [rows(sc.wall_stress(Vec2::zeros(), area))]
    );
    assert_eq!(hex("contact_stress"), [rows(sc.stress_in_area(area))]);
}

/// Compiler and linker flags of the MPI installation LIGGGHTS was built
/// with, or `None` when there is no `mpicxx`.
fn mpi_flags() -> Option<(Vec<String>, Vec<String>)> {
    let show = |what: &str| -> Option<Vec<String>> {
        let o = Command::new("mpicxx").arg(what).output().ok()?;
        if !o.status.success() {
            return None;
        }
        Some(
            String::from_utf8_lossy(&o.stdout)
                .split_whitespace()
                .map(str::to_owned)
                .collect(),
        )
    };
    let compile = show("--showme:compile")?
        .into_iter()
        .flat_map(|f| match f.strip_prefix("-I") {
            // System headers: their warnings are not ours.
            Some(dir) => vec!["-isystem".to_owned(), dir.to_owned()],
            None => vec![f],
        })
        .collect();
    Some((compile, show("--showme:link")?))
}

/// The LIGGGHTS wrapper: a periodic monolayer run through libliggghts,
/// whose particles and contacts dem2d analyses every 1000 steps. Each
/// snapshot must satisfy Euler's relation on the torus (V - E + F = 0),
/// cell areas summing to the box area, a compressive contact stress, and a
/// mean cell gradient equal to the box's. Runs wherever libliggghts and its
/// MPI headers are installed (`.ci/run` installs them).
#[test]
fn liggghts_wrapper_analyses_a_liggghts_run() {
    let header = Path::new("/usr/include/liggghts/library.h");
    let lib_found = [
        "/usr/lib/x86_64-linux-gnu",
        "/usr/lib64",
        "/usr/lib",
        "/usr/local/lib",
    ]
    .iter()
    .any(|d| Path::new(d).join("libliggghts.so").exists());
    let mpi = mpi_flags();
    if !header.exists() || !lib_found || mpi.is_none() {
        let msg = "skipped: libliggghts not installed (apt-get install liggghts \
                   libliggghts-dev mpi-default-dev)";
        assert!(
            std::env::var_os("DEM2D_REQUIRE_LIGGGHTS").is_none(),
            "DEM2D_REQUIRE_LIGGGHTS is set but {msg}"
        );
        println!("{msg}");
        eprintln!("{msg}");
        return;
    }
    let (mut flags, mpi_link) = mpi.unwrap();
    flags.splice(
        0..0,
        ["-isystem".to_owned(), "/usr/include/liggghts".to_owned()],
    );
    let mut libs = vec!["-lliggghts".to_owned()];
    libs.extend(mpi_link);
    let exe = compile_with("liggghts_voidcells.cpp", true, &flags, &libs, false);
    let out = run_args(
        &exe,
        &[
            "liggghts_monolayer.in".as_ref(),
            "3".as_ref(),
            "1000".as_ref(),
        ],
    );
    let checks: Vec<&str> = out.lines().filter(|l| l.starts_with("check")).collect();
    assert_eq!(checks.len(), 3, "{out}");
    for c in checks {
        assert_eq!(
            c, "check euler 1 area 1 compressive 1 mean_gradient 1",
            "{out}"
        );
    }
    assert!(out.contains("graph V 120"), "{out}");
}

/// Parses C's `%a` output (`0x1.8p+3`, `-0x0p+0`).
fn parse_hex_float(s: &str) -> f64 {
    let (neg, s) = s.strip_prefix('-').map_or((false, s), |r| (true, r));
    let s = s.strip_prefix("0x").expect("hex float");
    let (mant, exp) = s.split_once('p').expect("exponent");
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let mut v = u64::from_str_radix(int, 16).unwrap() as f64;
    let mut scale = 1.0 / 16.0;
    for ch in frac.chars() {
        v += ch.to_digit(16).unwrap() as f64 * scale;
        scale /= 16.0;
    }
    let e: i32 = exp.parse().unwrap();
    let v = v * 2f64.powi(e);
    if neg {
        -v
    } else {
        v
    }
}

/// The forces of a scene before its first step and the fabric of its
/// contacts, through C (`dem2d_scene_compute_forces`,
/// `dem2d_contact_fabric`): the same bits as the Rust scene's stress and
/// `fabric::contact_fabric` of its contacts. The program itself checks
/// that nothing moved, that the stress read zeros before, and its refusals.
#[test]
fn scene_fabric_in_c_matches_rust_bit_for_bit() {
    let out = run(&compile("scene_fabric.c", false));
    assert!(out.contains("bad input refused"), "{out}");
    let words = |prefix: &str| -> Vec<String> {
        out.lines()
            .find(|l| l.split_whitespace().next() == Some(prefix))
            .unwrap_or_else(|| panic!("no `{prefix}` line in\n{out}"))
            .split_whitespace()
            .skip(1)
            .map(str::to_string)
            .collect()
    };
    // The C program's sin and cos are the C library's; libm's agree on
    // these arguments (the positions are compared through the stress bits,
    // which would differ otherwise).
    let mut sc = common::perturbed_lattice(6);
    sc.compute_forces().unwrap();
    let s = sc.stress(false);
    let c: Vec<u64> = words("stress")
        .iter()
        .map(|w| parse_hex_float(w).to_bits())
        .collect();
    let r: Vec<u64> = [s[(0, 0)], s[(0, 1)], s[(1, 0)], s[(1, 1)]]
        .iter()
        .map(|v| v.to_bits())
        .collect();
    assert_eq!(c, r, "stress");
    let f = dem2d::fabric::contact_fabric(&sc.contacts()).unwrap();
    let w = words("fabric");
    assert_eq!(w[0].parse::<usize>().unwrap(), f.contacts);
    let c: Vec<u64> = w[1..]
        .iter()
        .map(|w| parse_hex_float(w).to_bits())
        .collect();
    let (m, d) = (f.moment, f.anisotropy.tensor);
    let r: Vec<u64> = [
        m[(0, 0)],
        m[(0, 1)],
        m[(1, 0)],
        m[(1, 1)],
        d[(0, 0)],
        d[(0, 1)],
        d[(1, 0)],
        d[(1, 1)],
        f.anisotropy.magnitude,
        f.anisotropy.direction,
    ]
    .iter()
    .map(|v| v.to_bits())
    .collect();
    assert_eq!(c, r, "fabric");
}
