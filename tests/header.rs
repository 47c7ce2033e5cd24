//! The committed C header is what cbindgen generates from the sources now,
//! its version macros agree with Cargo.toml, and it holds only what the C
//! API exports: every file-scope name carries the `dem2d_` / `DEM2D_`
//! prefix, and the comments carry no Rust doc syntax.

use std::path::Path;

/// The header is generated from the C API's own sources only, `src/ffi/`
/// (its modules are followed) and `src/status.rs` (`dem2d_status`): a
/// public item elsewhere in the crate cannot leak into it, whatever its
/// name (no exclude list to keep by hand).
fn generate() -> String {
    let root = env!("CARGO_MANIFEST_DIR");
    let config = cbindgen::Config::from_file(Path::new(root).join("cbindgen.toml")).unwrap();
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_src(Path::new(root).join("src/ffi/mod.rs"))
        .with_src(Path::new(root).join("src/status.rs"))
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
    // The one-number form is an expression of the three (checked against
    // `dem2d_version()` by examples-c/two_disks.c).
    assert!(h.contains(
        "#define DEM2D_VERSION_NUMBER (((DEM2D_VERSION_MAJOR * 10000) + (DEM2D_VERSION_MINOR * 100)) + DEM2D_VERSION_PATCH)"
    ));
}

/// The C view of the header: comments removed, and the `__cplusplus`
/// conditionals resolved as a C compiler resolves them.
fn c_view(h: &str) -> (Vec<String>, String) {
    let mut defines = Vec::new();
    let mut code = String::new();
    let mut live = vec![true];
    let mut in_block = false;
    for line in h.lines() {
        let mut line = line.to_string();
        if in_block {
            match line.find("*/") {
                Some(e) => {
                    line = line[e + 2..].to_string();
                    in_block = false;
                }
                None => continue,
            }
        }
        if let Some(s) = line.find("/*") {
            match line[s..].find("*/") {
                Some(e) => line.replace_range(s..s + e + 2, ""),
                None => {
                    line.truncate(s);
                    in_block = true;
                }
            }
        }
        if let Some(s) = line.find("//") {
            line.truncate(s);
        }
        let t = line.trim();
        if let Some(d) = t.strip_prefix('#') {
            let mut w = d.split_whitespace();
            let here = *live.last().unwrap();
            match (w.next(), w.next()) {
                (Some("ifdef"), Some(m)) => live.push(here && m != "__cplusplus"),
                (Some("ifndef"), Some(m)) => {
                    live.push(here && (m == "__cplusplus" || m == "DEM2D_H"))
                }
                (Some("endif"), _) => {
                    live.pop();
                }
                (Some("define"), Some(m)) if here => defines.push(m.to_string()),
                (Some("include"), _) | (Some("define"), _) => {}
                other => panic!("unexpected preprocessor line `{t}` ({other:?})"),
            }
        } else if *live.last().unwrap() {
            code.push_str(t);
            code.push(' ');
        }
    }
    assert_eq!(live, [true], "unbalanced conditionals");
    (defines, code)
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The last identifier in `s`.
fn last_ident(s: &str) -> String {
    let s = s.trim_end_matches(|c: char| !is_ident(c));
    let start = s.rfind(|c: char| !is_ident(c)).map_or(0, |i| i + 1);
    s[start..].to_string()
}

/// Every name the header declares at file scope: macros, functions, types
/// (tags and typedefs) and enumeration constants. Struct fields are not
/// file-scope names. An item of a kind the parser does not know fails.
fn exported_names(h: &str) -> Vec<String> {
    let (mut names, code) = c_view(h);
    let mut stmt = String::new();
    let mut depth = 0usize;
    let mut stmts = Vec::new();
    for c in code.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ';' if depth == 0 => {
                stmts.push(std::mem::take(&mut stmt).trim().to_string());
                continue;
            }
            _ => {}
        }
        stmt.push(c);
    }
    assert!(stmt.trim().is_empty(), "trailing text `{stmt}`");
    for s in stmts {
        let (head, body) = match (s.find('{'), s.rfind('}')) {
            (Some(a), Some(b)) => (&s[..a], Some((&s[a + 1..b], &s[b + 1..]))),
            _ => (&s[..], None),
        };
        let words: Vec<&str> = head.split_whitespace().collect();
        match (words.as_slice(), body) {
            (["enum", tag], Some((list, tail))) if tail.trim().is_empty() => {
                names.push(tag.to_string());
                for e in list.split(',').map(str::trim).filter(|e| !e.is_empty()) {
                    names.push(e.split('=').next().unwrap().trim().to_string());
                }
            }
            (["typedef", "struct", tag], Some((_, alias))) => {
                names.push(tag.to_string());
                names.push(alias.trim().to_string());
            }
            (["typedef", "struct", tag, alias], None) => {
                names.push(tag.to_string());
                names.push(alias.to_string());
            }
            (["typedef", .., alias], None) if !head.contains('(') => names.push(alias.to_string()),
            (_, None) if head.contains('(') && !head.starts_with("typedef") => {
                names.push(last_ident(&head[..head.find('(').unwrap()]))
            }
            _ => panic!("unrecognised file-scope item `{s}`"),
        }
    }
    names
}

#[test]
fn header_exports_only_prefixed_names() {
    let h = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/dem2d.h"))
        .unwrap();
    let names = exported_names(&h);
    // The parser sees every kind of item.
    for known in [
        "DEM2D_VERSION_MAJOR",
        "DEM2D_STATUS_OK",
        "dem2d_status",
        "dem2d_scene",
        "dem2d_wall",
        "dem2d_version",
        "dem2d_scene_new",
    ] {
        assert!(names.iter().any(|n| n == known), "parser missed `{known}`");
    }
    let bad: Vec<&String> = names
        .iter()
        .filter(|n| !n.starts_with("dem2d_") && !n.starts_with("DEM2D_"))
        .collect();
    assert!(
        bad.is_empty(),
        "header items without the dem2d_ / DEM2D_ prefix: {bad:?}"
    );
}

#[test]
fn header_prefix_check_catches_a_leak() {
    let leaked = "#ifndef DEM2D_H\n#define DEM2D_H\n#define Compaction_TAPER 0.05\n\
                  typedef struct Foo { double x; } Foo;\nint bar(int a);\n#endif\n";
    let names = exported_names(leaked);
    assert_eq!(names, ["DEM2D_H", "Compaction_TAPER", "Foo", "Foo", "bar"]);
}

/// The header is read by C programmers: no Rust doc syntax or Rust-only
/// references in its comments (the banner names the sources it came from).
#[test]
fn header_has_no_rust_isms() {
    let h = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/dem2d.h"))
        .unwrap();
    let body = &h[h.find("*/").unwrap()..];
    for bad in [
        "[`", "# Safety", "Rust", "::", "Option<", "&mut", "Result<", "`Ok`", "`Err", "Vec2",
        "Mat2", "usize",
    ] {
        assert!(!body.contains(bad), "header contains `{bad}`");
    }
}
