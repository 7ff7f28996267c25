//! The FMI 3.0 C ABI over `fmi2-export`'s [`Handle`] and [`Instance`]: one generic function
//! per `fmi3*` symbol that differs from its FMI 2.0 counterpart; [`crate::export_fmu3!`]
//! calls the FMI 2.0 glue's functions directly where the C signatures and the semantics are
//! the same (FMU state, Float64 = Real, Int32 = Integer, strings).
//!
//! Every entry point checks the instance pointer and runs behind `catch_unwind` (the FMI 2.0
//! glue's [`with`]); pointer arguments are checked before they are read or written.

use fmi2_export::ffi::args::{slice, slice_mut, text, to_cstring};
use fmi2_export::ffi::{self as f2, with, Handle};
use fmi2_export::variables::Variable;
use fmi2_export::{Instance, LogSink, Model, Status};
use fmi3_spec::c::{
    Fmi3IntermediateUpdateCallback, Fmi3LogMessageCallback, Fmi3Status, FMI3_ERROR,
};
use std::ffi::{c_char, c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The value reference of `time`, the independent variable FMI 3.0 requires of every model
/// description: one past the largest of the model's own value references.
pub const fn time_vr(vars: &[Variable]) -> u32 {
    let mut max = 0;
    let mut i = 0;
    while i < vars.len() {
        if vars[i].vr > max {
            max = vars[i].vr;
        }
        i += 1;
    }
    max + 1
}

/// Whether the model has an Enumeration variable (exchanged as Int64 in FMI 3.0).
const fn has_enumeration(vars: &[Variable]) -> bool {
    let mut i = 0;
    while i < vars.len() {
        if vars[i].enumeration {
            return true;
        }
        i += 1;
    }
    false
}

fn is_enumeration<M: Model>(vr: u32) -> bool {
    M::VARIABLES.iter().any(|v| v.vr == vr && v.enumeration)
}

/// FMI 2.0 names in the glue's messages as FMI 3.0 names them (longest first, so that a name
/// is not cut by a shorter one it starts with); any other `fmi2` becomes `fmi3`.
const RENAMES: &[(&str, &str)] = &[
    ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
    ("fmi2GetBooleanStatus", "fmi3DoStep"),
    ("fmi2GetRealStatus", "fmi3DoStep"),
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2Instantiate", "fmi3InstantiateCoSimulation"),
    ("fmi2Terminated", "terminateSimulation"),
    ("fmi2GetInteger", "fmi3GetInt32"),
    ("fmi2SetInteger", "fmi3SetInt32"),
    ("fmi2Component", "fmi3Instance"),
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2Pending", "fmi3Discard"),
    ("fmi2OK", "fmi3OK"),
];

/// A message of the shared glue as an FMI 3.0 importer should read it.
pub fn fmi3_text(message: &str) -> String {
    if !message.contains("fmi2") {
        return message.to_string();
    }
    let mut s = message.to_string();
    for (from, to) in RENAMES {
        if s.contains(from) {
            s = s.replace(from, to);
        }
    }
    s.replace("fmi2", "fmi3")
        .replace("Real variable", "Float64 variable")
        .replace("Integer variable", "Int32 variable")
}

struct SendPtr(*mut c_void);
// SAFETY: the instance environment is an opaque token the importer gave us to pass back; we
// never dereference it.
unsafe impl Send for SendPtr {}

/// Log through the importer's callback before an instance exists (instantiation errors).
unsafe fn log_direct(log: Fmi3LogMessageCallback, env: *mut c_void, msg: &str) {
    if let Some(log) = log {
        let cat = to_cstring("logStatusError");
        let msg = to_cstring(msg);
        log(env, FMI3_ERROR, cat.as_ptr(), msg.as_ptr());
    }
}

/// `fmi3InstantiateCoSimulation`. `eventModeUsed` and `earlyReturnAllowed` are accepted and
/// have no effect (the FMU never requests an event and never returns early); required
/// intermediate variables are refused (`providesIntermediateUpdate="false"`).
///
/// # Safety
/// Pointer arguments must be NULL or valid C strings / arrays of the given length.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    _event_mode_used: bool,
    _early_return_allowed: bool,
    _required: *const u32,
    n_required: usize,
    env: *mut c_void,
    log: Fmi3LogMessageCallback,
    _intermediate: Fmi3IntermediateUpdateCallback,
) -> *mut c_void {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let fail = |msg: &str| {
            log_direct(log, env, &format!("fmi3InstantiateCoSimulation: {msg}"));
            std::ptr::null_mut::<c_void>()
        };
        let name = match text(instance_name) {
            Err(why) => return fail(&format!("instanceName {why}")),
            Ok("") => return fail("instanceName is empty"),
            Ok(n) => n.to_string(),
        };
        match text(token) {
            Ok(g) if g == M::GUID => {}
            Ok(g) => {
                let shown: String = g.chars().take(60).collect();
                return fail(&format!(
                    "instantiationToken {shown} does not match {} of {}",
                    M::GUID,
                    M::MODEL_IDENTIFIER
                ));
            }
            Err(why) => {
                return fail(&format!(
                    "instantiationToken {why} (that of {} is {})",
                    M::MODEL_IDENTIFIER,
                    M::GUID
                ))
            }
        }
        if n_required > 0 {
            return fail(&format!(
                "{n_required} required intermediate variables requested; this FMU provides no intermediate update"
            ));
        }
        // FMI 3.0 passes a path ending in a separator, not a URI; the models read a
        // `file://` URI (as FMI 2.0 gives it) or a path, so the path is passed on as it is.
        let resources = match text(resource_path) {
            Ok(r) => Some(r),
            Err(_) if resource_path.is_null() => None,
            Err(why) => return fail(&format!("resourcePath {why}")),
        };
        let env = SendPtr(env);
        let sink = LogSink::Callback(Box::new(
            move |status: Status, category: &str, message: &str| {
                if let Some(log) = log {
                    let cat = to_cstring(category);
                    let msg = to_cstring(&fmi3_text(message));
                    let env = &env;
                    // SAFETY: the importer's callback, called as FMI 3.0 specifies.
                    unsafe { log(env.0, status as c_int, cat.as_ptr(), msg.as_ptr()) };
                }
            },
        ));
        let handle = Box::new(Handle::<M>::new(Instance::with_sink(
            &name, resources, sink, logging_on,
        )));
        Box::into_raw(handle) as *mut c_void
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: NULL, logged.
///
/// # Safety
/// `log` must be NULL or the importer's callback.
pub unsafe fn instantiate_other<M: Model>(
    interface: &str,
    log: Fmi3LogMessageCallback,
    env: *mut c_void,
) -> *mut c_void {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        log_direct(
            log,
            env,
            &format!(
                "fmi3Instantiate{interface}: {} is a Co-Simulation FMU only",
                M::MODEL_IDENTIFIER
            ),
        )
    }));
    std::ptr::null_mut()
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// As for all entry points: valid pointers or NULL.
pub unsafe fn set_debug_logging<M: Model>(
    c: *mut c_void,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Fmi3Status {
    f2::set_debug_logging::<M>(c, on as c_int, n, categories)
}

/// `fmi3EnterInitializationMode`: FMI 2.0's `fmi2SetupExperiment` and
/// `fmi2EnterInitializationMode` in one call.
///
/// # Safety
/// `c` as for all entry points.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> Fmi3Status {
    with::<M>(c, "fmi3EnterInitializationMode", |h| {
        let i = h.instance_mut();
        let s = i.setup_experiment(start_time, stop_time_defined.then_some(stop_time));
        if !s.is_success() {
            return s;
        }
        s.max(i.enter_initialization_mode())
    })
}

