//! The C types of the FMI 3.0 API (`fmi3PlatformTypes.h`) and the codes and callback types
//! of `fmi3FunctionTypes.h`.

use std::ffi::{c_char, c_int, c_void};

/// `fmi3Instance`: an instance, opaque to the importer.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, passed back to its callbacks.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: a saved state, opaque to the importer.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type Fmi3Float32 = f32;
/// `fmi3Float64`.
pub type Fmi3Float64 = f64;
/// `fmi3Int8`.
pub type Fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type Fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type Fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type Fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type Fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type Fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type Fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type Fmi3UInt64 = u64;
/// `fmi3Boolean`: C99 `bool` (one byte; Rust's `bool` has the same ABI).
pub type Fmi3Boolean = bool;
/// `fmi3Char`.
pub type Fmi3Char = c_char;
/// `fmi3String`.
pub type Fmi3String = *const Fmi3Char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Binary`.
pub type Fmi3Binary = *const Fmi3Byte;
/// `fmi3Clock`: C `bool`.
pub type Fmi3Clock = bool;
/// `fmi3Status` as the C functions return it: [`FMI3_OK`] ... [`FMI3_FATAL`] (the values of
/// `fmi2Status` without `fmi2Pending`).
pub type Fmi3Status = c_int;
/// `fmi3DependencyKind`.
pub type Fmi3DependencyKind = c_int;
/// `fmi3IntervalQualifier`.
pub type Fmi3IntervalQualifier = c_int;

pub const FMI3_OK: Fmi3Status = 0;
pub const FMI3_WARNING: Fmi3Status = 1;
pub const FMI3_DISCARD: Fmi3Status = 2;
pub const FMI3_ERROR: Fmi3Status = 3;
pub const FMI3_FATAL: Fmi3Status = 4;

/// The name the standard gives a status value (`fmi3OK`, `fmi3Warning`, ...).
pub fn status_name(s: Fmi3Status) -> &'static str {
    match s {
        FMI3_OK => "fmi3OK",
        FMI3_WARNING => "fmi3Warning",
        FMI3_DISCARD => "fmi3Discard",
        FMI3_ERROR => "fmi3Error",
        FMI3_FATAL => "fmi3Fatal",
        _ => "an unknown fmi3Status",
    }
}

/// `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`: unlike FMI 2.0's
/// logger it is not variadic, the message is the text.
pub type Fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String)>;
/// `fmi3ClockUpdateCallback(instanceEnvironment)`.
pub type Fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment)>;
/// `fmi3IntermediateUpdateCallback(instanceEnvironment, intermediateUpdateTime,
/// intermediateVariableSetRequested, intermediateVariableGetAllowed, intermediateStepFinished,
/// canReturnEarly, *earlyReturnRequested, *earlyReturnTime)`.
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        Fmi3InstanceEnvironment,
        Fmi3Float64,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Float64,
    ),
>;
/// `fmi3LockPreemptionCallback()`.
pub type Fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback()`.
pub type Fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
