//! Scene files whose values pass a naive range check but cannot run (too
//! large for memory, too small for the cell, no progress) are refused
//! before anything is written, with the field named.

use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-refusal-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `dem2d run` on `text`; asserts that it fails without creating
/// its output folder and returns the message.
fn refused(name: &str, text: &str) -> String {
    let dir = tmp(name);
    let scene = dir.join("bad.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("o");
    let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let msg = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "{text}: {msg}");
    assert!(!out.exists(), "{text}: wrote {}", out.display());
    let _ = std::fs::remove_dir_all(&dir);
    msg
}

#[test]
fn a_count_too_large_for_memory_is_refused_by_name() {
    for n in ["1000000000000", "9223372036854775807", "10000001"] {
        let e = refused(
            &format!("count{}", n.len()),
            &format!("[particles]\ncount = {n}\n"),
        );
        assert!(e.contains("particles.count"), "{n}: {e}");
        assert!(!e.contains("panicked"), "{n}: {e}");
    }
}

#[test]
fn a_walled_specimen_too_large_for_memory_is_refused_by_name() {
    let e = refused("walled-area", "kind = \"walled\"\n[specimen]\narea = 1e6\n");
    assert!(e.contains("specimen.area"), "{e}");
    assert!(!e.contains("memory allocation"), "{e}");
}

/// Values that used to pass validation and fail once the run had started
/// (with a message naming no field, or after running without progress).
#[test]
fn values_that_cannot_run_are_refused_by_name() {
    for (k, (text, field)) in [
        ("[particles]\ncount = 16\n", "particles.count"),
        ("[contact]\nkn = 1e308\n", "contact.kn"),
        ("[compaction]\nmax_steps = 0\n", "compaction.max_steps"),
        ("[particles]\nd50 = 1e308\n", "particles.d50"),
        ("[particles]\nd_max = 1e300\n", "particles.d_max"),
        ("[loading]\nincrement = 1e-320\n", "loading.increment"),
        (
            "[compaction]\ntarget = \"pressure\"\nvoid_ratio = nan\n",
            "compaction.void_ratio",
        ),
        (
            "[compaction]\ntarget = \"void-ratio\"\npressure = inf\n",
            "compaction.pressure",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let e = refused(&format!("value{k}"), text);
        assert!(e.contains(field), "{text}: {e}");
    }
}

/// `--out` takes a folder, not the next option.
#[test]
fn out_followed_by_an_option_is_refused() {
    let dir = tmp("out-quiet");
    let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .current_dir(&dir)
        .args(["run", "--quick", "--out", "--quiet"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out needs a folder"));
    assert!(!dir.join("--quiet").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

const TINY: &str = r#"
seed = 3
[particles]
count = 120
[loading]
increment = 2e-5
final_strain = 2e-4
[snapshots]
strains = [2e-5]
interval = 4e-5
"#;

/// A checkpoint resumed with a scene file that differs from the one it was
/// made with (another seed, stiffness, friction, increment, size spread or
/// integrator) is refused with the field named.
#[test]
fn a_checkpoint_of_another_scene_is_refused_by_field() {
    let dir = tmp("foreign");
    let scene = dir.join("tiny.toml");
    std::fs::write(&scene, TINY).unwrap();
    let part = dir.join("part");
    let dem2d = || Command::new(env!("CARGO_BIN_EXE_dem2d"));
    let o = dem2d()
        .args(["run", scene.to_str().unwrap(), "--quiet", "--out"])
        .arg(&part)
        .args(["--stop-after", "3"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let own = std::fs::read_to_string(part.join("scene.toml")).unwrap();
    for (from, to, field) in [
        ("seed = 3", "seed = 4", "seed"),
        ("kn = 100000.0", "kn = 110000.0", "contact.kn"),
        ("mu = 0.5", "mu = 0.6", "contact.mu"),
        (
            "increment = 0.00002",
            "increment = 0.00001",
            "loading.increment",
        ),
        ("d_max = 1.4", "d_max = 1.3", "particles.d_max"),
        (
            "integrator = \"velocity-verlet\"",
            "integrator = \"symplectic-euler\"",
            "integration.integrator",
        ),
    ] {
        assert!(own.contains(from), "{from} not in\n{own}");
        std::fs::write(part.join("scene.toml"), own.replacen(from, to, 1)).unwrap();
        let o = dem2d()
            .args(["run", "--quiet", "--resume"])
            .arg(&part)
            .output()
            .unwrap();
        let msg = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{field}: resumed");
        assert!(
            msg.contains("another scene") && msg.contains(&format!("{field} = ")),
            "{field}: {msg}"
        );
    }
    // A checkpoint crafted (with its checksum recomputed) to claim 2^62
    // increments done is refused instead of finishing at once.
    std::fs::write(part.join("scene.toml"), &own).unwrap();
    let ck = part.join("checkpoint.bin");
    let mut b = std::fs::read(&ck).unwrap();
    let len_at =
        |b: &[u8], at: usize| u64::from_le_bytes(b[at..at + 8].try_into().unwrap()) as usize;
    // Magic and version, then the code, the scene file and the scene's
    // checkpoint (each a length and bytes), the cell h0 (4 reals), sigma11
    // and p0: then the increments done.
    let mut at = 12;
    for _ in 0..3 {
        at += 8 + len_at(&b, at);
    }
    at += 8 * 6;
    assert_eq!(len_at(&b, at), 3, "the stop after increment 3");
    b[at..at + 8].copy_from_slice(&(1u64 << 62).to_le_bytes());
    let m = b.len() - 8;
    let sum = dem2d::scene::checkpoint_checksum(&b[..m]);
    b[m..].copy_from_slice(&sum.to_le_bytes());
    std::fs::write(&ck, &b).unwrap();
    let o = dem2d()
        .args(["run", "--quiet", "--resume"])
        .arg(&part)
        .output()
        .unwrap();
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(msg.contains("increments done"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Scene files with fields set to edge values (zeros, signs, the largest
/// and smallest floats, NaN, infinities, huge counts, wrong types) are
/// read, validated and checked up to the point where the run would start
/// (an existing output folder stops it there): never a panic or an abort.
#[test]
fn mutated_scene_files_never_panic() {
    let dir = tmp("mutated");
    let out = dir.join("full");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("x"), "x").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .arg("scene")
        .output()
        .unwrap();
    let base = String::from_utf8(o.stdout).unwrap();
    let keys: Vec<(usize, String)> = base
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains(" = ") && !l.starts_with("output"))
        .map(|(k, l)| (k, l.split(" = ").next().unwrap().to_string()))
        .collect();
    let values = [
        "0",
        "-1",
        "1",
        "16",
        "4000000000",
        "9223372036854775807",
        "0.5",
        "-0.0",
        "1e308",
        "-1e308",
        "1e-320",
        "nan",
        "inf",
        "-inf",
        "\"x\"",
        "[]",
    ];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state as usize
    };
    for case in 0..300 {
        let mut lines: Vec<String> = base.lines().map(String::from).collect();
        for _ in 0..1 + next() % 3 {
            let (at, key) = &keys[next() % keys.len()];
            lines[*at] = format!("{key} = {}", values[next() % values.len()]);
        }
        let text = lines.join("\n");
        let f = dir.join("m.toml");
        std::fs::write(&f, &text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
            .args(["run", f.to_str().unwrap(), "--quiet", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let msg = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.code().is_some() && !msg.contains("panicked"),
            "case {case}:\n{text}\n{msg}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
