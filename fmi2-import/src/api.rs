//! The `fmi2*` C functions of a loaded shared library, resolved once into plain function
//! pointers (no symbol lookup after loading), and `c_text`, reading the C strings they and
//! the FMU's logger calls hand over.

use crate::error::{Error, Result};
use fmi2_spec::functions::{
    Fmi2DoStep, Fmi2EnterInitializationMode, Fmi2ExitInitializationMode, Fmi2FreeInstance, Fmi2GetBoolean,
    Fmi2GetBooleanStatus, Fmi2GetInteger, Fmi2GetReal, Fmi2GetRealStatus, Fmi2GetString, Fmi2GetTypesPlatform,
    Fmi2GetVersion, Fmi2Instantiate, Fmi2Reset, Fmi2SetBoolean, Fmi2SetDebugLogging, Fmi2SetInteger, Fmi2SetReal,
    Fmi2SetString, Fmi2SetupExperiment, Fmi2Terminate,
};
use libloading::Library;
use std::ffi::{c_char, CStr};
use std::path::Path;

pub use fmi2_spec::c::Fmi2Component as Component;

/// The FMI 2.0 Co-Simulation functions the master uses, each of the type the standard's
/// `fmi2FunctionTypes.h` gives it ([`fmi2_spec::functions`]).
#[derive(Clone, Copy)]
pub struct Fmi2Api {
    pub get_version: Fmi2GetVersion,
    pub get_types_platform: Fmi2GetTypesPlatform,
    pub instantiate: Fmi2Instantiate,
    pub free_instance: Fmi2FreeInstance,
    pub set_debug_logging: Fmi2SetDebugLogging,
    pub setup_experiment: Fmi2SetupExperiment,
    pub enter_initialization_mode: Fmi2EnterInitializationMode,
    pub exit_initialization_mode: Fmi2ExitInitializationMode,
    pub terminate: Fmi2Terminate,
    pub reset: Fmi2Reset,
    pub get_real: Fmi2GetReal,
    pub get_integer: Fmi2GetInteger,
    pub get_boolean: Fmi2GetBoolean,
    pub get_string: Fmi2GetString,
    pub set_real: Fmi2SetReal,
    pub set_integer: Fmi2SetInteger,
    pub set_boolean: Fmi2SetBoolean,
    pub set_string: Fmi2SetString,
    pub do_step: Fmi2DoStep,
    pub get_boolean_status: Fmi2GetBooleanStatus,
    pub get_real_status: Fmi2GetRealStatus,
}

impl Fmi2Api {
    /// Resolve every function; the first missing one is an [`Error::MissingSymbol`].
    ///
    /// # Safety
    /// The library must be an FMI 2.0 FMU binary: the symbols are assumed to have the C
    /// signatures of the FMI 2.0 standard.
    pub unsafe fn resolve(lib: &Library, fmu: &Path, library: &str) -> Result<Self> {
        macro_rules! sym {
            ($name:literal) => {
                symbol(lib, fmu, library, $name)?
            };
        }
        Ok(Fmi2Api {
            get_version: sym!("fmi2GetVersion"),
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            set_string: sym!("fmi2SetString"),
            do_step: sym!("fmi2DoStep"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
            get_real_status: sym!("fmi2GetRealStatus"),
        })
    }
}

/// The function `name` of `lib` as the function pointer type `T`; a missing one is an
/// [`Error::MissingSymbol`] naming it (for [`Fmi2Api::resolve`] and the FMI 3.0 one).
///
/// # Safety
/// `T` must be the C signature the standard gives `name`.
pub(crate) unsafe fn symbol<T: Copy>(lib: &Library, fmu: &Path, library: &str, name: &'static str) -> Result<T> {
    let mut bytes = name.as_bytes().to_vec();
    bytes.push(0);
    lib.get::<T>(&bytes).map(|s| *s).map_err(|e| Error::MissingSymbol {
        fmu: fmu.to_path_buf(),
        library: library.to_string(),
        symbol: name,
        reason: e.to_string(),
    })
}

/// A C string as Rust text (lossy; "" for NULL).
///
/// # Safety
/// `p` must be NULL or a valid NUL-terminated string.
pub(crate) unsafe fn c_text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}
