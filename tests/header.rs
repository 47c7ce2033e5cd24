//! The committed C header is what cbindgen generates from the sources now,
//! and its version macros agree with Cargo.toml.

use std::path::Path;

fn generate() -> String {
    let root = env!("CARGO_MANIFEST_DIR");
    let config = cbindgen::Config::from_file(Path::new(root).join("cbindgen.toml")).unwrap();
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(root)
        .with_config(config)
        .generate()
        .expect("cbindgen failed")
        .write(&mut out);
    String::from_utf8(out).unwrap()
}

#[test]
fn header_is_fresh() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/dem2d.h");
    let now = generate();
    if std::env::var_os("DEM2D_BLESS").is_some() {
        std::fs::write(&path, &now).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == now,
        "include/dem2d.h is stale: regenerate with `DEM2D_BLESS=1 cargo test --test header`"
    );
}

#[test]
fn header_version_macros_match_cargo() {
    let h = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/dem2d.h"))
        .unwrap();
    for (name, val) in [
        ("DEM2D_VERSION_MAJOR", env!("CARGO_PKG_VERSION_MAJOR")),
        ("DEM2D_VERSION_MINOR", env!("CARGO_PKG_VERSION_MINOR")),
        ("DEM2D_VERSION_PATCH", env!("CARGO_PKG_VERSION_PATCH")),
    ] {
        let line = format!("#define {name} {val}");
        assert!(h.contains(&line), "header lacks `{line}`");
    }
}
