//! What `fescycle bench` does beyond measuring in this process
//! ([`fescycle_experiments::bench::measure`]): the parts that drive other processes, and the
//! table it prints.
//!
//! - [`fmpy`]: **single FMU, FMPy vs ours**: `fes_bike` alone driven by the inputs it
//!   received in the scenario run (the library's replay, `bike_inputs.csv`), once by
//!   `fmpy.simulate_fmu` (FMPy's own master, the FMU pre-extracted, times from Python's
//!   `perf_counter` around the call, so interpreter start and imports are not counted, but
//!   each call instantiates the FMU) beside our master's time; the final crank angle of both
//!   is compared;
//! - [`peak_memory`]: with `--long`, the **peak memory** (peak RSS, `ru_maxrss` from `wait4`,
//!   Unix only) of a child `fescycle run --quiet --no-figures` of a `--long-seconds` (1200 s)
//!   version of the scenario, which streams its results instead of holding them;
//! - [`table`]: the report (`<out>/bench.json`) as a table for a terminal.

pub mod fmpy;
pub mod peak_memory;
pub mod table;

use fescycle::Error;

fn tool(message: impl Into<String>) -> Error {
    Error::Tool { what: "bench", message: message.into() }
}
