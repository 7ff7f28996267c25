//! The function types of the FMI 3.0 API, as `fmi3FunctionTypes.h` declares them
//! (`fmi3DoStepTYPE` is [`Fmi3DoStep`], and so on): every function of the header, since an
//! FMI 3.0 binary exports them all, whichever interface types it supports.
//!
//! An exporter (`fmi3-export`'s `export_fmu3!`) checks at compile time that each symbol it
//! writes has its type here, and an importer resolves each symbol as its type here.

use crate::c::*;
use std::ffi::c_char;

/// `fmi3GetVersionTYPE`: `"3.0"`.
pub type Fmi3GetVersion = unsafe extern "C" fn() -> *const c_char;
/// `fmi3SetDebugLoggingTYPE(instance, loggingOn, nCategories, categories[])`.
pub type Fmi3SetDebugLogging =
    unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, usize, *const Fmi3String) -> Fmi3Status;

/// `fmi3InstantiateModelExchangeTYPE(instanceName, instantiationToken, resourcePath, visible,
/// loggingOn, instanceEnvironment, logMessage)`.
pub type Fmi3InstantiateModelExchange = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3InstanceEnvironment,
    Fmi3LogMessageCallback,
) -> Fmi3Instance;
/// `fmi3InstantiateCoSimulationTYPE(instanceName, instantiationToken, resourcePath, visible,
/// loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables[],
/// nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate)`.
pub type Fmi3InstantiateCoSimulation = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *const Fmi3ValueReference,
    usize,
    Fmi3InstanceEnvironment,
    Fmi3LogMessageCallback,
    Fmi3IntermediateUpdateCallback,
) -> Fmi3Instance;
/// `fmi3InstantiateScheduledExecutionTYPE(instanceName, instantiationToken, resourcePath,
/// visible, loggingOn, instanceEnvironment, logMessage, clockUpdate, lockPreemption,
/// unlockPreemption)`.
pub type Fmi3InstantiateScheduledExecution = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3InstanceEnvironment,
    Fmi3LogMessageCallback,
    Fmi3ClockUpdateCallback,
    Fmi3LockPreemptionCallback,
    Fmi3UnlockPreemptionCallback,
) -> Fmi3Instance;
/// `fmi3FreeInstanceTYPE(instance)`.
pub type Fmi3FreeInstance = unsafe extern "C" fn(Fmi3Instance);

/// `fmi3EnterInitializationModeTYPE(instance, toleranceDefined, tolerance, startTime,
/// stopTimeDefined, stopTime)`.
pub type Fmi3EnterInitializationMode = unsafe extern "C" fn(
    Fmi3Instance,
    Fmi3Boolean,
    Fmi3Float64,
    Fmi3Float64,
    Fmi3Boolean,
    Fmi3Float64,
) -> Fmi3Status;
/// `fmi3ExitInitializationModeTYPE`, `fmi3EnterEventModeTYPE`, `fmi3TerminateTYPE`,
/// `fmi3ResetTYPE`, `fmi3EnterConfigurationModeTYPE`, `fmi3ExitConfigurationModeTYPE`,
/// `fmi3EvaluateDiscreteStatesTYPE`, `fmi3EnterContinuousTimeModeTYPE`,
/// `fmi3EnterStepModeTYPE`: `(instance)`.
pub type Fmi3InstanceCall = unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status;
pub type Fmi3ExitInitializationMode = Fmi3InstanceCall;
pub type Fmi3EnterEventMode = Fmi3InstanceCall;
pub type Fmi3Terminate = Fmi3InstanceCall;
pub type Fmi3Reset = Fmi3InstanceCall;
pub type Fmi3EnterConfigurationMode = Fmi3InstanceCall;
pub type Fmi3ExitConfigurationMode = Fmi3InstanceCall;
pub type Fmi3EvaluateDiscreteStates = Fmi3InstanceCall;
pub type Fmi3EnterContinuousTimeMode = Fmi3InstanceCall;
pub type Fmi3EnterStepMode = Fmi3InstanceCall;

