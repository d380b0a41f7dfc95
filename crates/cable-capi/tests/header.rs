//! `include/cable.h` is what cbindgen makes of the sources today.

use std::path::Path;

#[test]
fn the_header_has_no_drift_from_the_code() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen reads the crate")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/cable.h");
    if std::env::var_os("CABLE_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == generated,
        "include/cable.h is stale: regenerate it with \
         `CABLE_BLESS=1 cargo test -p cable-capi --test header`"
    );
}
