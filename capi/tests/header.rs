//! The committed header `capi/include/wmr.h` is exactly what cbindgen generates from
//! `capi/src/lib.rs` (and the modules it declares) with `capi/cbindgen.toml`, plus the
//! constructors the list of laws generates, whose prototypes `wmr_capi::generated_source`
//! gives as Rust source (cbindgen does not expand macros). On a mismatch the test fails and says how to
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
        }
        let to = copy.join(path.file_name().unwrap());
        std::fs::write(&to, text).unwrap_or_else(|e| panic!("{}: {e}", to.display()));
    }
    copy.join("lib.rs")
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
