//! One instance of an imported FMU, driven through its C functions, and
//! [`Fmu::instantiate`], which makes it.

use crate::api::c_text;
use crate::api::Fmi2Api;
use crate::archive::{Api, Fmu};
use crate::fmi3::Fmi3Instance;
use crate::error::{Error, LogLines, Result};
use crate::log::{take_lines, LogBuffer, LogLine, SharedLog};
use crate::slave::{check, Slave};
use fmi2_spec::c::{Fmi2CallbackFunctions, Fmi2CallbackLogger, FMI2_COSIMULATION, FMI2_FALSE, FMI2_TRUE};
use fmi2_spec::Status;
use std::ffi::{c_char, c_int, c_void, CString};
use std::sync::Arc;

/// The logger the importer hands to `fmi2Instantiate`.
///
/// `fmi2CallbackLogger` is C-variadic (`..., fmi2String message, ...)`: the message is a
/// printf format followed by its arguments), and stable Rust cannot define a variadic
/// function. This one is declared with one fixed `*const c_char` argument after the format
/// and transmuted to the variadic type (see [`logger_ptr`]). That is sound where variadic
/// and fixed arguments of pointer class are passed the same way: the x86_64 System V ABI
/// (the 6th integer argument is in `r9` either way; the caller's `al` vector-register count
/// is ignored by a non-variadic callee), the Windows x64 convention (the 5th and 6th
/// arguments are on the stack either way) and AAPCS64 on Linux. Apple's arm64 convention
/// passes variadic arguments on the stack, so there the argument is never read
/// ([`VARIADIC_AS_FIXED`]).
///
/// The project's FMUs always call the logger with the format `"%s"` and the message as that
/// argument (`fmi2-export`'s C layer does). For a format without any `%` the format is the
/// message. For any other format (another FMU's `"%d steps"`, say) the argument's type is
/// unknown, so the format string itself is recorded, unexpanded, and the argument is never
/// read.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: env is the `SharedLog` pointer this module passed as componentEnvironment,
        // alive for as long as the instance (the callbacks are freed after fmi2FreeInstance).
        let log = &*(env as *const std::sync::Mutex<LogBuffer>);
        let fmt = c_text(format);
        let message = if fmt == "%s" && VARIADIC_AS_FIXED {
            c_text(arg)
        } else if !fmt.replace("%%", "").contains('%') {
            // No conversion at all ("%%" is a literal percent sign): the format is the text.
            fmt.replace("%%", "%")
        } else {
            fmt
        };
        if let Ok(mut l) = log.lock() {
            l.push(LogLine { status, category: c_text(category), message, fmi3: false });
        }
    }));
}

/// Whether a variadic pointer argument arrives where [`logger`] reads its fixed sixth
/// argument: not on Apple arm64, where variadic arguments go on the stack.
const VARIADIC_AS_FIXED: bool = !cfg!(all(target_vendor = "apple", target_arch = "aarch64"));

type FixedLogger = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);

/// [`logger`] as the variadic `fmi2CallbackLogger` (see its documentation for why this is
/// sound on the platforms this importer supports).
pub(crate) fn logger_ptr() -> Fmi2CallbackLogger {
    let f: FixedLogger = logger;
    // SAFETY: both are `extern "C"` function pointers of the same size; the calling-convention
    // argument is in the documentation of `logger`.
    Some(unsafe { std::mem::transmute::<FixedLogger, unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...)>(f) })
}

/// One instance of an imported FMU, FMI 2.0 ([`Fmi2Instance`]) or FMI 3.0
/// ([`Fmi3Instance`]), as the master drives it ([`Slave`]).
pub enum FmuInstance {
    V2(Fmi2Instance),
    V3(Fmi3Instance),
}

/// `self` as the instance of its version.
macro_rules! each {
    ($self:ident, $i:ident => $e:expr) => {
        match $self {
            FmuInstance::V2($i) => $e,
            FmuInstance::V3($i) => $e,
        }
    };
}

