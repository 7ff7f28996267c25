//! The crate's integration tests as one test binary: every release-profile test binary
//! monomorphises and links the whole dependency tree again (about 15 s of CPU each), so the
//! test files are modules of this one (their tests run in parallel as before).

#[path = "../../core/tests/common/mod.rs"]
mod common;
#[path = "../../../fmi2-import/tests/common/rezip.rs"]
mod rezip;

mod archives;
mod batch;
mod bench;
mod fit;
mod inertia;
mod isolation;
mod optimize;
mod outputs;
mod plots;
mod results;
mod robustness;
mod runs;
mod sweep;
