//! What the FMI 3.0 standard defines and both sides of the API read, for Co-Simulation:
//! the C side of the API that `fmi3-export` (an exporter's glue) and `fmi2-import`'s FMI 3.0
//! path (an importer) share.
//!
//! - [`c`]: the C types of `fmi3PlatformTypes.h` (`fmi3Instance`, `fmi3Float64`,
//!   `fmi3Boolean` = C `bool`, ...), the status, dependency-kind and interval-qualifier
//!   codes, and the callback types of `fmi3FunctionTypes.h`;
//! - [`functions`]: the types of the `fmi3*` functions (`fmi3InstantiateCoSimulationTYPE` &
//!   co.), all 83 of the header, which an exporter's symbols are checked against and an
//!   importer's symbol table is made of;
//!
//! Nothing here implements behaviour of either side: an importer and an exporter written
//! against this crate agree only on what the standard itself prints.

pub mod c;
pub mod functions;
