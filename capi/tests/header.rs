//! The committed header `capi/include/wmr.h` is exactly what cbindgen generates from
//! `capi/src/lib.rs` (and the modules it declares) with `capi/cbindgen.toml`, plus the
//! constructors the list of laws generates, whose prototypes `wmr_capi::generated_source`
//! gives as Rust source (cbindgen does not expand macros), plus the parameter struct of each law
//! the list exposes directly (`wmr_capi::direct_structs`), copied from its source file in
//! `wmr-controllers` under its C name. On a mismatch the test fails and says how to
//! regenerate it: `WMR_BLESS=1 cargo test -p wmr-capi --test header` writes the header.
//!
//! cbindgen runs as a library on the source file (`Builder::with_src`), so no nested cargo
//! runs while the outer one holds its locks.

use std::path::{Path, PathBuf};

const BLESS: &str = "WMR_BLESS=1 cargo test -p wmr-capi --test header";

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A copy of `capi/src` whose `lib.rs` ends with the generated constructors' source, where
/// cbindgen reads the crate as one (one copy per test, which run in parallel).
fn source_with_generated(dir: &Path, test: &str) -> PathBuf {
    let copy = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("wmr_capi_src_{test}"));
    std::fs::create_dir_all(&copy).unwrap_or_else(|e| panic!("{}: {e}", copy.display()));
    for file in std::fs::read_dir(dir.join("src")).unwrap() {
        let path = file.unwrap().path();
        let mut text = std::fs::read_to_string(&path).unwrap();
        if path.file_name() == Some("lib.rs".as_ref()) {
            text += wmr_capi::generated_source();
            for &(c_name, rust) in wmr_capi::direct_structs() {
                text += &direct_struct(c_name, rust);
            }
        }
        let to = copy.join(path.file_name().unwrap());
        std::fs::write(&to, text).unwrap_or_else(|e| panic!("{}: {e}", to.display()));
    }
    copy.join("lib.rs")
}

/// The declaration of the parameter struct `rust` (a path; its last segment is the struct's
/// name) as its file in `controllers/src` writes it, its doc comments and `#[repr(C)]` kept and
/// its other attributes dropped, renamed `c_name`. Panics unless it is `#[repr(C)]` with
/// `f64` and `[f64; 2]` fields only (what C reads as plain numbers).
fn direct_struct(c_name: &str, rust: &str) -> String {
    let name = rust.rsplit("::").next().unwrap().trim();
    let dir = crate_dir().join("../controllers/src");
    let opening = format!("pub struct {name} {{");
    let source = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|f| std::fs::read_to_string(f.unwrap().path()).unwrap())
        .find(|text| text.lines().any(|l| l == opening))
        .unwrap_or_else(|| panic!("no `{opening}` in {}", dir.display()));
    let lines: Vec<&str> = source.lines().collect();
    let at = lines.iter().position(|l| *l == opening).unwrap();
    // The item's doc comment and attributes: the lines above up to a blank line or code.
    let attribute = |l: &str| ["///", "#[", " ", ")]"].iter().any(|p| l.starts_with(p));
    let start = (0..at)
        .rev()
        .find(|&i| !attribute(lines[i]))
        .map_or(0, |i| i + 1);
    let head = &lines[start..at];
    assert!(
        head.contains(&"#[repr(C)]"),
        "`{name}` is exposed directly in C (`{c_name}: repr(C)` in the list) but is not \
         `#[repr(C)]`: give it a mirror in capi/src/mirrors.rs or make it `#[repr(C)]`"
    );
    let end = at + lines[at..].iter().position(|l| *l == "}").unwrap();
    let mut text: String = head
        .iter()
        .filter(|l| l.starts_with("///") || **l == "#[repr(C)]")
        .map(|l| format!("{l}\n"))
        .collect();
    text += &format!("pub struct {c_name} {{\n");
    for line in &lines[at + 1..end] {
        let field = line.trim();
        assert!(
            field.starts_with("///")
                || field.starts_with("pub ")
                    && (field.ends_with(": f64,") || field.ends_with(": [f64; 2],")),
            "`{name}` is exposed directly in C but its line `{field}` is not a documented \
             `pub` field of type f64 or [f64; 2]: give it a mirror in capi/src/mirrors.rs"
        );
        text += &format!("{line}\n");
    }
    text + "}\n\n"
}

#[test]
fn a_direct_struct_is_its_declaration_renamed() {
    // Backstepping is `#[repr(C)]` with three f64 gains (its C mirror is a struct of its own).
    let text = direct_struct("WmrDemo", "$crate :: Backstepping");
    assert!(
        text.starts_with("/// Gains of the backstepping law of eq 7:\n"),
        "{text}"
    );
    assert!(
        !text.contains("cfg_attr") && !text.contains("derive"),
        "{text}"
    );
    assert!(
        text.ends_with("#[repr(C)]\npub struct WmrDemo {\n    /// Gain on the longitudinal error `e1` (1/s), > 0.\n    pub k1: f64,\n    /// Gain on the lateral error `e2` (1/m^2), > 0.\n    pub k2: f64,\n    /// Gain on the heading error `e3` (1/m), > 0.\n    pub k3: f64,\n}\n\n"),
        "{text}"
    );
}

fn generate(dir: &Path, test: &str) -> Vec<u8> {
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("capi/cbindgen.toml: {e}"));
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(source_with_generated(dir, test))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen cannot generate the header from src/lib.rs: {e}"));
    let mut out = Vec::new();
    bindings.write(&mut out);
    out
}

#[test]
fn committed_header_is_what_cbindgen_generates() {
    let dir = crate_dir();
    let path = dir.join("include/wmr.h");
    let fresh = generate(&dir, "committed");
    if std::env::var_os("WMR_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        eprintln!("wrote {}", path.display());
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e}; generate it with `{BLESS}`",
            path.display()
        )
    });
    if committed != fresh {
        let (old, new) = (
            String::from_utf8_lossy(&committed),
            String::from_utf8_lossy(&fresh),
        );
        let first = old
            .lines()
            .zip(new.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| old.lines().count().min(new.lines().count()));
        panic!(
            "capi/include/wmr.h is stale: it differs from what cbindgen generates from \
             capi/src/lib.rs, first at line {}:\n  committed: {:?}\n  generated: {:?}\n\
             regenerate it with `{BLESS}` and commit it",
            first + 1,
            old.lines().nth(first).unwrap_or("<end of file>"),
            new.lines().nth(first).unwrap_or("<end of file>"),
        );
    }
}

#[test]
fn header_declares_every_exported_function() {
    // A guard on the generation itself: an `extern "C"` function cbindgen skipped (a missing
    // `#[no_mangle]`, a type it cannot express) would be absent from both headers alike.
    let mut source = wmr_capi::generated_source().to_string();
    for file in std::fs::read_dir(crate_dir().join("src")).unwrap() {
        source += &std::fs::read_to_string(file.unwrap().path()).unwrap();
    }
    let header = String::from_utf8(generate(&crate_dir(), "declares")).unwrap();
    let exported: Vec<&str> = source
        .split("pub unsafe extern \"C\" fn ")
        .skip(1)
        .map(|rest| rest.split('(').next().unwrap().trim())
        .filter(|name| !name.starts_with('$')) // the constructors' template
        .collect();
    assert!(exported.len() >= 15, "{exported:?}");
    for name in exported {
        assert!(
            header.contains(&format!("{name}(")),
            "`{name}` is exported by capi/src but missing from the generated header"
        );
    }
}
