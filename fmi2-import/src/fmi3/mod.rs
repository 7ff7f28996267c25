//! The FMI 3.0 Co-Simulation path of the importer: [`md`] reads the modelDescription into
//! the same [`crate::ModelInfo`] as FMI 2.0's, [`Fmi3Api`] resolves the `fmi3*` functions the
//! master calls, and [`Fmi3Instance`] drives one `fmi3Instance` behind the same [`Slave`]
//! trait, so the master runs FMI 2.0 and FMI 3.0 FMUs alike.
//!
//! The instance is created with `eventModeUsed = false` and `earlyReturnAllowed = false`, so
//! an FMU never expects Event Mode or returns early; `fmi3DoStep`'s `terminateSimulation`
//! is reported as FMI 2.0 reports a termination request (a `Discard` of `fmi3DoStep`, then
//! [`Slave::terminated`] true and [`Slave::last_successful_time`] the FMU's
//! `lastSuccessfulTime`); Enumerations are exchanged through `fmi3GetInt64`/`fmi3SetInt64`.

pub mod md;

use crate::api::c_text;
use crate::archive::Fmu;
use crate::error::{Error, LogLines, Result};
use crate::log::{take_lines, LogBuffer, LogLine, SharedLog};
use crate::slave::{check, Slave};
use fmi2_spec::Status;
use fmi3_spec::functions as t;
use libloading::Library;
use std::ffi::{c_char, c_int, c_void, CString};
use std::path::Path;
use std::sync::Arc;

/// The FMI 3.0 Co-Simulation functions the master uses, each of the type the standard's
/// `fmi3FunctionTypes.h` gives it ([`fmi3_spec::functions`]).
#[derive(Clone, Copy)]
pub struct Fmi3Api {
    pub get_version: t::Fmi3GetVersion,
    pub instantiate_co_simulation: t::Fmi3InstantiateCoSimulation,
    pub free_instance: t::Fmi3FreeInstance,
    pub set_debug_logging: t::Fmi3SetDebugLogging,
    pub enter_initialization_mode: t::Fmi3EnterInitializationMode,
    pub exit_initialization_mode: t::Fmi3ExitInitializationMode,
    pub terminate: t::Fmi3Terminate,
    pub reset: t::Fmi3Reset,
    pub get_float64: t::Fmi3Get<f64>,
    pub get_int32: t::Fmi3Get<i32>,
    pub get_int64: t::Fmi3Get<i64>,
    pub get_boolean: t::Fmi3Get<bool>,
    pub get_string: t::Fmi3Get<*const c_char>,
    pub set_float64: t::Fmi3Set<f64>,
    pub set_int32: t::Fmi3Set<i32>,
    pub set_int64: t::Fmi3Set<i64>,
    pub set_boolean: t::Fmi3Set<bool>,
    pub set_string: t::Fmi3Set<*const c_char>,
    pub do_step: t::Fmi3DoStep,
}

impl Fmi3Api {
    /// Resolve every function; the first missing one is an [`Error::MissingSymbol`].
    ///
    /// # Safety
    /// The library must be an FMI 3.0 FMU binary: the symbols are assumed to have the C
    /// signatures of the FMI 3.0 standard.
    pub unsafe fn resolve(lib: &Library, fmu: &Path, library: &str) -> Result<Self> {
        macro_rules! sym {
            ($name:literal) => {
                crate::api::symbol(lib, fmu, library, $name)?
            };
        }
        Ok(Fmi3Api {
            get_version: sym!("fmi3GetVersion"),
            instantiate_co_simulation: sym!("fmi3InstantiateCoSimulation"),
            free_instance: sym!("fmi3FreeInstance"),
            set_debug_logging: sym!("fmi3SetDebugLogging"),
            enter_initialization_mode: sym!("fmi3EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi3ExitInitializationMode"),
            terminate: sym!("fmi3Terminate"),
            reset: sym!("fmi3Reset"),
            get_float64: sym!("fmi3GetFloat64"),
            get_int32: sym!("fmi3GetInt32"),
            get_int64: sym!("fmi3GetInt64"),
            get_boolean: sym!("fmi3GetBoolean"),
            get_string: sym!("fmi3GetString"),
            set_float64: sym!("fmi3SetFloat64"),
            set_int32: sym!("fmi3SetInt32"),
            set_int64: sym!("fmi3SetInt64"),
            set_boolean: sym!("fmi3SetBoolean"),
            set_string: sym!("fmi3SetString"),
            do_step: sym!("fmi3DoStep"),
        })
    }
}

