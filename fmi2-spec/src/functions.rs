//! The function types of the FMI 2.0 API, as `fmi2FunctionTypes.h` declares them
//! (`fmi2InstantiateTYPE` is [`Fmi2Instantiate`], and so on): the functions common to both
//! interface types and those of Co-Simulation, the 34 an FMI 2.0 Co-Simulation FMU exports.
//! The Model Exchange functions are left out: neither side of this project uses them.
//!
//! The exporter (`fmi2-export`'s `export_fmu!`) checks at compile time that each symbol it
//! writes has its type here, and the importer (`fmi2-import`'s `Fmi2Api`) resolves each symbol
//! as its type here, so both sides agree with the standard and with each other.

use crate::c::{
    Fmi2Boolean, Fmi2Byte, Fmi2CallbackFunctions, Fmi2Component, Fmi2FmuState, Fmi2Integer, Fmi2Real, Fmi2Status,
    Fmi2StatusKind, Fmi2String, Fmi2Type, Fmi2ValueReference,
};
use std::ffi::c_char;

// ----- inquire version numbers of the header files, set the debug logging -----

/// `fmi2GetTypesPlatformTYPE`: `"default"`.
pub type Fmi2GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
/// `fmi2GetVersionTYPE`: `"2.0"`.
pub type Fmi2GetVersion = unsafe extern "C" fn() -> *const c_char;
/// `fmi2SetDebugLoggingTYPE(c, loggingOn, nCategories, categories[])`.
pub type Fmi2SetDebugLogging = unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status;

// ----- creation and destruction of instances -----

/// `fmi2InstantiateTYPE(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions,
/// visible, loggingOn)`.
pub type Fmi2Instantiate = unsafe extern "C" fn(
    Fmi2String,
    Fmi2Type,
    Fmi2String,
    Fmi2String,
    *const Fmi2CallbackFunctions,
    Fmi2Boolean,
    Fmi2Boolean,
) -> Fmi2Component;
/// `fmi2FreeInstanceTYPE(c)`.
pub type Fmi2FreeInstance = unsafe extern "C" fn(Fmi2Component);

// ----- initialisation, termination, reset -----

/// `fmi2SetupExperimentTYPE(c, toleranceDefined, tolerance, startTime, stopTimeDefined,
/// stopTime)`.
pub type Fmi2SetupExperiment =
    unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, Fmi2Real, Fmi2Real, Fmi2Boolean, Fmi2Real) -> Fmi2Status;
/// `fmi2EnterInitializationModeTYPE(c)`.
pub type Fmi2EnterInitializationMode = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
/// `fmi2ExitInitializationModeTYPE(c)`.
pub type Fmi2ExitInitializationMode = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
/// `fmi2TerminateTYPE(c)`.
pub type Fmi2Terminate = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
/// `fmi2ResetTYPE(c)`.
pub type Fmi2Reset = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;

// ----- getting and setting variable values: (c, vr[], nvr, value[]) -----

/// `fmi2GetRealTYPE`.
pub type Fmi2GetReal = unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Real) -> Fmi2Status;
/// `fmi2GetIntegerTYPE`.
pub type Fmi2GetInteger =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Integer) -> Fmi2Status;
/// `fmi2GetBooleanTYPE`.
pub type Fmi2GetBoolean =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2Boolean) -> Fmi2Status;
/// `fmi2GetStringTYPE`.
pub type Fmi2GetString = unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2String) -> Fmi2Status;
/// `fmi2SetRealTYPE`.
pub type Fmi2SetReal = unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Real) -> Fmi2Status;
/// `fmi2SetIntegerTYPE`.
pub type Fmi2SetInteger =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Integer) -> Fmi2Status;
/// `fmi2SetBooleanTYPE`.
pub type Fmi2SetBoolean =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2Boolean) -> Fmi2Status;
/// `fmi2SetStringTYPE`.
pub type Fmi2SetString =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2String) -> Fmi2Status;

// ----- getting, setting and serialising the FMU state -----

/// `fmi2GetFMUstateTYPE(c, &FMUstate)`.
pub type Fmi2GetFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
/// `fmi2SetFMUstateTYPE(c, FMUstate)`.
pub type Fmi2SetFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status;
/// `fmi2FreeFMUstateTYPE(c, &FMUstate)`.
pub type Fmi2FreeFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
/// `fmi2SerializedFMUstateSizeTYPE(c, FMUstate, &size)`.
pub type Fmi2SerializedFmuStateSize = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status;
/// `fmi2SerializeFMUstateTYPE(c, FMUstate, serializedState[], size)`.
pub type Fmi2SerializeFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status;
/// `fmi2DeSerializeFMUstateTYPE(c, serializedState[], size, &FMUstate)`.
pub type Fmi2DeSerializeFmuState =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> Fmi2Status;

// ----- partial derivatives -----

/// `fmi2GetDirectionalDerivativeTYPE(c, vUnknown_ref[], nUnknown, vKnown_ref[], nKnown,
/// dvKnown[], dvUnknown[])`.
pub type Fmi2GetDirectionalDerivative = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Real,
    *mut Fmi2Real,
) -> Fmi2Status;

// ----- Co-Simulation: input and output derivatives, stepping, status -----

/// `fmi2SetRealInputDerivativesTYPE(c, vr[], nvr, order[], value[])`.
pub type Fmi2SetRealInputDerivatives = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Integer,
    *const Fmi2Real,
) -> Fmi2Status;
/// `fmi2GetRealOutputDerivativesTYPE(c, vr[], nvr, order[], value[])`.
pub type Fmi2GetRealOutputDerivatives = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Integer,
    *mut Fmi2Real,
) -> Fmi2Status;
/// `fmi2DoStepTYPE(c, currentCommunicationPoint, communicationStepSize,
/// noSetFMUStatePriorToCurrentPoint)`.
pub type Fmi2DoStep = unsafe extern "C" fn(Fmi2Component, Fmi2Real, Fmi2Real, Fmi2Boolean) -> Fmi2Status;
/// `fmi2CancelStepTYPE(c)`.
pub type Fmi2CancelStep = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
/// `fmi2GetStatusTYPE(c, kind, &value)`.
pub type Fmi2GetStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Status) -> Fmi2Status;
/// `fmi2GetRealStatusTYPE(c, kind, &value)`.
pub type Fmi2GetRealStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Real) -> Fmi2Status;
/// `fmi2GetIntegerStatusTYPE(c, kind, &value)`.
pub type Fmi2GetIntegerStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Integer) -> Fmi2Status;
/// `fmi2GetBooleanStatusTYPE(c, kind, &value)`.
pub type Fmi2GetBooleanStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Boolean) -> Fmi2Status;
/// `fmi2GetStringStatusTYPE(c, kind, &value)`.
pub type Fmi2GetStringStatus = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2String) -> Fmi2Status;
