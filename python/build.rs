//! No build step: this script exists so that its build-dependency (`syn` with `full`, see
//! Cargo.toml) makes a build of this crate alone (maturin's) compile the proc macros with the
//! features the workspace build uses, and so reuse them and everything built on them.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
}