/// `fmi3Get<T>TYPE(instance, valueReferences[], nValueReferences, values[], nValues)`.
pub type Fmi3Get<T> = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut T,
    usize,
) -> Fmi3Status;
/// `fmi3Set<T>TYPE(instance, valueReferences[], nValueReferences, values[], nValues)`.
pub type Fmi3Set<T> = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const T,
    usize,
) -> Fmi3Status;
/// `fmi3GetBinaryTYPE(instance, valueReferences[], nValueReferences, valueSizes[], values[],
/// nValues)`.
pub type Fmi3GetBinary = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut usize,
    *mut Fmi3Binary,
    usize,
) -> Fmi3Status;
/// `fmi3SetBinaryTYPE(instance, valueReferences[], nValueReferences, valueSizes[], values[],
/// nValues)`.
pub type Fmi3SetBinary = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const usize,
    *const Fmi3Binary,
    usize,
) -> Fmi3Status;
/// `fmi3GetClockTYPE(instance, valueReferences[], nValueReferences, values[])`.
pub type Fmi3GetClock = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3Clock,
) -> Fmi3Status;
/// `fmi3SetClockTYPE(instance, valueReferences[], nValueReferences, values[])`.
pub type Fmi3SetClock = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Clock,
) -> Fmi3Status;

/// `fmi3GetNumberOfVariableDependenciesTYPE(instance, valueReference, *nDependencies)`.
pub type Fmi3GetNumberOfVariableDependencies =
    unsafe extern "C" fn(Fmi3Instance, Fmi3ValueReference, *mut usize) -> Fmi3Status;
/// `fmi3GetVariableDependenciesTYPE(instance, dependent, elementIndicesOfDependent[],
/// independents[], elementIndicesOfIndependents[], dependencyKinds[], nDependencies)`.
pub type Fmi3GetVariableDependencies = unsafe extern "C" fn(
    Fmi3Instance,
    Fmi3ValueReference,
    *mut usize,
    *mut Fmi3ValueReference,
    *mut usize,
    *mut Fmi3DependencyKind,
    usize,
) -> Fmi3Status;

/// `fmi3GetFMUStateTYPE(instance, *FMUState)`.
pub type Fmi3GetFmuState = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
/// `fmi3SetFMUStateTYPE(instance, FMUState)`.
pub type Fmi3SetFmuState = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> Fmi3Status;
/// `fmi3FreeFMUStateTYPE(instance, *FMUState)`.
pub type Fmi3FreeFmuState = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
/// `fmi3SerializedFMUStateSizeTYPE(instance, FMUState, *size)`.
pub type Fmi3SerializedFmuStateSize =
    unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Fmi3Status;
/// `fmi3SerializeFMUStateTYPE(instance, FMUState, serializedState[], size)`.
pub type Fmi3SerializeFmuState =
    unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut Fmi3Byte, usize) -> Fmi3Status;
/// `fmi3DeserializeFMUStateTYPE(instance, serializedState[], size, *FMUState)`.
pub type Fmi3DeserializeFmuState =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3Byte, usize, *mut Fmi3FmuState) -> Fmi3Status;

/// `fmi3GetDirectionalDerivativeTYPE` and `fmi3GetAdjointDerivativeTYPE(instance, unknowns[],
/// nUnknowns, knowns[], nKnowns, seed[], nSeed, sensitivity[], nSensitivity)`.
pub type Fmi3GetDerivative = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Float64,
    usize,
    *mut Fmi3Float64,
    usize,
) -> Fmi3Status;
pub type Fmi3GetDirectionalDerivative = Fmi3GetDerivative;
pub type Fmi3GetAdjointDerivative = Fmi3GetDerivative;

