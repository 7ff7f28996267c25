//! Reading the C arguments of an entry point: strings and arrays, each NULL pointer caught
//! before it is read through (and reported naming the argument).

use super::handle::Handle;
use crate::instance::Status;
use crate::model::Model;
use std::ffi::{c_char, CStr, CString};

/// A C string for the importer: an interior NUL (which C cannot carry) becomes a space.
pub(super) fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// A C string argument as UTF-8 text; `None` for NULL or text that is not UTF-8.
///
/// # Safety
/// `p` must be NULL or a valid NUL-terminated string that outlives `'a`.
pub(super) unsafe fn opt_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

/// A C array argument of `n` elements; `None` for NULL with `n > 0` (NULL is fine when empty).
///
/// # Safety
/// `p` must be NULL or valid for reading `n` elements during `'a`.
pub(super) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

/// A writable C array argument of `n` elements; `None` for NULL with `n > 0`.
///
/// # Safety
/// `p` must be NULL or valid for writing `n` elements during `'a`, and not aliased.
pub(super) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

/// `fmi2Error` for a NULL argument, logged naming it.
pub(super) fn null_arg<M: Model>(h: &mut Handle<M>, function: &str, what: &str) -> Status {
    h.instance.error(function, &format!("{what} is NULL"))
}