/// The `fmi3LogMessageCallback` the importer hands to `fmi3InstantiateCoSimulation` (not
/// variadic, unlike FMI 2.0's): the message goes into the instance's bounded log.
pub(crate) unsafe extern "C" fn log_message(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    if env.is_null() {
        return;
    }
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: env is the `SharedLog` pointer this module passed as instanceEnvironment,
        // alive for as long as the instance.
        let log = &*(env as *const std::sync::Mutex<LogBuffer>);
        if let Ok(mut l) = log.lock() {
            l.push(LogLine { status, category: c_text(category), message: c_text(message), fmi3: true });
        }
    }));
}

fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// `fmi3InstantiateCoSimulation` with this importer's choices (not visible, logging of
/// informational messages off, no Event Mode, no early return, no intermediate update).
///
/// # Safety
/// `api` must belong to a loaded library; `log` must outlive the instance.
pub(crate) unsafe fn instantiate(api: &Fmi3Api, name: &str, token: &str, resources: &str, log: &SharedLog) -> *mut c_void {
    let (name, token, res) = (cstring(name), cstring(token), cstring(resources));
    (api.instantiate_co_simulation)(
        name.as_ptr(),
        token.as_ptr(),
        res.as_ptr(),
        false,
        false,
        false,
        false,
        std::ptr::null(),
        0,
        Arc::as_ptr(log) as *mut c_void,
        Some(log_message),
        None,
    )
}

/// One FMI 3.0 instance (an `fmi3Instance`).
pub struct Fmi3Instance {
    fmu: Arc<Fmu>,
    api: Fmi3Api,
    instance: *mut c_void,
    name: String,
    log: SharedLog,
    /// The experiment `setup_experiment` recorded, passed at `fmi3EnterInitializationMode`.
    start_time: f64,
    stop_time: Option<f64>,
    /// Value references of Enumeration variables (sorted), exchanged through Int64.
    enumerations: Vec<u32>,
    /// What the last `fmi3DoStep` said: `terminateSimulation` and `lastSuccessfulTime`.
    terminated: bool,
    last_time: f64,
    bool_buf: Vec<u8>,
}

// SAFETY: as for the FMI 2.0 instance: one thread at a time (`&mut self`), no shared state.
unsafe impl Send for Fmi3Instance {}

