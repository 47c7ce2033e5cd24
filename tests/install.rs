//! `make install` gives a C library a C user can find with pkg-config
//! alone: the static and the shared library (with its soname), the header
//! and `dem2d.pc`. The test installs into a fresh prefix under `target/`,
//! builds examples-c/two_disks.c with nothing but
//! `pkg-config --cflags --libs dem2d` (and `-lm` for the example's own
//! `sqrt`), runs it against the installed shared library, does the same
//! from a CMake project with `pkg_check_modules` (when cmake is
//! installed), and uninstalls.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn make(prefix: &Path, goal: &str) {
    output(
        Command::new("make")
            .current_dir(root())
            .arg(goal)
            .arg(format!("PREFIX={}", prefix.display()))
            .arg(format!("CARGO={}", env!("CARGO")))
            // The directory tests/c_examples.rs builds in: one build for both.
            .arg(format!(
                "CARGO_TARGET_DIR={}",
                root().join("target/capi").display()
            )),
    );
}

fn output(cmd: &mut Command) -> String {
    let o = cmd.output().expect("command");
    assert!(
        o.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn pkg_config(prefix: &Path, args: &[&str]) -> Vec<String> {
    let out = output(
        Command::new("pkg-config")
            .env("PKG_CONFIG_PATH", prefix.join("lib/pkgconfig"))
            .args(args)
            .arg("dem2d"),
    );
    out.split_whitespace().map(str::to_string).collect()
}

#[test]
fn installed_library_builds_and_runs_a_c_program_with_pkg_config_alone() {
    let base: PathBuf = root().join("target/install-test");
    let _ = std::fs::remove_dir_all(&base);
    let prefix = base.join("prefix");
    make(&prefix, "install");

    // What was installed.
    let (major, minor) = (
        env!("CARGO_PKG_VERSION_MAJOR"),
        env!("CARGO_PKG_VERSION_MINOR"),
    );
    let soname = if major == "0" {
        format!("libdem2d.so.0.{minor}")
    } else {
        format!("libdem2d.so.{major}")
    };
    let lib = prefix.join("lib");
    let real = format!("libdem2d.so.{}", env!("CARGO_PKG_VERSION"));
    assert!(lib.join("libdem2d.a").is_file());
    assert!(lib.join(&real).is_file());
    assert_eq!(
        std::fs::read_link(lib.join(&soname)).unwrap(),
        Path::new(&real)
    );
    assert_eq!(
        std::fs::read_link(lib.join("libdem2d.so")).unwrap(),
        Path::new(&soname)
    );
    assert_eq!(
        std::fs::read(prefix.join("include/dem2d.h")).unwrap(),
        std::fs::read(root().join("include/dem2d.h")).unwrap()
    );
    let dynamic = output(Command::new("readelf").arg("-d").arg(lib.join(&real)));
    assert!(
        dynamic.contains(&format!("Library soname: [{soname}]")),
        "soname:\n{dynamic}"
    );
    // The shared library exports the C API and nothing else.
    let symbols = output(
        Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(lib.join(&real)),
    );
    let names: Vec<&str> = symbols
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    assert!(names.contains(&"dem2d_version"), "{symbols}");
    let foreign: Vec<&&str> = names.iter().filter(|n| !n.starts_with("dem2d_")).collect();
    assert!(
        foreign.is_empty(),
        "exported without the prefix: {foreign:?}"
    );
    assert_eq!(
        pkg_config(&prefix, &["--modversion"]),
        [env!("CARGO_PKG_VERSION")]
    );

    // A C program built against the installed copy only.
    let exe = base.join("two_disks");
    let mut cc = Command::new("gcc");
    cc.args(["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"])
        .arg(root().join("examples-c/two_disks.c"))
        .arg("-o")
        .arg(&exe)
        .args(pkg_config(&prefix, &["--cflags", "--libs"]))
        .arg("-lm");
    output(&mut cc);
    let out = output(
        Command::new(&exe)
            .env("LD_LIBRARY_PATH", &lib)
            .current_dir(root().join("examples-c")),
    );
    assert!(out.contains("positions"), "{out}");
    // It runs on the shared library, found through its soname.
    let ldd = output(Command::new("ldd").arg(&exe).env("LD_LIBRARY_PATH", &lib));
    assert!(
        ldd.contains(&format!("{soname} => {}", lib.join(&soname).display())),
        "{ldd}"
    );

    // A CMake project finds it the same way (`pkg_check_modules`), when
    // cmake is installed.
    if Command::new("cmake").arg("--version").output().is_ok() {
        let src = base.join("cmake");
        std::fs::create_dir_all(&src).unwrap();
        std::fs::write(
            src.join("CMakeLists.txt"),
            format!(
                "cmake_minimum_required(VERSION 3.13)\n\
                 project(uses_dem2d C)\n\
                 find_package(PkgConfig REQUIRED)\n\
                 pkg_check_modules(DEM2D REQUIRED IMPORTED_TARGET dem2d>={})\n\
                 add_executable(two_disks {})\n\
                 target_link_libraries(two_disks PkgConfig::DEM2D m)\n",
                env!("CARGO_PKG_VERSION"),
                root().join("examples-c/two_disks.c").display()
            ),
        )
        .unwrap();
        let build = src.join("build");
        output(
            Command::new("cmake")
                .env("PKG_CONFIG_PATH", prefix.join("lib/pkgconfig"))
                .arg("-S")
                .arg(&src)
                .arg("-B")
                .arg(&build),
        );
        output(Command::new("cmake").arg("--build").arg(&build));
        let out = output(
            Command::new(build.join("two_disks"))
                .env("LD_LIBRARY_PATH", &lib)
                .current_dir(root().join("examples-c")),
        );
        assert!(out.contains("positions"), "{out}");
    } else {
        eprintln!("cmake not found: the CMake check is skipped");
    }

    make(&prefix, "uninstall");
    for f in [
        "lib/libdem2d.a",
        "lib/libdem2d.so",
        "include/dem2d.h",
        "lib/pkgconfig/dem2d.pc",
    ] {
        assert!(!prefix.join(f).exists(), "{f} left after uninstall");
    }
    assert!(!lib.join(&soname).exists() && !lib.join(&real).exists());
}
