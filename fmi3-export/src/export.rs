//! [`crate::export_fmu3!`]: the 83 `fmi3*` C symbols of a model's cdylib, each a one-line call
//! into [`crate::ffi`] (or into `fmi2-export`'s FMI 2.0 functions where the two standards'
//! C signatures and semantics agree), checked at compile time against its type in
//! `fmi3FunctionTypes.h` ([`fmi3_spec::functions`]).

/// Write the `fmi3*` C symbols of an FMI 3.0 Co-Simulation FMU for a [`Model`] type.
///
/// Use once, in the model's `cdylib` crate, beside `fmi2_export::export_fmu!` (the names do
/// not clash: one library serves the FMI 2.0 and the FMI 3.0 archive):
/// `fmi3_export::export_fmu3!(my_crate::MyModel);`
///
/// [`Model`]: fmi2_export::Model
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::ffi as f;
            use $crate::fmi3_spec::c::*;
            use $crate::fmi3_spec::functions as t;
            type M = $model;
            type I = Fmi3Instance;
            type Vr = Fmi3ValueReference;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                c"3.0".as_ptr()
            }
            const _: t::Fmi3GetVersion = fmi3GetVersion;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: I, on: bool, n: usize, cats: *const Fmi3String) -> Fmi3Status {
                f::set_debug_logging::<M>(c, on, n, cats)
            }
            const _: t::Fmi3SetDebugLogging = fmi3SetDebugLogging;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                _name: Fmi3String, _token: Fmi3String, _res: Fmi3String, _visible: bool, _log_on: bool,
                env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback,
            ) -> I {
                f::instantiate_other::<M>("ModelExchange", log, env)
            }
            const _: t::Fmi3InstantiateModelExchange = fmi3InstantiateModelExchange;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String, token: Fmi3String, res: Fmi3String, visible: bool, log_on: bool, event_mode: bool,
                early_return: bool, required: *const Vr, n_required: usize, env: Fmi3InstanceEnvironment,
                log: Fmi3LogMessageCallback, intermediate: Fmi3IntermediateUpdateCallback,
            ) -> I {
                f::instantiate_co_simulation::<M>(
                    name, token, res, visible, log_on, event_mode, early_return, required, n_required, env, log, intermediate,
                )
            }
            const _: t::Fmi3InstantiateCoSimulation = fmi3InstantiateCoSimulation;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _name: Fmi3String, _token: Fmi3String, _res: Fmi3String, _visible: bool, _log_on: bool,
                env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback, _clock: Fmi3ClockUpdateCallback,
                _lock: Fmi3LockPreemptionCallback, _unlock: Fmi3UnlockPreemptionCallback,
            ) -> I {
                f::instantiate_other::<M>("ScheduledExecution", log, env)
            }
            const _: t::Fmi3InstantiateScheduledExecution = fmi3InstantiateScheduledExecution;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: I) {
                $crate::fmi2_export::ffi::free_instance::<M>(c)
            }
            const _: t::Fmi3FreeInstance = fmi3FreeInstance;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: I, tol_def: bool, tol: f64, start: f64, stop_def: bool, stop: f64,
            ) -> Fmi3Status {
                f::enter_initialization_mode::<M>(c, tol_def, tol, start, stop_def, stop)
            }
            const _: t::Fmi3EnterInitializationMode = fmi3EnterInitializationMode;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: I) -> Fmi3Status {
                $crate::fmi2_export::ffi::exit_initialization_mode::<M>(c)
            }
            const _: t::Fmi3ExitInitializationMode = fmi3ExitInitializationMode;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: I) -> Fmi3Status {
                $crate::fmi2_export::ffi::terminate::<M>(c)
            }
            const _: t::Fmi3Terminate = fmi3Terminate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: I) -> Fmi3Status {
                $crate::fmi2_export::ffi::reset::<M>(c)
            }
            const _: t::Fmi3Reset = fmi3Reset;

            // ----- values -----
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: I, vr: *const Vr, nvr: usize, v: *mut f64, n: usize) -> Fmi3Status {
                f::get_float64::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Get<Fmi3Float64> = fmi3GetFloat64;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: I, vr: *const Vr, nvr: usize, v: *const f64, n: usize) -> Fmi3Status {
                f::set_float64::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Set<Fmi3Float64> = fmi3SetFloat64;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: I, vr: *const Vr, nvr: usize, v: *mut i32, n: usize) -> Fmi3Status {
                f::get_int32::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Get<Fmi3Int32> = fmi3GetInt32;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: I, vr: *const Vr, nvr: usize, v: *const i32, n: usize) -> Fmi3Status {
                f::set_int32::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Set<Fmi3Int32> = fmi3SetInt32;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(c: I, vr: *const Vr, nvr: usize, v: *mut i64, n: usize) -> Fmi3Status {
                f::get_int64::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Get<Fmi3Int64> = fmi3GetInt64;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(c: I, vr: *const Vr, nvr: usize, v: *const i64, n: usize) -> Fmi3Status {
                f::set_int64::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Set<Fmi3Int64> = fmi3SetInt64;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: I, vr: *const Vr, nvr: usize, v: *mut bool, n: usize) -> Fmi3Status {
                f::get_boolean::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Get<Fmi3Boolean> = fmi3GetBoolean;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: I, vr: *const Vr, nvr: usize, v: *const bool, n: usize) -> Fmi3Status {
                f::set_boolean::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Set<Fmi3Boolean> = fmi3SetBoolean;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(c: I, vr: *const Vr, nvr: usize, v: *mut Fmi3String, n: usize) -> Fmi3Status {
                f::get_string::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Get<Fmi3String> = fmi3GetString;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(c: I, vr: *const Vr, nvr: usize, v: *const Fmi3String, n: usize) -> Fmi3Status {
                f::set_string::<M>(c, vr, nvr, v, n)
            }
            const _: t::Fmi3Set<Fmi3String> = fmi3SetString;

            // Types without variables here.
            $crate::__fmi3_no_variables!(M, I, Vr,
                fmi3GetFloat32 fmi3SetFloat32 Fmi3Float32 "Float32",
                fmi3GetInt8 fmi3SetInt8 Fmi3Int8 "Int8",
                fmi3GetUInt8 fmi3SetUInt8 Fmi3UInt8 "UInt8",
                fmi3GetInt16 fmi3SetInt16 Fmi3Int16 "Int16",
                fmi3GetUInt16 fmi3SetUInt16 Fmi3UInt16 "UInt16",
                fmi3GetUInt32 fmi3SetUInt32 Fmi3UInt32 "UInt32",
                fmi3GetUInt64 fmi3SetUInt64 Fmi3UInt64 "UInt64"
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: I, vr: *const Vr, nvr: usize, _s: *mut usize, _v: *mut Fmi3Binary, _n: usize) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3GetBinary", "Binary", vr, nvr)
            }
            const _: t::Fmi3GetBinary = fmi3GetBinary;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: I, vr: *const Vr, nvr: usize, _s: *const usize, _v: *const Fmi3Binary, _n: usize) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3SetBinary", "Binary", vr, nvr)
            }
            const _: t::Fmi3SetBinary = fmi3SetBinary;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: I, vr: *const Vr, nvr: usize, _v: *mut Fmi3Clock) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3GetClock", "Clock", vr, nvr)
            }
            const _: t::Fmi3GetClock = fmi3GetClock;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: I, vr: *const Vr, nvr: usize, _v: *const Fmi3Clock) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3SetClock", "Clock", vr, nvr)
            }
            const _: t::Fmi3SetClock = fmi3SetClock;

            // ----- FMU state -----
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: I, s: *mut Fmi3FmuState) -> Fmi3Status {
                $crate::fmi2_export::ffi::get_fmu_state::<M>(c, s)
            }
            const _: t::Fmi3GetFmuState = fmi3GetFMUState;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: I, s: Fmi3FmuState) -> Fmi3Status {
                $crate::fmi2_export::ffi::set_fmu_state::<M>(c, s)
            }
            const _: t::Fmi3SetFmuState = fmi3SetFMUState;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: I, s: *mut Fmi3FmuState) -> Fmi3Status {
                $crate::fmi2_export::ffi::free_fmu_state::<M>(c, s)
            }
            const _: t::Fmi3FreeFmuState = fmi3FreeFMUState;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: I, s: Fmi3FmuState, size: *mut usize) -> Fmi3Status {
                $crate::fmi2_export::ffi::serialized_fmu_state_size::<M>(c, s, size)
            }
            const _: t::Fmi3SerializedFmuStateSize = fmi3SerializedFMUStateSize;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: I, s: Fmi3FmuState, b: *mut Fmi3Byte, size: usize) -> Fmi3Status {
                $crate::fmi2_export::ffi::serialize_fmu_state::<M>(c, s, b, size)
            }
            const _: t::Fmi3SerializeFmuState = fmi3SerializeFMUState;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: I, b: *const Fmi3Byte, size: usize, s: *mut Fmi3FmuState) -> Fmi3Status {
                $crate::fmi2_export::ffi::deserialize_fmu_state::<M>(c, b, size, s)
            }
            const _: t::Fmi3DeserializeFmuState = fmi3DeserializeFMUState;

            // ----- stepping -----
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: I, t: f64, h: f64, no_prior: bool, event: *mut bool, terminate: *mut bool, early: *mut bool, last: *mut f64,
            ) -> Fmi3Status {
                f::do_step::<M>(c, t, h, no_prior, event, terminate, early, last)
            }
            const _: t::Fmi3DoStep = fmi3DoStep;

            // ----- what this FMU does not provide -----
            $crate::__fmi3_unsupported!(M, I,
                fmi3EnterEventMode Fmi3EnterEventMode "hasEventMode is false",
                fmi3EnterStepMode Fmi3EnterStepMode "hasEventMode is false: the instance is in Step Mode after fmi3ExitInitializationMode",
                fmi3EnterConfigurationMode Fmi3EnterConfigurationMode "the FMU has no structural parameters",
                fmi3ExitConfigurationMode Fmi3ExitConfigurationMode "the FMU has no structural parameters",
                fmi3EvaluateDiscreteStates Fmi3EvaluateDiscreteStates "this is a Co-Simulation FMU without Event Mode",
                fmi3EnterContinuousTimeMode Fmi3EnterContinuousTimeMode "this is a Co-Simulation FMU only"
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(c: I, _vr: Vr, _n: *mut usize) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetNumberOfVariableDependencies", "the dependencies are in the modelDescription's ModelStructure")
            }
            const _: t::Fmi3GetNumberOfVariableDependencies = fmi3GetNumberOfVariableDependencies;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: I, _d: Vr, _e: *mut usize, _i: *mut Vr, _ei: *mut usize, _k: *mut Fmi3DependencyKind, _n: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetVariableDependencies", "the dependencies are in the modelDescription's ModelStructure")
            }
            const _: t::Fmi3GetVariableDependencies = fmi3GetVariableDependencies;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: I, _u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _s: *const f64, _ns: usize, _o: *mut f64, _no: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetDirectionalDerivative", "providesDirectionalDerivatives is false")
            }
            const _: t::Fmi3GetDirectionalDerivative = fmi3GetDirectionalDerivative;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: I, _u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _s: *const f64, _ns: usize, _o: *mut f64, _no: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetAdjointDerivative", "providesAdjointDerivatives is false")
            }
            const _: t::Fmi3GetAdjointDerivative = fmi3GetAdjointDerivative;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: I, _vr: *const Vr, _nvr: usize, _o: *const i32, _v: *mut f64, _n: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder is 0")
            }
            const _: t::Fmi3GetOutputDerivatives = fmi3GetOutputDerivatives;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(c: I, _vr: *const Vr, _n: usize, _i: *mut f64, _q: *mut Fmi3IntervalQualifier) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetIntervalDecimal", "the FMU has no clocks")
            }
            const _: t::Fmi3GetIntervalDecimal = fmi3GetIntervalDecimal;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: I, _vr: *const Vr, _n: usize, _k: *mut u64, _r: *mut u64, _q: *mut Fmi3IntervalQualifier,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetIntervalFraction", "the FMU has no clocks")
            }
            const _: t::Fmi3GetIntervalFraction = fmi3GetIntervalFraction;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(c: I, _vr: *const Vr, _n: usize, _s: *mut f64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetShiftDecimal", "the FMU has no clocks")
            }
            const _: t::Fmi3GetShiftDecimal = fmi3GetShiftDecimal;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(c: I, _vr: *const Vr, _n: usize, _k: *mut u64, _r: *mut u64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetShiftFraction", "the FMU has no clocks")
            }
            const _: t::Fmi3GetShiftFraction = fmi3GetShiftFraction;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(c: I, _vr: *const Vr, _n: usize, _i: *const f64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetIntervalDecimal", "the FMU has no clocks")
            }
            const _: t::Fmi3SetIntervalDecimal = fmi3SetIntervalDecimal;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(c: I, _vr: *const Vr, _n: usize, _k: *const u64, _r: *const u64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetIntervalFraction", "the FMU has no clocks")
            }
            const _: t::Fmi3SetIntervalFraction = fmi3SetIntervalFraction;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(c: I, _vr: *const Vr, _n: usize, _s: *const f64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetShiftDecimal", "the FMU has no clocks")
            }
            const _: t::Fmi3SetShiftDecimal = fmi3SetShiftDecimal;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(c: I, _vr: *const Vr, _n: usize, _k: *const u64, _r: *const u64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetShiftFraction", "the FMU has no clocks")
            }
            const _: t::Fmi3SetShiftFraction = fmi3SetShiftFraction;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: I, _a: *mut bool, _b: *mut bool, _c: *mut bool, _d: *mut bool, _e: *mut bool, _t: *mut f64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3UpdateDiscreteStates", "hasEventMode is false")
            }
            const _: t::Fmi3UpdateDiscreteStates = fmi3UpdateDiscreteStates;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(c: I, _p: bool, _e: *mut bool, _t: *mut bool) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3CompletedIntegratorStep", "this is a Co-Simulation FMU only")
            }
            const _: t::Fmi3CompletedIntegratorStep = fmi3CompletedIntegratorStep;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: I, _t: f64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetTime", "this is a Co-Simulation FMU only")
            }
            const _: t::Fmi3SetTime = fmi3SetTime;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: I, _x: *const f64, _n: usize) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetContinuousStates", "this is a Co-Simulation FMU only")
            }
            const _: t::Fmi3SetContinuousStates = fmi3SetContinuousStates;
            $crate::__fmi3_me_vectors!(M, I,
                fmi3GetContinuousStateDerivatives fmi3GetEventIndicators fmi3GetContinuousStates fmi3GetNominalsOfContinuousStates
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: I, n: *mut usize) -> Fmi3Status {
                if !n.is_null() { *n = 0; }
                f::ok::<M>(c, "fmi3GetNumberOfEventIndicators")
            }
            const _: t::Fmi3GetCount = fmi3GetNumberOfEventIndicators;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: I, n: *mut usize) -> Fmi3Status {
                if !n.is_null() { *n = 0; }
                f::ok::<M>(c, "fmi3GetNumberOfContinuousStates")
            }
            const _: t::Fmi3GetCount = fmi3GetNumberOfContinuousStates;
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(c: I, _clock: Vr, _t: f64) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3ActivateModelPartition", "this is a Co-Simulation FMU only")
            }
            const _: t::Fmi3ActivateModelPartition = fmi3ActivateModelPartition;
        };
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($m:ty, $i:ty, $vr:ty, $($get:ident $set:ident $t:ident $name:literal),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $get(c: $i, vr: *const $vr, nvr: usize, _v: *mut $t, _n: usize) -> $crate::fmi3_spec::c::Fmi3Status {
                $crate::ffi::no_variables::<$m>(c, stringify!($get), $name, vr, nvr)
            }
            const _: $crate::fmi3_spec::functions::Fmi3Get<$t> = $get;
            #[no_mangle]
            pub unsafe extern "C" fn $set(c: $i, vr: *const $vr, nvr: usize, _v: *const $t, _n: usize) -> $crate::fmi3_spec::c::Fmi3Status {
                $crate::ffi::no_variables::<$m>(c, stringify!($set), $name, vr, nvr)
            }
            const _: $crate::fmi3_spec::functions::Fmi3Set<$t> = $set;
        )*
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($m:ty, $i:ty, $($name:ident $t:ident $why:literal),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: $i) -> $crate::fmi3_spec::c::Fmi3Status {
                $crate::ffi::unsupported::<$m>(c, stringify!($name), $why)
            }
            const _: $crate::fmi3_spec::functions::$t = $name;
        )*
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_me_vectors {
    ($m:ty, $i:ty, $($name:ident)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: $i, _x: *mut f64, _n: usize) -> $crate::fmi3_spec::c::Fmi3Status {
                $crate::ffi::unsupported::<$m>(c, stringify!($name), "this is a Co-Simulation FMU only")
            }
            const _: $crate::fmi3_spec::functions::Fmi3GetFloat64Vector = $name;
        )*
    };
}
