//! The checked-in `include/sslplan.h` is what cbindgen generates from this crate now.
//! `SSLPLAN_BLESS=1 cargo test -p sslplan-capi --test header` rewrites it.

use std::path::Path;

#[test]
fn checked_in_header_is_up_to_date() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let header = crate_dir.join("../../include/sslplan.h");
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))
        .expect("crates/capi/cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    if std::env::var_os("SSLPLAN_BLESS").is_some() {
        std::fs::write(&header, &fresh).expect("write include/sslplan.h");
        return;
    }
    let checked_in = std::fs::read(&header).unwrap_or_default();
    assert!(
        checked_in == fresh,
        "include/sslplan.h differs from a fresh cbindgen generation; regenerate it with \
         `SSLPLAN_BLESS=1 cargo test -p sslplan-capi --test header` and commit it"
    );
}
