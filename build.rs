//! Sets the SONAME of the shared library, `libgraspmc.so.0.<minor>` while the version is 0.x
//! (cargo-c's rule: any minor bump before 1.0 is an ABI break). Nothing else happens here.

fn main() {
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR").expect("cargo sets CARGO_PKG_VERSION_MAJOR");
    let minor = std::env::var("CARGO_PKG_VERSION_MINOR").expect("cargo sets CARGO_PKG_VERSION_MINOR");
    let soname = if major == "0" {
        format!("libgraspmc.so.0.{minor}")
    } else {
        format!("libgraspmc.so.{major}")
    };
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{soname}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
