//! [`crate::export_fmu!`]: the 34 `fmi2*` C symbols of a model's cdylib, each a one-line call
//! into the generic entry points of [`crate::ffi`], written with the C types of
//! `fmi2TypesPlatform.h` ([`fmi2_spec::c`]) and checked at compile time against its type in
//! `fmi2FunctionTypes.h` ([`fmi2_spec::functions`]): a symbol whose signature drifts from the
//! standard's does not build.

/// Write the 34 `fmi2*` C symbols of an FMI 2.0 Co-Simulation FMU for a [`Model`] type.
///
/// Use exactly once, in the model's `cdylib` crate: `fmi2_export::export_fmu!(my_crate::MyModel);`
///
/// [`Model`]: crate::Model
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::ffi as f;
            use $crate::ffi::c::{
                Fmi2Boolean, Fmi2Byte, Fmi2CallbackFunctions, Fmi2Component, Fmi2FmuState, Fmi2Integer, Fmi2Real,
                Fmi2Status, Fmi2StatusKind, Fmi2String, Fmi2Type, Fmi2ValueReference as Vr,
            };
            use $crate::ffi::functions as t;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                c"default".as_ptr()
            }
            const _: t::Fmi2GetTypesPlatform = fmi2GetTypesPlatform;
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                c"2.0".as_ptr()
            }
            const _: t::Fmi2GetVersion = fmi2GetVersion;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: Fmi2Component, on: Fmi2Boolean, n: usize, cats: *const Fmi2String) -> Fmi2Status {
                f::set_debug_logging::<M>(c, on, n, cats)
            }
            const _: t::Fmi2SetDebugLogging = fmi2SetDebugLogging;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String, fmu_type: Fmi2Type, guid: Fmi2String, resources: Fmi2String,
                functions: *const Fmi2CallbackFunctions, visible: Fmi2Boolean, logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                f::instantiate::<M>(name, fmu_type, guid, resources, functions, visible, logging_on)
            }
            const _: t::Fmi2Instantiate = fmi2Instantiate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                f::free_instance::<M>(c)
            }
            const _: t::Fmi2FreeInstance = fmi2FreeInstance;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component, tol_def: Fmi2Boolean, tol: Fmi2Real, start: Fmi2Real, stop_def: Fmi2Boolean, stop: Fmi2Real,
            ) -> Fmi2Status {
                f::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop)
            }
            const _: t::Fmi2SetupExperiment = fmi2SetupExperiment;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                f::enter_initialization_mode::<M>(c)
            }
            const _: t::Fmi2EnterInitializationMode = fmi2EnterInitializationMode;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                f::exit_initialization_mode::<M>(c)
            }
            const _: t::Fmi2ExitInitializationMode = fmi2ExitInitializationMode;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                f::terminate::<M>(c)
            }
            const _: t::Fmi2Terminate = fmi2Terminate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                f::reset::<M>(c)
            }
            const _: t::Fmi2Reset = fmi2Reset;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2Real) -> Fmi2Status {
                f::get_real::<M>(c, vr, n, v)
            }
            const _: t::Fmi2GetReal = fmi2GetReal;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2Integer) -> Fmi2Status {
                f::get_integer::<M>(c, vr, n, v)
            }
            const _: t::Fmi2GetInteger = fmi2GetInteger;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2Boolean) -> Fmi2Status {
                f::get_boolean::<M>(c, vr, n, v)
            }
            const _: t::Fmi2GetBoolean = fmi2GetBoolean;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2String) -> Fmi2Status {
                f::get_string::<M>(c, vr, n, v)
            }
            const _: t::Fmi2GetString = fmi2GetString;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2Real) -> Fmi2Status {
                f::set_real::<M>(c, vr, n, v)
            }
            const _: t::Fmi2SetReal = fmi2SetReal;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2Integer) -> Fmi2Status {
                f::set_integer::<M>(c, vr, n, v)
            }
            const _: t::Fmi2SetInteger = fmi2SetInteger;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2Boolean) -> Fmi2Status {
                f::set_boolean::<M>(c, vr, n, v)
            }
            const _: t::Fmi2SetBoolean = fmi2SetBoolean;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2String) -> Fmi2Status {
                f::set_string::<M>(c, vr, n, v)
            }
            const _: t::Fmi2SetString = fmi2SetString;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                f::get_fmu_state::<M>(c, s)
            }
            const _: t::Fmi2GetFmuState = fmi2GetFMUstate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status {
                f::set_fmu_state::<M>(c, s)
            }
            const _: t::Fmi2SetFmuState = fmi2SetFMUstate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                f::free_fmu_state::<M>(c, s)
            }
            const _: t::Fmi2FreeFmuState = fmi2FreeFMUstate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: Fmi2Component, s: Fmi2FmuState, size: *mut usize) -> Fmi2Status {
                f::serialized_fmu_state_size::<M>(c, s, size)
            }
            const _: t::Fmi2SerializedFmuStateSize = fmi2SerializedFMUstateSize;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: Fmi2Component, s: Fmi2FmuState, b: *mut Fmi2Byte, size: usize) -> Fmi2Status {
                f::serialize_fmu_state::<M>(c, s, b.cast::<u8>(), size)
            }
            const _: t::Fmi2SerializeFmuState = fmi2SerializeFMUstate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: Fmi2Component, b: *const Fmi2Byte, size: usize, s: *mut Fmi2FmuState) -> Fmi2Status {
                f::deserialize_fmu_state::<M>(c, b.cast::<u8>(), size, s)
            }
            const _: t::Fmi2DeSerializeFmuState = fmi2DeSerializeFMUstate;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component, _u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _dk: *const Fmi2Real, _du: *mut Fmi2Real,
            ) -> Fmi2Status {
                f::unsupported::<M>(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false")
            }
            const _: t::Fmi2GetDirectionalDerivative = fmi2GetDirectionalDerivative;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component, _vr: *const Vr, _n: usize, _o: *const Fmi2Integer, _v: *const Fmi2Real,
            ) -> Fmi2Status {
                f::unsupported::<M>(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false")
            }
            const _: t::Fmi2SetRealInputDerivatives = fmi2SetRealInputDerivatives;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component, _vr: *const Vr, _n: usize, _o: *const Fmi2Integer, _v: *mut Fmi2Real,
            ) -> Fmi2Status {
                f::unsupported::<M>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0")
            }
            const _: t::Fmi2GetRealOutputDerivatives = fmi2GetRealOutputDerivatives;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: Fmi2Component, t: Fmi2Real, h: Fmi2Real, no_prior: Fmi2Boolean) -> Fmi2Status {
                f::do_step::<M>(c, t, h, no_prior)
            }
            const _: t::Fmi2DoStep = fmi2DoStep;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                f::cancel_step::<M>(c)
            }
            const _: t::Fmi2CancelStep = fmi2CancelStep;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2Status) -> Fmi2Status {
                f::get_status::<M>(c, k, v)
            }
            const _: t::Fmi2GetStatus = fmi2GetStatus;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2Real) -> Fmi2Status {
                f::get_real_status::<M>(c, k, v)
            }
            const _: t::Fmi2GetRealStatus = fmi2GetRealStatus;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2Integer) -> Fmi2Status {
                f::get_integer_status::<M>(c, k, v)
            }
            const _: t::Fmi2GetIntegerStatus = fmi2GetIntegerStatus;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2Boolean) -> Fmi2Status {
                f::get_boolean_status::<M>(c, k, v)
            }
            const _: t::Fmi2GetBooleanStatus = fmi2GetBooleanStatus;
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2String) -> Fmi2Status {
                f::get_string_status::<M>(c, k, v)
            }
            const _: t::Fmi2GetStringStatus = fmi2GetStringStatus;
        };
    };
}
