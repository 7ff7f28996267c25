//! What the FMI 2.0 standard defines and both sides of the API read: the one crate that
//! [`fmi2-export`](../fmi2_export/index.html) (the glue the project's FMUs are built with) and
//! [`fmi2-import`](../fmi2_import/index.html) (the importer the master loads FMUs with) share.
//!
//! - [`types`]: the base types (`Real`, `Integer`, `Boolean`, `String`), causality, variability
//!   and `fmi2Status` (FMI 2.0 sections 2.2.7 and 2.1.3);
//! - [`c`]: the C types of the API (`fmi2Component`, `fmi2Real`, `fmi2String`, ...,
//!   `fmi2CallbackFunctions`, `fmi2CallbackLogger`, `fmi2Type`, `fmi2StatusKind`,
//!   `fmi2True`/`fmi2False`), as in `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`;
//! - [`functions`]: the types of the `fmi2*` functions (`fmi2InstantiateTYPE` & co. of
//!   `fmi2FunctionTypes.h`), which the exporter's symbols are checked against and the
//!   importer's symbol table is made of;
//! - [`md`]: the modelDescription.xml schema (`fmi2ModelDescription.xsd` and the files it
//!   includes) as serde types, and [`md::parse`].
//!
//! Nothing here implements behaviour of either side: an importer and an exporter written
//! against this crate agree only on what the standard itself prints.

pub mod c;
pub mod functions;
pub mod md;
pub mod types;

pub use types::{Causality, Status, VarType, Variability};
