//! The crate's integration tests as one test binary: every release-profile test binary
//! monomorphises and links the whole dependency tree again (about 15 s of CPU each), so the
//! test files are modules of this one (their tests run in parallel as before).

mod common;

mod archive_confined;
mod fmu_robustness;
mod fmi3;
mod import;
