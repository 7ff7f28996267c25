//! Shared helpers of the worker's tests: the packaged FMUs, copies of them with a patched
//! library, and the worker program of this build.
#![allow(dead_code)]

#[path = "../../../../fmi2-import/tests/common/rezip.rs"]
pub mod rezip;

use std::path::{Path, PathBuf};

/// The packaged FMUs ($FES_FMU_DIR or <workspace>/target/fmu); panics (the test fails) when
/// `name` is missing.
pub fn fmu(name: &str) -> PathBuf {
    packaged("FES_FMU_DIR", "fmu", name)
}

/// The packaged test FMUs ($FES_TEST_FMU_DIR or <workspace>/target/fmu-test).
pub fn test_fmu(name: &str) -> PathBuf {
    packaged("FES_TEST_FMU_DIR", "fmu-test", name)
}

/// `name` in the folder `$var`, else `<workspace>/target/<folder>`; it must exist.
fn packaged(var: &str, folder: &str, name: &str) -> PathBuf {
    let dir = std::env::var_os(var)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target").join(folder));
    let f = dir.join(name);
    assert!(f.is_file(), "{} is missing: run `cargo xtask package --tests`, or set {var}", f.display());
    f
}

/// Point the master at this build's worker program.
pub fn use_this_worker() {
    std::env::set_var("FESCYCLE_FMU_WORKER", env!("CARGO_BIN_EXE_fescycle-fmu-worker"));
    std::env::remove_var("FESCYCLE_NO_PROBE");
}

/// A copy of the FMU `src` at `dest` whose shared library (`binaries/linux64/*.so`) `patch`
/// changed; every other entry as it was.
pub fn patched(src: &Path, dest: &Path, patch: impl FnOnce(&mut Vec<u8>)) {
    let mut patch = Some(patch);
    rezip::rezip(src, dest, |name, bytes| {
        if name.starts_with("binaries/") && name.ends_with(".so") {
            if let Some(p) = patch.take() {
                p(bytes);
            }
        }
    });
}

/// Folders `fescycle-*` (unpacked archives, worker folders) in `dir`.
pub fn fmu_folders(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|r| r.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).filter(|n| n.starts_with("fescycle-")).collect())
        .unwrap_or_default()
}

/// A small seeded generator (xorshift64*), so each run corrupts the same bytes.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}