/// `fmi3GetIntervalDecimalTYPE(instance, valueReferences[], n, intervals[], qualifiers[])`.
pub type Fmi3GetIntervalDecimal = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3Float64,
    *mut Fmi3IntervalQualifier,
) -> Fmi3Status;
/// `fmi3GetIntervalFractionTYPE(instance, valueReferences[], n, counters[], resolutions[],
/// qualifiers[])`.
pub type Fmi3GetIntervalFraction = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3UInt64,
    *mut Fmi3UInt64,
    *mut Fmi3IntervalQualifier,
) -> Fmi3Status;
/// `fmi3GetShiftDecimalTYPE(instance, valueReferences[], n, shifts[])`.
pub type Fmi3GetShiftDecimal = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3Float64,
) -> Fmi3Status;
/// `fmi3GetShiftFractionTYPE(instance, valueReferences[], n, counters[], resolutions[])`.
pub type Fmi3GetShiftFraction = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3UInt64,
    *mut Fmi3UInt64,
) -> Fmi3Status;
/// `fmi3SetIntervalDecimalTYPE(instance, valueReferences[], n, intervals[])`.
pub type Fmi3SetIntervalDecimal = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Float64,
) -> Fmi3Status;
/// `fmi3SetIntervalFractionTYPE(instance, valueReferences[], n, counters[], resolutions[])`.
pub type Fmi3SetIntervalFraction = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3UInt64,
    *const Fmi3UInt64,
) -> Fmi3Status;
/// `fmi3SetShiftDecimalTYPE(instance, valueReferences[], n, shifts[])`.
pub type Fmi3SetShiftDecimal = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Float64,
) -> Fmi3Status;
/// `fmi3SetShiftFractionTYPE(instance, valueReferences[], n, counters[], resolutions[])`.
pub type Fmi3SetShiftFraction = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3UInt64,
    *const Fmi3UInt64,
) -> Fmi3Status;

/// `fmi3UpdateDiscreteStatesTYPE(instance, *discreteStatesNeedUpdate, *terminateSimulation,
/// *nominalsOfContinuousStatesChanged, *valuesOfContinuousStatesChanged,
/// *nextEventTimeDefined, *nextEventTime)`.
pub type Fmi3UpdateDiscreteStates = unsafe extern "C" fn(
    Fmi3Instance,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
) -> Fmi3Status;
/// `fmi3CompletedIntegratorStepTYPE(instance, noSetFMUStatePriorToCurrentPoint,
/// *enterEventMode, *terminateSimulation)`.
pub type Fmi3CompletedIntegratorStep = unsafe extern "C" fn(
    Fmi3Instance,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
) -> Fmi3Status;
/// `fmi3SetTimeTYPE(instance, time)`.
pub type Fmi3SetTime = unsafe extern "C" fn(Fmi3Instance, Fmi3Float64) -> Fmi3Status;
/// `fmi3SetContinuousStatesTYPE(instance, continuousStates[], nContinuousStates)`.
pub type Fmi3SetContinuousStates =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3Float64, usize) -> Fmi3Status;
/// `fmi3GetContinuousStateDerivativesTYPE`, `fmi3GetEventIndicatorsTYPE`,
/// `fmi3GetContinuousStatesTYPE`, `fmi3GetNominalsOfContinuousStatesTYPE`: `(instance,
/// values[], n)`.
pub type Fmi3GetFloat64Vector =
    unsafe extern "C" fn(Fmi3Instance, *mut Fmi3Float64, usize) -> Fmi3Status;
/// `fmi3GetNumberOfEventIndicatorsTYPE`, `fmi3GetNumberOfContinuousStatesTYPE`: `(instance,
/// *n)`.
pub type Fmi3GetCount = unsafe extern "C" fn(Fmi3Instance, *mut usize) -> Fmi3Status;

/// `fmi3GetOutputDerivativesTYPE(instance, valueReferences[], nValueReferences, orders[],
/// values[], nValues)`.
pub type Fmi3GetOutputDerivatives = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Int32,
    *mut Fmi3Float64,
    usize,
) -> Fmi3Status;
/// `fmi3DoStepTYPE(instance, currentCommunicationPoint, communicationStepSize,
/// noSetFMUStatePriorToCurrentPoint, *eventHandlingNeeded, *terminateSimulation,
/// *earlyReturn, *lastSuccessfulTime)`.
pub type Fmi3DoStep = unsafe extern "C" fn(
    Fmi3Instance,
    Fmi3Float64,
    Fmi3Float64,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
) -> Fmi3Status;
/// `fmi3ActivateModelPartitionTYPE(instance, clockReference, activationTime)`.
pub type Fmi3ActivateModelPartition =
    unsafe extern "C" fn(Fmi3Instance, Fmi3ValueReference, Fmi3Float64) -> Fmi3Status;
