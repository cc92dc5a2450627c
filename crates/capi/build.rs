//! Gives libsslplan.so its soname on Linux, so programs linked against it record
//! `libsslplan.so` (not the build path) as the library they need.
fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libsslplan.so");
    }
}
