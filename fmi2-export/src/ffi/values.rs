//! `fmi2Get*` and `fmi2Set*` of the four base types: the C arrays checked and handed to the
//! instance as slices (Booleans converted through a small fixed buffer, strings kept alive
//! in the handle until the next `fmi2GetString`).

use super::args::{null_arg, slice, slice_mut, text, to_cstring};
use super::handle::with;
use crate::instance::Status;
use crate::model::Model;
use fmi2_spec::c::Fmi2Boolean;
use std::ffi::{c_char, c_int, c_void};

/// `fmi2GetReal`.
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn get_real<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *mut f64) -> c_int {
    with::<M>(c, "fmi2GetReal", |h| match (slice(vr, nvr), slice_mut(value, nvr)) {
        (Some(vr), Some(out)) => h.instance.get_real(vr, out),
        _ => null_arg(h, "fmi2GetReal", "vr[] or value[]"),
    })
}

/// `fmi2GetInteger`.
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn get_integer<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *mut c_int) -> c_int {
    with::<M>(c, "fmi2GetInteger", |h| match (slice(vr, nvr), slice_mut(value, nvr)) {
        (Some(vr), Some(out)) => h.instance.get_integer(vr, out),
        _ => null_arg(h, "fmi2GetInteger", "vr[] or value[]"),
    })
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn get_boolean<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *mut Fmi2Boolean) -> c_int {
    with::<M>(c, "fmi2GetBoolean", |h| match (slice(vr, nvr), slice_mut(value, nvr)) {
        (Some(vr), Some(out)) => {
            // Small fixed buffer: no allocation for the usual handful of booleans.
            let mut buf = [false; 16];
            let mut status = Status::Ok;
            for (vrs, outs) in vr.chunks(16).zip(out.chunks_mut(16)) {
                let b = &mut buf[..vrs.len()];
                status = h.instance.get_boolean(vrs, b);
                if !status.is_success() {
                    return status;
                }
                for (o, &x) in outs.iter_mut().zip(b.iter()) {
                    *o = x as Fmi2Boolean;
                }
            }
            status
        }
        _ => null_arg(h, "fmi2GetBoolean", "vr[] or value[]"),
    })
}

/// `fmi2GetString`: the pointers stay valid until the next fmi2GetString on this instance.
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn get_string<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *mut *const c_char) -> c_int {
    with::<M>(c, "fmi2GetString", |h| match (slice(vr, nvr), slice_mut(value, nvr)) {
        (Some(vr), Some(out)) => {
            let mut strings = Vec::new();
            let status = h.instance.get_string(vr, &mut strings);
            if status.is_success() {
                h.strings = strings.iter().map(|s| to_cstring(s)).collect();
                for (o, s) in out.iter_mut().zip(&h.strings) {
                    *o = s.as_ptr();
                }
            }
            status
        }
        _ => null_arg(h, "fmi2GetString", "vr[] or value[]"),
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn set_real<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *const f64) -> c_int {
    with::<M>(c, "fmi2SetReal", |h| match (slice(vr, nvr), slice(value, nvr)) {
        (Some(vr), Some(v)) => h.instance.set_real(vr, v),
        _ => null_arg(h, "fmi2SetReal", "vr[] or value[]"),
    })
}

/// `fmi2SetInteger`.
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn set_integer<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *const c_int) -> c_int {
    with::<M>(c, "fmi2SetInteger", |h| match (slice(vr, nvr), slice(value, nvr)) {
        (Some(vr), Some(v)) => h.instance.set_integer(vr, v),
        _ => null_arg(h, "fmi2SetInteger", "vr[] or value[]"),
    })
}

/// `fmi2SetBoolean` (any non-zero value is true).
///
/// # Safety
/// Arrays of `nvr` elements or NULL.
pub unsafe fn set_boolean<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *const Fmi2Boolean) -> c_int {
    with::<M>(c, "fmi2SetBoolean", |h| match (slice(vr, nvr), slice(value, nvr)) {
        (Some(vr), Some(v)) => {
            let mut buf = [false; 16];
            let mut status = Status::Ok;
            for (vrs, vals) in vr.chunks(16).zip(v.chunks(16)) {
                let b = &mut buf[..vrs.len()];
                for (o, &x) in b.iter_mut().zip(vals) {
                    *o = x != 0;
                }
                status = h.instance.set_boolean(vrs, b);
                if !status.is_success() {
                    return status;
                }
            }
            status
        }
        _ => null_arg(h, "fmi2SetBoolean", "vr[] or value[]"),
    })
}

/// `fmi2SetString`.
///
/// # Safety
/// Arrays of `nvr` elements or NULL; each string a valid C string.
pub unsafe fn set_string<M: Model>(c: *mut c_void, vr: *const u32, nvr: usize, value: *const *const c_char) -> c_int {
    with::<M>(c, "fmi2SetString", |h| match (slice(vr, nvr), slice(value, nvr)) {
        (Some(vr), Some(v)) => {
            let mut strs = Vec::with_capacity(v.len());
            for (&p, &r) in v.iter().zip(vr) {
                match text(p) {
                    Ok(s) => strs.push(s),
                    Err(why) => return h.instance.error("fmi2SetString", &format!("the value for value reference {r} {why}")),
                }
            }
            h.instance.set_string(vr, &strs)
        }
        _ => null_arg(h, "fmi2SetString", "vr[] or value[]"),
    })
}
