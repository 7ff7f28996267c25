//! Reading the C arguments of an entry point: strings and arrays, each NULL pointer caught
//! before it is read through (and reported naming the argument).

use super::handle::Handle;
use crate::instance::Status;
use crate::model::Model;
use std::ffi::{c_char, CStr, CString};

/// A C string for the importer: an interior NUL (which C cannot carry) becomes a space.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// A C string argument as UTF-8 text, else why not, to follow the argument's name in a
/// message: `"is NULL"` or `"is not valid UTF-8 text (\"\u{fffd}abc\")"` (the bytes read
/// leniently, at most 40 characters of them).
///
/// # Safety
/// `p` must be NULL or a valid NUL-terminated string that outlives `'a`.
pub unsafe fn text<'a>(p: *const c_char) -> Result<&'a str, String> {
    if p.is_null() {
        return Err("is NULL".into());
    }
    let bytes = CStr::from_ptr(p).to_bytes();
    std::str::from_utf8(bytes).map_err(|_| {
        let lossy = String::from_utf8_lossy(bytes);
        let shown: String = lossy.chars().take(40).collect();
        let more = if lossy.chars().nth(40).is_some() { "..." } else { "" };
        format!("is not valid UTF-8 text ({shown:?}{more})")
    })
}

/// A C array argument of `n` elements; `None` for NULL with `n > 0` (NULL is fine when empty).
///
/// # Safety
/// `p` must be NULL or valid for reading `n` elements during `'a`.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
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
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

/// `fmi2Error` for a NULL argument, logged naming it.
pub fn null_arg<M: Model>(h: &mut Handle<M>, function: &str, what: &str) -> Status {
    h.instance.error(function, &format!("{what} is NULL"))
}
