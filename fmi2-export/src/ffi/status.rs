//! The status family (`fmi2GetStatus`, `fmi2GetRealStatus`, ...): `fmi2DoStep` is
//! synchronous, so only `fmi2LastSuccessfulTime` and `fmi2Terminated` have answers.

use super::args::null_arg;
use super::handle::with;
use crate::instance::Status;
use crate::model::Model;
use fmi2_spec::c::{Fmi2Boolean, FMI2_DO_STEP_STATUS, FMI2_LAST_SUCCESSFUL_TIME, FMI2_PENDING_STATUS, FMI2_TERMINATED};
use std::ffi::{c_char, c_int, c_void};

/// `fmi2GetStatus`: `fmi2Discard` (no asynchronous step is ever pending).
///
/// # Safety
/// `value` writable.
pub unsafe fn get_status<M: Model>(c: *mut c_void, kind: c_int, value: *mut c_int) -> c_int {
    with::<M>(c, "fmi2GetStatus", |h| {
        if value.is_null() {
            return null_arg(h, "fmi2GetStatus", "value");
        }
        match kind {
            FMI2_DO_STEP_STATUS => h.instance.status_unavailable("fmi2GetStatus", "fmi2DoStepStatus"),
            k => h.instance.status_unavailable("fmi2GetStatus", &format!("status kind {k}")),
        }
    })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the end of the last step.
///
/// # Safety
/// `value` writable.
pub unsafe fn get_real_status<M: Model>(c: *mut c_void, kind: c_int, value: *mut f64) -> c_int {
    with::<M>(c, "fmi2GetRealStatus", |h| {
        if value.is_null() {
            return null_arg(h, "fmi2GetRealStatus", "value");
        }
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return h.instance.status_unavailable("fmi2GetRealStatus", &format!("status kind {kind}"));
        }
        match h.instance.last_successful_time() {
            Ok(t) => {
                *value = t;
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetIntegerStatus`: no integer status kinds exist; `fmi2Discard`.
///
/// # Safety
/// `value` writable.
pub unsafe fn get_integer_status<M: Model>(c: *mut c_void, kind: c_int, value: *mut c_int) -> c_int {
    with::<M>(c, "fmi2GetIntegerStatus", |h| {
        if value.is_null() {
            return null_arg(h, "fmi2GetIntegerStatus", "value");
        }
        h.instance.status_unavailable("fmi2GetIntegerStatus", &format!("status kind {kind}"))
    })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false.
///
/// # Safety
/// `value` writable.
pub unsafe fn get_boolean_status<M: Model>(c: *mut c_void, kind: c_int, value: *mut Fmi2Boolean) -> c_int {
    with::<M>(c, "fmi2GetBooleanStatus", |h| {
        if value.is_null() {
            return null_arg(h, "fmi2GetBooleanStatus", "value");
        }
        if kind != FMI2_TERMINATED {
            return h.instance.status_unavailable("fmi2GetBooleanStatus", &format!("status kind {kind}"));
        }
        match h.instance.terminated_status() {
            Ok(b) => {
                *value = b as Fmi2Boolean;
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` is never available; `fmi2Discard`.
///
/// # Safety
/// `value` writable.
pub unsafe fn get_string_status<M: Model>(c: *mut c_void, kind: c_int, value: *mut *const c_char) -> c_int {
    with::<M>(c, "fmi2GetStringStatus", |h| {
        if value.is_null() {
            return null_arg(h, "fmi2GetStringStatus", "value");
        }
        let what = if kind == FMI2_PENDING_STATUS { "fmi2PendingStatus".to_string() } else { format!("status kind {kind}") };
        h.instance.status_unavailable("fmi2GetStringStatus", &what)
    })
}