/// `fmi3DoStep`: the FMI 2.0 glue's step; `terminateSimulation` carries what FMI 2.0 says
/// with `fmi2Discard` and `fmi2Terminated` (the call then returns `fmi3OK`), the FMU never
/// needs event handling and never returns early, `lastSuccessfulTime` is the end of the step.
///
/// # Safety
/// `c` as for all entry points; the out-pointers NULL or valid.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: *mut c_void,
    t: f64,
    step: f64,
    _no_set_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    with::<M>(c, "fmi3DoStep", |h| {
        let i = h.instance_mut();
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return i.error(
                "fmi3DoStep",
                "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL",
            );
        }
        let mut s = i.do_step(t, step);
        let mut terminate = false;
        if s == Status::Discard {
            // The model asked to end the simulation (the only Discard of the shared glue).
            terminate = i.terminated_status().unwrap_or(false);
            if terminate {
                s = Status::Ok;
            }
        }
        *event_handling_needed = false;
        *terminate_simulation = terminate;
        *early_return = false;
        *last_successful_time = i.time();
        s
    })
}

/// A call this FMU does not provide (Event Mode, Model Exchange, clocks, derivatives, ...):
/// `fmi3Error`, logged naming the function and why.
///
/// # Safety
/// `c` as for all entry points.
pub unsafe fn unsupported<M: Model>(c: *mut c_void, function: &str, why: &str) -> Fmi3Status {
    f2::unsupported::<M>(c, function, why)
}