impl Fmi3Instance {
    pub(crate) fn new(fmu: Arc<Fmu>, api: Fmi3Api, name: &str, mut enumerations: Vec<u32>) -> Result<Self> {
        let log: SharedLog = Arc::new(std::sync::Mutex::new(LogBuffer::default()));
        // SAFETY: valid C strings; the log outlives the instance (it is freed in Drop first).
        let instance = unsafe { instantiate(&api, name, &fmu.info().guid, fmu.resource_uri(), &log) };
        if instance.is_null() {
            let lines = take_lines(&log);
            let token_rejected = lines.0.iter().any(|l| l.contains("instantiationToken"));
            return Err(if token_rejected {
                Error::GuidMismatch { fmu: fmu.path().to_path_buf(), instance: name.to_string(), guid: fmu.info().guid.clone(), log: lines }
            } else {
                Error::Instantiate { fmu: fmu.path().to_path_buf(), instance: name.to_string(), log: lines }
            });
        }
        enumerations.sort_unstable();
        Ok(Fmi3Instance {
            fmu,
            api,
            instance,
            name: name.to_string(),
            log,
            start_time: 0.0,
            stop_time: None,
            enumerations,
            terminated: false,
            last_time: f64::NAN,
            bool_buf: Vec::new(),
        })
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    #[inline]
    fn status(&self, s: c_int, function: &'static str, time: Option<f64>) -> Result<Status> {
        check(Status::from_c(s), &self.name, function, time, &self.log)
    }

    fn len_check(&self, function: &'static str, a: usize, b: usize) -> Result<()> {
        if a != b {
            return Err(Error::FmuCall {
                instance: self.name.clone(),
                function,
                status: Status::Error,
                time: None,
                log: LogLines(vec![format!("(importer) {a} value references but {b} values")]),
            });
        }
        Ok(())
    }

    fn is_enumeration(&self, vr: u32) -> bool {
        self.enumerations.binary_search(&vr).is_ok()
    }

    /// `fmi3SetDebugLogging` for all categories.
    pub fn set_debug_logging(&mut self, on: bool) -> Result<Status> {
        let s = unsafe { (self.api.set_debug_logging)(self.instance, on, 0, std::ptr::null()) };
        self.status(s, "fmi3SetDebugLogging", None)
    }
}

impl Slave for Fmi3Instance {
    fn instance_name(&self) -> &str {
        &self.name
    }
    /// FMI 3.0 has no `fmi2SetupExperiment`: the experiment is kept for
    /// `fmi3EnterInitializationMode`.
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status> {
        self.start_time = start_time;
        self.stop_time = stop_time;
        Ok(Status::Ok)
    }
    fn enter_initialization_mode(&mut self) -> Result<Status> {
        // SAFETY (all calls below): `instance` is a live instance of this library, slices are
        // valid for the lengths passed.
        let s = unsafe {
            (self.api.enter_initialization_mode)(self.instance, false, 0.0, self.start_time, self.stop_time.is_some(), self.stop_time.unwrap_or(0.0))
        };
        self.status(s, "fmi3EnterInitializationMode", None)
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        let s = unsafe { (self.api.exit_initialization_mode)(self.instance) };
        self.status(s, "fmi3ExitInitializationMode", None)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        self.len_check("fmi3SetFloat64", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let s = unsafe { (self.api.set_float64)(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
        self.status(s, "fmi3SetFloat64", None)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        self.len_check("fmi3SetInt32", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        if self.enumerations.is_empty() || !vrs.iter().any(|&r| self.is_enumeration(r)) {
            let s = unsafe { (self.api.set_int32)(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
            return self.status(s, "fmi3SetInt32", None);
        }
        let mut status = Status::Ok;
        for (&r, &x) in vrs.iter().zip(values) {
            status = status.max(if self.is_enumeration(r) {
                let s = unsafe { (self.api.set_int64)(self.instance, &r, 1, &(x as i64), 1) };
                self.status(s, "fmi3SetInt64", None)?
            } else {
                let s = unsafe { (self.api.set_int32)(self.instance, &r, 1, &x, 1) };
                self.status(s, "fmi3SetInt32", None)?
            });
        }
        Ok(status)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        self.len_check("fmi3SetBoolean", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // Rust's bool is C's: the slice is passed as it is.
        let s = unsafe { (self.api.set_boolean)(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
        self.status(s, "fmi3SetBoolean", None)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        self.len_check("fmi3SetString", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let owned: Vec<CString> = values.iter().map(|v| cstring(v)).collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let s = unsafe { (self.api.set_string)(self.instance, vrs.as_ptr(), vrs.len(), ptrs.as_ptr(), ptrs.len()) };
        self.status(s, "fmi3SetString", None)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status> {
        self.len_check("fmi3GetFloat64", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let s = unsafe { (self.api.get_float64)(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        self.status(s, "fmi3GetFloat64", None)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status> {
        self.len_check("fmi3GetInt32", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        if self.enumerations.is_empty() || !vrs.iter().any(|&r| self.is_enumeration(r)) {
            let s = unsafe { (self.api.get_int32)(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
            return self.status(s, "fmi3GetInt32", None);
        }
        let mut status = Status::Ok;
        for (&r, o) in vrs.iter().zip(out.iter_mut()) {
            if self.is_enumeration(r) {
                let mut x = 0i64;
                let s = unsafe { (self.api.get_int64)(self.instance, &r, 1, &mut x, 1) };
                status = status.max(self.status(s, "fmi3GetInt64", None)?);
                *o = i32::try_from(x).map_err(|_| Error::FmuCall {
                    instance: self.name.clone(),
                    function: "fmi3GetInt64",
                    status: Status::Error,
                    time: None,
                    log: LogLines(vec![format!("(importer) Enumeration value reference {r} returned {x}, outside Int32")]),
                })?;
            } else {
                let s = unsafe { (self.api.get_int32)(self.instance, &r, 1, o, 1) };
                status = status.max(self.status(s, "fmi3GetInt32", None)?);
            }
        }
        Ok(status)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status> {
        self.len_check("fmi3GetBoolean", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // Read as bytes: a byte other than 0 or 1 from the FMU must not become a Rust bool.
        if self.bool_buf.len() < out.len() {
            self.bool_buf.resize(out.len(), 0);
        }
        let buf = self.bool_buf.as_mut_ptr();
        let s = unsafe { (self.api.get_boolean)(self.instance, vrs.as_ptr(), vrs.len(), buf as *mut bool, out.len()) };
        for (o, &b) in out.iter_mut().zip(self.bool_buf.iter()) {
            *o = b != 0;
        }
        self.status(s, "fmi3GetBoolean", None)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        // The C `bool` out-arguments are read as bytes: one the FMU writes as neither 0 nor 1
        // must not become a Rust `bool`.
        let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, f64::NAN);
        let b = |x: &mut u8| (x as *mut u8).cast::<bool>();
        let s = unsafe { (self.api.do_step)(self.instance, t, h, true, b(&mut event), b(&mut terminate), b(&mut early), &mut last) };
        let (terminate, early) = (terminate != 0, early != 0);
        self.last_time = last;
        if s == 0 && !terminate && !early {
            return Ok(Status::Ok);
        }
        if Status::from_c(s).is_success() && terminate {
            // FMI 2.0's way of saying it: the step is done, the FMU asks to stop.
            self.terminated = true;
            return Err(Error::FmuCall {
                instance: self.name.clone(),
                function: "fmi3DoStep",
                status: Status::Discard,
                time: Some(t),
                log: take_lines(&self.log),
            });
        }
        if Status::from_c(s).is_success() && early {
            return Err(Error::FmuCall {
                instance: self.name.clone(),
                function: "fmi3DoStep",
                status: Status::Error,
                time: Some(t),
                log: LogLines(vec![format!("(importer) the FMU returned early at t = {last} though earlyReturnAllowed was false")]),
            });
        }
        self.status(s, "fmi3DoStep", Some(t))
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> Result<Status> {
        let mut ptrs = vec![std::ptr::null::<c_char>(); vrs.len()];
        let s = unsafe { (self.api.get_string)(self.instance, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr(), ptrs.len()) };
        let st = self.status(s, "fmi3GetString", None)?;
        out.clear();
        out.extend(ptrs.iter().map(|&p| unsafe { c_text(p) }));
        Ok(st)
    }
    fn terminated(&mut self) -> Result<bool> {
        Ok(self.terminated)
    }
    fn last_successful_time(&mut self) -> Result<f64> {
        Ok(self.last_time)
    }
    fn reset(&mut self) -> Result<Status> {
        self.terminated = false;
        self.last_time = f64::NAN;
        let s = unsafe { (self.api.reset)(self.instance) };
        self.status(s, "fmi3Reset", None)
    }
    fn terminate(&mut self) -> Result<Status> {
        let s = unsafe { (self.api.terminate)(self.instance) };
        self.status(s, "fmi3Terminate", None)
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        self.log.lock().map(|mut l| l.take()).unwrap_or_default()
    }
}

impl Drop for Fmi3Instance {
    fn drop(&mut self) {
        // SAFETY: the instance was returned by fmi3InstantiateCoSimulation, freed exactly once.
        unsafe { (self.api.free_instance)(self.instance) };
    }
}

/// The probe of an FMI 3.0 library in the child process (see [`crate::probe`]): resolve,
/// `fmi3GetVersion`, instantiate once and free.
pub(crate) fn probe_loaded(lib: &Library, library: &Path, token: &str, resources: &str) -> i32 {
    // SAFETY: an FMI 3.0 binary by the archive's claim; a wrong signature crashes only here.
    let Ok(api) = (unsafe { Fmi3Api::resolve(lib, library, "") }) else {
        return crate::probe::PROBE_NO_SYMBOL;
    };
    let log: SharedLog = Default::default();
    // SAFETY: static strings; valid C strings and a log that outlives the instance.
    unsafe {
        let _ = c_text((api.get_version)());
        let instance = instantiate(&api, "probe", token, resources, &log);
        if !instance.is_null() {
            (api.free_instance)(instance);
        }
    }
    crate::probe::PROBE_OK
}