impl FmuInstance {
    /// A new instance of `fmu`, of its FMI version.
    pub fn new(fmu: Arc<Fmu>, name: &str) -> Result<Self> {
        match *fmu.api() {
            Api::V2(api) => Fmi2Instance::new(fmu, api, name).map(FmuInstance::V2),
            Api::V3(api) => {
                let enumerations = fmu.enumerations().to_vec();
                Fmi3Instance::new(fmu, api, name, enumerations).map(FmuInstance::V3)
            }
        }
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> &Arc<Fmu> {
        each!(self, i => i.fmu())
    }

    /// `fmi2SetDebugLogging` / `fmi3SetDebugLogging` for all categories.
    pub fn set_debug_logging(&mut self, on: bool) -> Result<Status> {
        each!(self, i => i.set_debug_logging(on))
    }

    /// `fmi2GetTypesPlatform` (FMI 2.0 requires "default"); `None` for FMI 3.0, which has no
    /// such function.
    pub fn types_platform(&self) -> Option<String> {
        match self {
            FmuInstance::V2(i) => Some(i.types_platform()),
            FmuInstance::V3(_) => None,
        }
    }
}

impl Slave for FmuInstance {
    fn instance_name(&self) -> &str {
        each!(self, i => i.instance_name())
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status> {
        each!(self, i => i.setup_experiment(start_time, stop_time))
    }
    fn enter_initialization_mode(&mut self) -> Result<Status> {
        each!(self, i => i.enter_initialization_mode())
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        each!(self, i => i.exit_initialization_mode())
    }
    #[inline]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        each!(self, i => i.set_real(vrs, values))
    }
    #[inline]
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        each!(self, i => i.set_integer(vrs, values))
    }
    #[inline]
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        each!(self, i => i.set_boolean(vrs, values))
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        each!(self, i => i.set_string(vrs, values))
    }
    #[inline]
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status> {
        each!(self, i => i.get_real(vrs, out))
    }
    #[inline]
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status> {
        each!(self, i => i.get_integer(vrs, out))
    }
    #[inline]
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status> {
        each!(self, i => i.get_boolean(vrs, out))
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        each!(self, i => i.do_step(t, h))
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> Result<Status> {
        each!(self, i => i.get_string(vrs, out))
    }
    fn terminated(&mut self) -> Result<bool> {
        each!(self, i => i.terminated())
    }
    fn last_successful_time(&mut self) -> Result<f64> {
        each!(self, i => i.last_successful_time())
    }
    fn reset(&mut self) -> Result<Status> {
        each!(self, i => i.reset())
    }
    fn terminate(&mut self) -> Result<Status> {
        each!(self, i => i.terminate())
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        each!(self, i => i.take_log())
    }
}

/// One FMI 2.0 instance (an `fmi2Component`).
pub struct Fmi2Instance {
    fmu: Arc<Fmu>,
    api: Fmi2Api,
    component: *mut c_void,
    name: String,
    log: SharedLog,
    // Kept alive for the instance's lifetime: an FMU may keep the pointer (FMI 2.0 allows it).
    _callbacks: Box<Fmi2CallbackFunctions>,
    /// fmi2Boolean scratch for get/set of Booleans (grows at set-up, not per step).
    bool_buf: Vec<c_int>,
}

// SAFETY: the component is used from one thread at a time (`&mut self` methods); the FMUs
// share no global state between instances.
unsafe impl Send for Fmi2Instance {}

impl Fmu {
    /// A new instance of this FMU ([`FmuInstance::new`]).
    pub fn instantiate(self: &Arc<Self>, instance_name: &str) -> Result<FmuInstance> {
        FmuInstance::new(self.clone(), instance_name)
    }
}

impl Fmi2Instance {
    /// `fmi2Instantiate` (Co-Simulation, not visible, logging of informational messages off:
    /// warnings and errors are still logged).
    pub fn new(fmu: Arc<Fmu>, api: Fmi2Api, name: &str) -> Result<Self> {
        let log: SharedLog = Arc::new(std::sync::Mutex::new(LogBuffer::default()));
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: logger_ptr(),
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: Arc::as_ptr(&log) as *mut c_void,
        });
        let c_name = cstring(name);
        let guid = cstring(&fmu.info().guid);
        let res = cstring(fmu.resource_uri());
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let component = unsafe {
            (api.instantiate)(
                c_name.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        if component.is_null() {
            let lines = take_lines(&log);
            let guid_rejected = lines.0.iter().any(|l| l.to_ascii_lowercase().contains("guid"));
            return Err(if guid_rejected {
                Error::GuidMismatch {
                    fmu: fmu.path().to_path_buf(),
                    instance: name.to_string(),
                    guid: fmu.info().guid.clone(),
                    log: lines,
                }
            } else {
                Error::Instantiate { fmu: fmu.path().to_path_buf(), instance: name.to_string(), log: lines }
            });
        }
        Ok(Fmi2Instance { fmu, api, component, name: name.to_string(), log, _callbacks: callbacks, bool_buf: Vec::new() })
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    #[inline]
    fn status(&self, s: c_int, function: &'static str, time: Option<f64>) -> Result<Status> {
        check(Status::from_c(s), &self.name, function, time, &self.log)
    }

    fn bool_scratch(&mut self, n: usize) -> &mut [c_int] {
        if self.bool_buf.len() < n {
            self.bool_buf.resize(n, 0);
        }
        &mut self.bool_buf[..n]
    }
}

pub(crate) unsafe extern "C" fn calloc_cb(n: usize, size: usize) -> *mut c_void {
    extern "C" {
        fn calloc(n: usize, size: usize) -> *mut c_void;
    }
    calloc(n, size)
}

pub(crate) unsafe extern "C" fn free_cb(p: *mut c_void) {
    extern "C" {
        fn free(p: *mut c_void);
    }
    free(p)
}

fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("NUL bytes were replaced")
}

fn len_check(name: &str, function: &'static str, a: usize, b: usize) -> Result<()> {
    if a != b {
        return Err(Error::FmuCall {
            instance: name.to_string(),
            function,
            status: Status::Error,
            time: None,
            log: LogLines(vec![format!("(importer) {a} value references but {b} values")]),
        });
    }
    Ok(())
}