/// `fmi3Get*`/`fmi3Set*` of a type this FMU has no variable of (Float32, the 8-, 16- and
/// 64-bit integers, Binary, Clock): `fmi3OK` for an empty call, else `fmi3Error` naming the
/// first value reference.
///
/// # Safety
/// `c` as for all entry points; `vr` NULL or valid for `nvr` elements.
pub unsafe fn no_variables<M: Model>(
    c: *mut c_void,
    function: &str,
    ty: &str,
    vr: *const u32,
    nvr: usize,
) -> Fmi3Status {
    with::<M>(c, function, |h| {
        if nvr == 0 {
            return Status::Ok;
        }
        let first = slice(vr, nvr).and_then(|v| v.first().copied());
        let shown = first
            .map(|v| v.to_string())
            .unwrap_or_else(|| "(NULL)".into());
        h.instance_mut().error(
            function,
            &format!(
                "unknown value reference {shown}: {} has no {ty} variables",
                M::MODEL_IDENTIFIER
            ),
        )
    })
}

/// `nValueReferences` = `nValues` (the scalars of an FMU without arrays), else `fmi3Error`.
fn lengths_agree<M: Model>(
    h: &mut Handle<M>,
    function: &str,
    nvr: usize,
    n: usize,
) -> Result<(), Status> {
    if nvr == n {
        Ok(())
    } else {
        Err(h.instance_mut().error(
            function,
            &format!("{nvr} value references but nValues = {n} (this FMU has no arrays)"),
        ))
    }
}

/// `fmi3GetFloat64`: `time` (the independent variable) and the model's Real variables.
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn get_float64<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
    n: usize,
) -> Fmi3Status {
    let time = time_vr(M::VARIABLES);
    let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr.min(n))) else {
        return with::<M>(c, "fmi3GetFloat64", |h| {
            h.instance_mut()
                .error("fmi3GetFloat64", "valueReferences[] or values[] is NULL")
        });
    };
    if nvr != n || vrs.contains(&time) {
        return with::<M>(c, "fmi3GetFloat64", |h| {
            if let Err(s) = lengths_agree(h, "fmi3GetFloat64", nvr, n) {
                return s;
            }
            let mut status = Status::Ok;
            for (k, &r) in vrs.iter().enumerate() {
                if r == time {
                    out[k] = h.instance_mut().time();
                    continue;
                }
                status = status.max(
                    h.instance_mut()
                        .get_real(&vrs[k..k + 1], &mut out[k..k + 1]),
                );
                if !status.is_success() {
                    return status;
                }
            }
            status
        });
    }
    f2::get_real::<M>(c, vr, nvr, value)
}

