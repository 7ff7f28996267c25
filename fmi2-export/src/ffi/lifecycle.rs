//! The entry points of an instance's life: `fmi2Instantiate` and `fmi2FreeInstance`,
//! `fmi2SetDebugLogging`, `fmi2SetupExperiment`, initialisation, `fmi2DoStep`,
//! `fmi2CancelStep`, `fmi2Terminate`, `fmi2Reset`, and the calls this FMU does not provide.

use super::args::{null_arg, slice, text, to_cstring};
use super::handle::{self, with, Handle};
use crate::instance::{Instance, LogSink, Status};
use crate::model::Model;
use fmi2_spec::c::{Fmi2Boolean, Fmi2CallbackFunctions, FMI2_COSIMULATION};
use std::ffi::{c_char, c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

struct SendPtr(*mut c_void);
// SAFETY: the component environment is an opaque token the importer gave us to pass back; we
// never dereference it.
unsafe impl Send for SendPtr {}

/// Log through the importer's callbacks before an instance exists (fmi2Instantiate errors).
unsafe fn log_direct(functions: *const Fmi2CallbackFunctions, name: &str, status: Status, msg: &str) {
    if functions.is_null() {
        return;
    }
    if let Some(logger) = (*functions).logger {
        let name = to_cstring(name);
        let cat = to_cstring("logStatusError");
        let msg = to_cstring(msg);
        logger(
            (*functions).component_environment,
            name.as_ptr(),
            status as c_int,
            cat.as_ptr(),
            c"%s".as_ptr(),
            msg.as_ptr(),
        );
    }
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointer arguments must be NULL or valid C strings / a valid callbacks struct.
pub unsafe fn instantiate<M: Model>(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> *mut c_void {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let fail = |name: &str, msg: &str| {
            log_direct(functions, name, Status::Error, &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut::<c_void>()
        };
        let name = match text(instance_name) {
            Err(why) => return fail("?", &format!("instanceName {why}")),
            Ok("") => return fail("?", "instanceName is empty"),
            Ok(n) => n.to_string(),
        };
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        if fmu_type != FMI2_COSIMULATION {
            return fail(
                &name,
                &format!("{} is a Co-Simulation FMU only (fmuType {fmu_type} requested)", M::MODEL_IDENTIFIER),
            );
        }
        match text(guid) {
            Ok(g) if g == M::GUID => {}
            Ok(g) => return fail(&name, &format!("GUID {g} does not match {} of {}", M::GUID, M::MODEL_IDENTIFIER)),
            Err(why) => return fail(&name, &format!("GUID {why} (the GUID of {} is {})", M::MODEL_IDENTIFIER, M::GUID)),
        }
        let resources = match text(resource_location) {
            Ok(r) => Some(r),
            Err(_) if resource_location.is_null() => None,
            Err(why) => return fail(&name, &format!("fmuResourceLocation {why}")),
        };
        let logger = (*functions).logger;
        let env = SendPtr((*functions).component_environment);
        let c_name = to_cstring(&name);
        let sink = LogSink::Callback(Box::new(move |status: Status, category: &str, message: &str| {
            if let Some(logger) = logger {
                let cat = to_cstring(category);
                let msg = to_cstring(message);
                let env = &env;
                // SAFETY: the logger is the importer's callback, called as FMI 2.0 specifies.
                unsafe {
                    logger(env.0, c_name.as_ptr(), status as c_int, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr());
                }
            }
        }));
        let handle = Box::new(Handle::<M>::new(Instance::with_sink(&name, resources, sink, logging_on != 0)));
        Box::into_raw(handle) as *mut c_void
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` must be NULL or a pointer this library returned from fmi2Instantiate, not yet freed.
pub unsafe fn free_instance<M: Model>(c: *mut c_void) {
    handle::free::<M>(c)
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// As for all entry points: valid pointers or NULL.
pub unsafe fn set_debug_logging<M: Model>(
    c: *mut c_void,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    with::<M>(c, "fmi2SetDebugLogging", |h| {
        let Some(cats) = slice(categories, n) else {
            return null_arg(h, "fmi2SetDebugLogging", "categories");
        };
        let mut names = Vec::with_capacity(cats.len());
        for (k, &p) in cats.iter().enumerate() {
            match text(p) {
                Ok(s) => names.push(s),
                Err(why) => return h.instance.error("fmi2SetDebugLogging", &format!("category {k} {why}")),
            }
        }
        h.instance.set_debug_logging(logging_on != 0, &names)
    })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` as for all entry points.
pub unsafe fn setup_experiment<M: Model>(
    c: *mut c_void,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> c_int {
    with::<M>(c, "fmi2SetupExperiment", |h| {
        h.instance.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    })
}

macro_rules! simple {
    ($(#[$doc:meta])* $name:ident, $fmi:literal, $method:ident) => {
        $(#[$doc])*
        /// # Safety
        /// `c` as for all entry points.
        pub unsafe fn $name<M: Model>(c: *mut c_void) -> c_int {
            with::<M>(c, $fmi, |h| h.instance.$method())
        }
    };
}
simple!(/// `fmi2EnterInitializationMode`.
    enter_initialization_mode, "fmi2EnterInitializationMode", enter_initialization_mode);
simple!(/// `fmi2ExitInitializationMode`.
    exit_initialization_mode, "fmi2ExitInitializationMode", exit_initialization_mode);
simple!(/// `fmi2Terminate`.
    terminate, "fmi2Terminate", terminate);
simple!(/// `fmi2Reset`.
    reset, "fmi2Reset", reset);
simple!(/// `fmi2CancelStep`.
    cancel_step, "fmi2CancelStep", cancel_step);

/// `fmi2DoStep`.
///
/// # Safety
/// `c` as for all entry points.
pub unsafe fn do_step<M: Model>(c: *mut c_void, t: f64, h_step: f64, _no_set_prior: Fmi2Boolean) -> c_int {
    with::<M>(c, "fmi2DoStep", |h| h.instance.do_step(t, h_step))
}

/// `fmi2GetDirectionalDerivative`, `fmi2SetRealInputDerivatives`,
/// `fmi2GetRealOutputDerivatives`: not provided (the modelDescriptions say so).
///
/// # Safety
/// `c` as for all entry points.
pub unsafe fn unsupported<M: Model>(c: *mut c_void, function: &str, why: &str) -> c_int {
    with::<M>(c, function, |h| h.instance.unsupported(function, why))
}
