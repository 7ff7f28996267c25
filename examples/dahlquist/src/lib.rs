//! The example FMU of `fmi2-export` and `fmi3-export`: the source is
//! `fmi2-export/examples/dahlquist.rs` (shown in that crate's documentation), built here as
//! a cdylib (`--features fmu`) and packaged by `cargo xtask package --tests`.

include!("../../../fmi2-export/examples/dahlquist.rs");