/// `fmi3SetFloat64`; `time` cannot be set.
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn set_float64<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
    n: usize,
) -> Fmi3Status {
    let time = time_vr(M::VARIABLES);
    if nvr != n || slice(vr, nvr).is_some_and(|v| v.contains(&time)) {
        return with::<M>(c, "fmi3SetFloat64", |h| {
            if let Err(s) = lengths_agree(h, "fmi3SetFloat64", nvr, n) {
                return s;
            }
            h.instance_mut().error(
                "fmi3SetFloat64",
                &format!("cannot set 'time' (vr {time}): it is the independent variable"),
            )
        });
    }
    f2::set_real::<M>(c, vr, nvr, value)
}

/// Refuse Int32 access to an Enumeration (FMI 3.0 exchanges those as Int64), or Int64 access
/// to anything else.
unsafe fn integer_kind<M: Model>(
    c: *mut c_void,
    function: &str,
    vr: *const u32,
    nvr: usize,
    n: usize,
    want_enum: bool,
) -> Option<Fmi3Status> {
    let vrs = slice(vr, nvr)?;
    let wrong = if want_enum || has_enumeration(M::VARIABLES) {
        vrs.iter()
            .copied()
            .find(|&r| is_enumeration::<M>(r) != want_enum)
    } else {
        None
    };
    if nvr == n && wrong.is_none() {
        return None;
    }
    Some(with::<M>(c, function, |h| {
        if let Err(s) = lengths_agree(h, function, nvr, n) {
            return s;
        }
        let r = wrong.unwrap_or_default();
        let why = if want_enum {
            "is not an Enumeration (the only Int64 access this FMU has)"
        } else {
            "is an Enumeration: use fmi3GetInt64/fmi3SetInt64"
        };
        h.instance_mut()
            .error(function, &format!("value reference {r} {why}"))
    }))
}

/// `fmi3GetInt32`.
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn get_int32<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut i32,
    n: usize,
) -> Fmi3Status {
    if let Some(s) = integer_kind::<M>(c, "fmi3GetInt32", vr, nvr, n, false) {
        return s;
    }
    f2::get_integer::<M>(c, vr, nvr, value)
}

/// `fmi3SetInt32`.
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn set_int32<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const i32,
    n: usize,
) -> Fmi3Status {
    if let Some(s) = integer_kind::<M>(c, "fmi3SetInt32", vr, nvr, n, false) {
        return s;
    }
    f2::set_integer::<M>(c, vr, nvr, value)
}

/// `fmi3GetInt64`: the Enumeration variables.
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn get_int64<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut i64,
    n: usize,
) -> Fmi3Status {
    if nvr == 0 && n == 0 {
        return with::<M>(c, "fmi3GetInt64", |_| Status::Ok);
    }
    if let Some(s) = integer_kind::<M>(c, "fmi3GetInt64", vr, nvr, n, true) {
        return s;
    }
    with::<M>(c, "fmi3GetInt64", |h| {
        match (slice(vr, nvr), slice_mut(value, nvr)) {
            (Some(vrs), Some(out)) => {
                for (r, o) in vrs.iter().zip(out.iter_mut()) {
                    let mut k = [0i32];
                    let s = h
                        .instance_mut()
                        .get_integer(std::slice::from_ref(r), &mut k);
                    if !s.is_success() {
                        return s;
                    }
                    *o = k[0] as i64;
                }
                Status::Ok
            }
            _ => h
                .instance_mut()
                .error("fmi3GetInt64", "valueReferences[] or values[] is NULL"),
        }
    })
}

/// `fmi3SetInt64`: the Enumeration variables (a value outside Int32 is not one of their items).
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn set_int64<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const i64,
    n: usize,
) -> Fmi3Status {
    if nvr == 0 && n == 0 {
        return with::<M>(c, "fmi3SetInt64", |_| Status::Ok);
    }
    if let Some(s) = integer_kind::<M>(c, "fmi3SetInt64", vr, nvr, n, true) {
        return s;
    }
    with::<M>(c, "fmi3SetInt64", |h| {
        match (slice(vr, nvr), slice(value, nvr)) {
            (Some(vrs), Some(vals)) => {
                for (r, &x) in vrs.iter().zip(vals) {
                    let Ok(k) = i32::try_from(x) else {
                        return h.instance_mut().error(
                            "fmi3SetInt64",
                            &format!("value {x} for value reference {r} is not one of its items"),
                        );
                    };
                    let s = h.instance_mut().set_integer(std::slice::from_ref(r), &[k]);
                    if !s.is_success() {
                        return s;
                    }
                }
                Status::Ok
            }
            _ => h
                .instance_mut()
                .error("fmi3SetInt64", "valueReferences[] or values[] is NULL"),
        }
    })
}

