//! FMU states across the C ABI: what an `fmi2FMUstate` points to ([`StateHandle`]), and
//! `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate` and the serialisation calls.

use super::args::{null_arg, slice};
use super::handle::{guid_hash, with};
use crate::instance::{Instance, Snapshot, Status};
use crate::model::Model;
use std::ffi::{c_int, c_void};

const MAGIC_STATE: u64 = 0x4645_535f_5354_4154; // "FES_STAT"

/// What an `fmi2FMUstate` points to.
#[repr(C)]
pub struct StateHandle<M: Model> {
    magic: u64,
    snapshot: Snapshot<M>,
}

impl<M: Model> StateHandle<M> {
    /// The magic number of `M`'s states (compile time).
    const MAGIC: u64 = MAGIC_STATE ^ guid_hash(M::GUID);
}

unsafe fn state_handle<'a, M: Model>(s: *mut c_void) -> Option<&'a mut StateHandle<M>> {
    if s.is_null() || (s as usize) % std::mem::align_of::<StateHandle<M>>() != 0 {
        return None;
    }
    let sh = &mut *(s as *mut StateHandle<M>);
    (sh.magic == StateHandle::<M>::MAGIC).then_some(sh)
}

fn new_state<M: Model>(snapshot: Snapshot<M>) -> *mut c_void {
    Box::into_raw(Box::new(StateHandle { magic: StateHandle::<M>::MAGIC, snapshot })) as *mut c_void
}

/// `fmi2GetFMUstate`: a new state, or an update of `*state` when it already holds one.
///
/// # Safety
/// `state` must be NULL or point to NULL or to a state of this library.
pub unsafe fn get_fmu_state<M: Model>(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with::<M>(c, "fmi2GetFMUstate", |h| {
        if state.is_null() {
            return null_arg(h, "fmi2GetFMUstate", "FMUstate");
        }
        if let Some(existing) = state_handle::<M>(*state) {
            return h.instance.update_fmu_state(&mut existing.snapshot);
        }
        match h.instance.get_fmu_state() {
            Ok(s) => {
                *state = new_state(s);
                Status::Ok
            }
            Err(st) => st,
        }
    })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `state` must be a state of this library.
pub unsafe fn set_fmu_state<M: Model>(c: *mut c_void, state: *mut c_void) -> c_int {
    with::<M>(c, "fmi2SetFMUstate", |h| match state_handle::<M>(state) {
        Some(s) => h.instance.set_fmu_state(&s.snapshot),
        None => h.instance.error("fmi2SetFMUstate", "FMUstate is NULL or not a state of this FMU"),
    })
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `state` must be NULL or point to NULL or to a state of this library.
pub unsafe fn free_fmu_state<M: Model>(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    with::<M>(c, "fmi2FreeFMUstate", |h| {
        if state.is_null() || (*state).is_null() {
            return Status::Ok;
        }
        match state_handle::<M>(*state) {
            Some(s) => {
                s.magic = 0;
                drop(Box::from_raw(s as *mut StateHandle<M>));
                *state = std::ptr::null_mut();
                Status::Ok
            }
            None => h.instance.error("fmi2FreeFMUstate", "FMUstate is not a state of this FMU"),
        }
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `state` a state of this library, `size` writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(c: *mut c_void, state: *mut c_void, size: *mut usize) -> c_int {
    with::<M>(c, "fmi2SerializedFMUstateSize", |h| {
        let Some(s) = state_handle::<M>(state) else {
            return h.instance.error("fmi2SerializedFMUstateSize", "FMUstate is NULL or not a state of this FMU");
        };
        if size.is_null() {
            return null_arg(h, "fmi2SerializedFMUstateSize", "size");
        }
        match Instance::serialize_fmu_state(&s.snapshot) {
            Ok(bytes) => {
                *size = bytes.len();
                Status::Ok
            }
            Err(e) => h.instance.error("fmi2SerializedFMUstateSize", &e),
        }
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// `bytes` writable for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(c: *mut c_void, state: *mut c_void, bytes: *mut u8, size: usize) -> c_int {
    with::<M>(c, "fmi2SerializeFMUstate", |h| {
        let Some(s) = state_handle::<M>(state) else {
            return h.instance.error("fmi2SerializeFMUstate", "FMUstate is NULL or not a state of this FMU");
        };
        match Instance::serialize_fmu_state(&s.snapshot) {
            Ok(v) if v.len() <= size && !bytes.is_null() => {
                std::ptr::copy_nonoverlapping(v.as_ptr(), bytes, v.len());
                Status::Ok
            }
            Ok(v) => h.instance.error(
                "fmi2SerializeFMUstate",
                &format!("buffer of {size} bytes cannot hold the {} byte state (or is NULL)", v.len()),
            ),
            Err(e) => h.instance.error("fmi2SerializeFMUstate", &e),
        }
    })
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// `bytes` readable for `size` bytes; `state` writable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    with::<M>(c, "fmi2DeSerializeFMUstate", |h| {
        let (Some(b), false) = (slice(bytes, size), state.is_null()) else {
            return null_arg(h, "fmi2DeSerializeFMUstate", "serializedState or FMUstate");
        };
        // `*FMUstate` is an output (FMI 2.0 section 2.1.8: the function "constructs a copy of
        // the FMU state and returns FMUstate"): it is written, never read, since a master may
        // pass an uninitialised variable.
        match h.instance.deserialize_fmu_state(b) {
            Ok(snapshot) => {
                *state = new_state(snapshot);
                Status::Ok
            }
            Err(s) => s,
        }
    })
}