impl Slave for Fmi2Instance {
    fn instance_name(&self) -> &str {
        &self.name
    }

    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status> {
        // SAFETY (all calls below): `component` is a live instance of this library, slices are
        // valid for the lengths passed.
        let s = unsafe {
            (self.api.setup_experiment)(
                self.component,
                FMI2_FALSE,
                0.0,
                start_time,
                if stop_time.is_some() { FMI2_TRUE } else { FMI2_FALSE },
                stop_time.unwrap_or(0.0),
            )
        };
        self.status(s, "fmi2SetupExperiment", None)
    }
    fn enter_initialization_mode(&mut self) -> Result<Status> {
        let s = unsafe { (self.api.enter_initialization_mode)(self.component) };
        self.status(s, "fmi2EnterInitializationMode", None)
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        let s = unsafe { (self.api.exit_initialization_mode)(self.component) };
        self.status(s, "fmi2ExitInitializationMode", None)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        len_check(&self.name, "fmi2SetReal", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let s = unsafe { (self.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.status(s, "fmi2SetReal", None)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        len_check(&self.name, "fmi2SetInteger", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let s = unsafe { (self.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.status(s, "fmi2SetInteger", None)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        len_check(&self.name, "fmi2SetBoolean", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let buf = self.bool_scratch(values.len());
        for (b, &v) in buf.iter_mut().zip(values) {
            *b = if v { FMI2_TRUE } else { FMI2_FALSE };
        }
        let ptr = buf.as_ptr();
        let s = unsafe { (self.api.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), ptr) };
        self.status(s, "fmi2SetBoolean", None)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        len_check(&self.name, "fmi2SetString", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let owned: Vec<CString> = values.iter().map(|v| cstring(v)).collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let s = unsafe { (self.api.set_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
        self.status(s, "fmi2SetString", None)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status> {
        len_check(&self.name, "fmi2GetReal", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let s = unsafe { (self.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.status(s, "fmi2GetReal", None)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status> {
        len_check(&self.name, "fmi2GetInteger", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let s = unsafe { (self.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.status(s, "fmi2GetInteger", None)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status> {
        len_check(&self.name, "fmi2GetBoolean", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        let component = self.component;
        let f = self.api.get_boolean;
        let buf = self.bool_scratch(out.len());
        let s = unsafe { f(component, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr()) };
        for (o, &b) in out.iter_mut().zip(buf.iter()) {
            *o = b != FMI2_FALSE;
        }
        self.status(s, "fmi2GetBoolean", None)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        let s = unsafe { (self.api.do_step)(self.component, t, h, FMI2_TRUE) };
        if s == 0 {
            return Ok(Status::Ok);
        }
        self.status(s, "fmi2DoStep", Some(t))
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> Result<Status> {
        let mut ptrs = vec![std::ptr::null::<c_char>(); vrs.len()];
        let s = unsafe { (self.api.get_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr()) };
        let st = self.status(s, "fmi2GetString", None)?;
        out.clear();
        out.extend(ptrs.iter().map(|&p| unsafe { c_text(p) }));
        Ok(st)
    }
    fn terminated(&mut self) -> Result<bool> {
        let mut v: c_int = FMI2_FALSE;
        let s = unsafe { (self.api.get_boolean_status)(self.component, fmi2_spec::c::FMI2_TERMINATED, &mut v) };
        self.status(s, "fmi2GetBooleanStatus", None)?;
        Ok(v != FMI2_FALSE)
    }
    fn last_successful_time(&mut self) -> Result<f64> {
        let mut t = f64::NAN;
        let s = unsafe { (self.api.get_real_status)(self.component, fmi2_spec::c::FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        self.status(s, "fmi2GetRealStatus", None)?;
        Ok(t)
    }
    fn reset(&mut self) -> Result<Status> {
        let s = unsafe { (self.api.reset)(self.component) };
        self.status(s, "fmi2Reset", None)
    }
    fn terminate(&mut self) -> Result<Status> {
        let s = unsafe { (self.api.terminate)(self.component) };
        self.status(s, "fmi2Terminate", None)
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        self.log.lock().map(|mut l| l.take()).unwrap_or_default()
    }
}

impl Fmi2Instance {
    /// `fmi2SetDebugLogging` for all categories.
    pub fn set_debug_logging(&mut self, on: bool) -> Result<Status> {
        let s = unsafe {
            (self.api.set_debug_logging)(self.component, if on { FMI2_TRUE } else { FMI2_FALSE }, 0, std::ptr::null())
        };
        self.status(s, "fmi2SetDebugLogging", None)
    }

    /// Whether the FMU's platform string is "default" (as FMI 2.0 requires).
    pub fn types_platform(&self) -> String {
        unsafe { c_text((self.api.get_types_platform)()) }
    }
}

impl Drop for Fmi2Instance {
    fn drop(&mut self) {
        // SAFETY: the component was returned by fmi2Instantiate and is freed exactly once.
        unsafe { (self.api.free_instance)(self.component) };
    }
}
