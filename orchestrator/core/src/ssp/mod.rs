//! The whole system as SSP 1.0 (System Structure and Parameterization): an `.ssp` zip with
//! `SystemStructure.ssd` at its root and the FMUs under `resources/`, which libcosim,
//! OMSimulator and FMPy (`fmpy.ssp.simulation.simulate_ssp`) read.
//!
//! [`export`] (`fescycle export-ssp SCENARIO -o system.ssp`) writes, from a scenario built
//! against its FMUs:
//! - one `ssd:Component` per instance (`source="resources/<fmu>"`, the FMU copied in), with
//!   an `ssd:Connector` (kind, `ssc:Real unit`/`ssc:Integer`/`ssc:Boolean`/`ssc:String`)
//!   for every variable a connection uses and every recorded output;
//! - every `[[connections]]` entry as an `ssd:Connection`;
//! - the scenario's parameter values (converted to each variable's unit) as one inline
//!   `ssd:ParameterBinding` per component (`ssv:Real value unit`, `ssv:Integer`,
//!   `ssv:Boolean`, `ssv:String`; enumerations as `ssv:Integer` with the item's value);
//! - `ssd:Units` with each unit's `ssc:BaseUnit` from the modelDescriptions;
//! - `ssd:DefaultExperiment startTime stopTime` with the communication step where libcosim
//!   reads it (`osp:FixedStepAlgorithm baseStepSize` in an OSP annotation);
//! - what SSP has no element for in a `fescycle:Scenario` annotation (algorithm, stepping
//!   order, initialisation, time grid, recorded variables and interval, metrics start, input
//!   tables with their CSV files in `resources/`): fescycle reads it back, other tools ignore
//!   it.
//!
//! Enumeration connectors and values are written as `ssc:Integer` and `ssv:Integer` (libcosim
//! 0.11 aborts on `ssc:Enumeration` and `ssv:Enumeration`; FMI exchanges enumerations as
//! Integer); the reader takes `ssv:Enumeration` by item name too. Inputs driven by
//! input tables get no connector: FMPy's `simulate_ssp` sets every input connector (0 when
//! nothing drives it), so tables are for fescycle only.
//!
//! [`read`] (`fescycle run|validate system.ssp`, an unpacked directory or the `.ssd` file)
//! reads such a file, or any SSP 1.0 system of FMI 2.0 Co-Simulation FMUs whose connections
//! join component connectors one to one: components, connectors (checked against each FMU's
//! modelDescription: the variable exists, its causality matches the kind, its type matches),
//! connections (same type and unit on both ends), parameter bindings inline or from `.ssv`
//! files (with `prefix`), on the components or on the system (`component.variable`
//! names), the default experiment and the step annotation. Without a `fescycle:Scenario`
//! annotation the system runs with Jacobi (what libcosim's fixed-step algorithm and FMPy
//! do), the components' order, and every output connector recorded.
//!
//! Not supported, each refused with a message naming the element: nested systems, signal
//! dictionaries, system-level connectors, connection transformations (linear, mappings),
//! parameter mappings, binary values, component types other than FMUs. The SSD is read
//! with `quick-xml` + serde; every error names the file, the line and the element.
//!
//! What an SSP file references stays inside it ([`sources`]): an archive is unpacked
//! confined and bounded ([`fmi2_import::unpack`]: regular files and folders only, limits on
//! entries, size and compression ratio), and every `source` and input table `file` must name
//! a file inside the archive (or the folder of an unpacked `.ssd`), unless
//! `FESCYCLE_ALLOW_OUTSIDE_SOURCES=1`. Messages never quote the files' text.

mod export;
mod read;
pub mod sources;
pub mod xml;

pub use export::{export, export_to, Exported};
pub use read::{is_ssp, read};

use crate::TomlFile;
use crate::error::Result;
use crate::scenario::Scenario;
use std::path::Path;

/// A scenario from a file: an SSP system ([`is_ssp`]: an `.ssp` archive, an `.ssd` file or a
/// directory holding `SystemStructure.ssd`), else a TOML scenario file.
pub fn load(path: &Path) -> Result<Scenario> {
    if is_ssp(path) {
        read(path)
    } else {
        Scenario::from_file(path)
    }
}
