//! The crate's integration tests as one test binary: every release-profile test binary
//! monomorphises and links the whole dependency tree again (about 15 s of CPU each), so the
//! test files are modules of this one (their tests run in parallel as before).
//! Two stay binaries of their own: `alloc.rs` installs a counting global allocator, and
//! `linear_time.rs` times its cases against a bound, kept out of the other tests' load.

mod common;
#[path = "../../../fmi2-import/tests/common/rezip.rs"]
mod rezip;

mod errors;
mod fmi_features;
mod interactive;
mod module_graph;
mod named_modes;
mod reparameterise;
mod shipped_results;
mod ssp;
mod ssp_confined;
