//! What an `fmi2Component` points to ([`Handle`]), how a pointer is recognised as one of this
//! model's instances, and [`with`], the frame every entry point on an instance runs in.

use crate::instance::{panic_text, Instance, Status};
use crate::model::Model;
use std::ffi::{c_int, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

const MAGIC_INSTANCE: u64 = 0x4645_535f_464d_4932; // "FES_FMI2"

/// FNV-1a of the GUID: mixed into the magic numbers so that the three models' handles are
/// told apart. A `const fn`, evaluated at compile time ([`Handle::MAGIC`]): every FMI call
/// checks the magic number, and hashing the GUID there cost more than the call itself.
pub(super) const fn guid_hash(guid: &str) -> u64 {
    let b = guid.as_bytes();
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut i = 0;
    while i < b.len() {
        h = (h ^ b[i] as u64).wrapping_mul(0x100_0000_01b3);
        i += 1;
    }
    h
}

/// What an `fmi2Component` points to.
#[repr(C)]
pub struct Handle<M: Model> {
    magic: u64,
    pub(super) instance: Instance<M>,
    /// Backing store of the strings `fmi2GetString` hands out.
    pub(super) strings: Vec<CString>,
}

impl<M: Model> Handle<M> {
    /// The magic number of `M`'s instances.
    const MAGIC: u64 = MAGIC_INSTANCE ^ guid_hash(M::GUID);

    /// A new handle, marked as an instance of `M` (what `fmi2Instantiate`, and an FMI 3.0
    /// glue's `fmi3InstantiateCoSimulation`, box and hand out).
    pub fn new(instance: Instance<M>) -> Self {
        Handle { magic: Self::MAGIC, instance, strings: Vec::new() }
    }

    /// The instance behind the handle.
    pub fn instance_mut(&mut self) -> &mut Instance<M> {
        &mut self.instance
    }
}

/// The handle behind `c`, if `c` is an aligned pointer to a live instance of `M`.
///
/// # Safety
/// `c` must be NULL or a pointer this library returned from fmi2Instantiate.
pub(super) unsafe fn handle<'a, M: Model>(c: *mut c_void) -> Option<&'a mut Handle<M>> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Handle<M>>() != 0 {
        return None;
    }
    let h = &mut *(c as *mut Handle<M>);
    if h.magic != Handle::<M>::MAGIC {
        return None;
    }
    Some(h)
}

/// Free the handle behind `c` (`fmi2FreeInstance`): its magic number is cleared first, so a
/// second free of the same pointer is recognised as no instance.
///
/// # Safety
/// `c` must be NULL or a pointer this library returned from fmi2Instantiate, not yet freed.
pub(super) unsafe fn free<M: Model>(c: *mut c_void) {
    if handle::<M>(c).is_some() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            let mut b = Box::from_raw(c as *mut Handle<M>);
            b.magic = 0;
            drop(b);
        }));
    }
}

/// Run `f` on the instance behind `c`: `fmi2Error` for a bad pointer, a panic becomes
/// `fmi2Error` with a log message.
///
/// # Safety
/// `c` must be NULL or a pointer this library returned from fmi2Instantiate.
pub unsafe fn with<M: Model>(c: *mut c_void, function: &str, f: impl FnOnce(&mut Handle<M>) -> Status) -> c_int {
    let Some(h) = handle::<M>(c) else {
        return Status::Error as c_int;
    };
    let hp = h as *mut Handle<M>;
    match catch_unwind(AssertUnwindSafe(|| f(&mut *hp))) {
        Ok(s) => s as c_int,
        Err(p) => {
            let msg = format!("internal error: {}", panic_text(&p));
            let _ = catch_unwind(AssertUnwindSafe(|| (*hp).instance.error(function, &msg)));
            Status::Error as c_int
        }
    }
}