/// `fmi3GetBoolean` (C `bool`, written as 0 or 1).
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn get_boolean<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut bool,
    n: usize,
) -> Fmi3Status {
    with::<M>(c, "fmi3GetBoolean", |h| {
        if let Err(s) = lengths_agree(h, "fmi3GetBoolean", nvr, n) {
            return s;
        }
        match (slice(vr, nvr), slice_mut(value as *mut u8, nvr)) {
            (Some(vrs), Some(out)) => {
                let mut buf = [false; 16];
                let mut status = Status::Ok;
                for (vrs, outs) in vrs.chunks(16).zip(out.chunks_mut(16)) {
                    let b = &mut buf[..vrs.len()];
                    status = h.instance_mut().get_boolean(vrs, b);
                    if !status.is_success() {
                        return status;
                    }
                    for (o, &x) in outs.iter_mut().zip(b.iter()) {
                        *o = x as u8;
                    }
                }
                status
            }
            _ => h
                .instance_mut()
                .error("fmi3GetBoolean", "valueReferences[] or values[] is NULL"),
        }
    })
}

/// `fmi3SetBoolean` (any non-zero byte is true: the bytes are read as bytes, not trusted to
/// be a valid Rust `bool`).
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn set_boolean<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const bool,
    n: usize,
) -> Fmi3Status {
    with::<M>(c, "fmi3SetBoolean", |h| {
        if let Err(s) = lengths_agree(h, "fmi3SetBoolean", nvr, n) {
            return s;
        }
        match (slice(vr, nvr), slice(value as *const u8, nvr)) {
            (Some(vrs), Some(vals)) => {
                let mut buf = [false; 16];
                let mut status = Status::Ok;
                for (vrs, vals) in vrs.chunks(16).zip(vals.chunks(16)) {
                    let b = &mut buf[..vrs.len()];
                    for (o, &x) in b.iter_mut().zip(vals) {
                        *o = x != 0;
                    }
                    status = h.instance_mut().set_boolean(vrs, b);
                    if !status.is_success() {
                        return status;
                    }
                }
                status
            }
            _ => h
                .instance_mut()
                .error("fmi3SetBoolean", "valueReferences[] or values[] is NULL"),
        }
    })
}

/// `fmi3GetString` (the pointers stay valid until the next `fmi3GetString`).
///
/// # Safety
/// Arrays of the lengths given, or NULL.
pub unsafe fn get_string<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut *const c_char,
    n: usize,
) -> Fmi3Status {
    if nvr != n {
        return with::<M>(c, "fmi3GetString", |h| {
            lengths_agree(h, "fmi3GetString", nvr, n)
                .err()
                .unwrap_or(Status::Error)
        });
    }
    f2::get_string::<M>(c, vr, nvr, value)
}

/// `fmi3SetString`.
///
/// # Safety
/// Arrays of the lengths given, or NULL; each string a valid C string.
pub unsafe fn set_string<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const *const c_char,
    n: usize,
) -> Fmi3Status {
    if nvr != n {
        return with::<M>(c, "fmi3SetString", |h| {
            lengths_agree(h, "fmi3SetString", nvr, n)
                .err()
                .unwrap_or(Status::Error)
        });
    }
    f2::set_string::<M>(c, vr, nvr, value)
}

/// The status of a call that only checks the instance (`fmi3OK` for a live one).
///
/// # Safety
/// `c` as for all entry points.
pub unsafe fn ok<M: Model>(c: *mut c_void, function: &str) -> Fmi3Status {
    with::<M>(c, function, |_| Status::Ok)
}
