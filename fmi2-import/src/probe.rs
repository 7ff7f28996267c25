//! Libraries probed before they are trusted: loading a shared library runs its code, so a
//! corrupted one (a flipped bit in a program header) can kill the process that loads it,
//! which no check of the file can rule out. Before [`crate::Fmu::open`] `dlopen`s an FMU's
//! library in this process, a child process (the worker program `fescycle-fmu-worker`, see
//! [`worker_program`]) loads it, resolves the `fmi2*` functions, calls `fmi2GetVersion` and
//! instantiates it once (`fmi2Instantiate` + `fmi2FreeInstance` with the FMU's GUID and
//! resource location), then exits. A child that dies by a signal, hangs (more than
//! [`timeout`], 10 s unless `FESCYCLE_PROBE_TIMEOUT` says otherwise) or exits early is an
//! [`Error::ProbeFailed`] naming the FMU and the signal; this process never loads the library.
//! A library the loader refuses in the child (a wrong format, an unresolvable dependency) is
//! the loader's message here, without loading it here either (a corrupted library that one
//! loader refuses may crash another: where it is mapped differs from process to process). One
//! that loads but lacks an `fmi2*` function is loaded here, where it fails naming the function.
//!
//! The child is a separate program, not `fork()`: the master may be a library in a
//! multithreaded Python process, where forking without `exec` is unsafe, and its own
//! executable (Python) cannot be asked to probe. Results are kept per process for each
//! `.fmu` file (path, size, modification time), so a sweep or batch probes each FMU once.
//! `FESCYCLE_NO_PROBE=1` turns probing off for trusted FMUs.

use crate::api::Fmi2Api;
use crate::error::{Error, Result};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant, SystemTime};

/// The worker program's file name.
pub const WORKER: &str = if cfg!(windows) { "fescycle-fmu-worker.exe" } else { "fescycle-fmu-worker" };
/// Environment variable naming the worker program (else it is looked for next to the
/// current executable, see [`worker_program`]).
pub const WORKER_ENV: &str = "FESCYCLE_FMU_WORKER";
/// Environment variable that turns probing off when set to anything but "" or "0".
pub const NO_PROBE_ENV: &str = "FESCYCLE_NO_PROBE";
/// Environment variable with the probe's time limit in seconds.
pub const TIMEOUT_ENV: &str = "FESCYCLE_PROBE_TIMEOUT";
/// The probe's time limit unless [`TIMEOUT_ENV`] is set.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(10);

/// Exit code of a probe child whose library loaded and instantiated.
pub const PROBE_OK: i32 = 90;
/// Exit code of a probe child whose library the loader refused; the loader's message is on
/// the child's stdout.
pub const PROBE_REFUSED: i32 = 91;
/// Exit code of a probe child whose library loaded without every `fmi2*` function: loaded
/// here, it fails naming the function.
pub const PROBE_NO_SYMBOL: i32 = 92;

const HINT: &str = "set FESCYCLE_NO_PROBE=1 to load FMU libraries without probing them";

/// Whether libraries are probed ([`NO_PROBE_ENV`] unset, empty or "0").
pub fn enabled() -> bool {
    !std::env::var(NO_PROBE_ENV).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// The probe's time limit: [`TIMEOUT_ENV`] in seconds (a positive number), else
/// [`DEFAULT_TIMEOUT`].
pub fn timeout() -> Duration {
    seconds_in(TIMEOUT_ENV).unwrap_or(DEFAULT_TIMEOUT)
}

/// Environment variable with the time limit, in seconds, of each call to an FMU instance run
/// in a worker process (`isolation = "process"`); unset: no limit.
pub const CALL_TIMEOUT_ENV: &str = "FESCYCLE_CALL_TIMEOUT";

/// The limit of each call to an isolated instance: [`CALL_TIMEOUT_ENV`], else none.
pub fn call_timeout() -> Option<Duration> {
    seconds_in(CALL_TIMEOUT_ENV)
}

/// A positive number of seconds (below 1e6) in the environment variable `var`.
fn seconds_in(var: &str) -> Option<Duration> {
    std::env::var(var)
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0 && *s < 1e6)
        .map(Duration::from_secs_f64)
}

/// The worker program: [`WORKER_ENV`] if set (it must exist), else `fescycle-fmu-worker`
/// next to the current executable or one folder up (a test binary in `target/release/deps`
/// finds the one in `target/release`, one in `target/debug/deps` that one too). The Python package sets [`WORKER_ENV`] to the copy it
/// ships. The error says where it looked and what to do.
pub fn worker_program() -> std::result::Result<PathBuf, String> {
    if let Some(p) = std::env::var_os(WORKER_ENV).filter(|p| !p.is_empty()) {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!("{WORKER_ENV} is {}, which is not a file", p.display()))
        };
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the current executable to look for {WORKER} beside it: {e}"))?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    // A test binary of another profile (target/debug/deps) may use the release build's.
    let release = dir.parent().and_then(Path::parent).map(|t| t.join("release").join(WORKER));
    let candidates = [Some(dir.join(WORKER)), dir.parent().map(|d| d.join(WORKER)), release];
    candidates.into_iter().flatten().find(|p| p.is_file()).ok_or_else(|| {
        format!(
            "the worker program {WORKER} is not in {} (build it with `cargo build --release -p fescycle-fmu-worker`, or set {WORKER_ENV} to its path)",
            dir.display()
        )
    })
}

/// Probe `library` (the extracted `rel` of `fmu`) in a child process unless probing is off
/// or this `.fmu` was probed already ([`crate::probe`]).
pub(crate) fn before_load(fmu: &Path, library: &Path, rel: &str, guid: &str, resource_uri: &str, fmi3: bool) -> Result<()> {
    if !enabled() {
        return Ok(());
    }
    static PROBED: OnceLock<Mutex<HashSet<Key>>> = OnceLock::new();
    let key = key_of(fmu, library);
    let probed = PROBED.get_or_init(|| Mutex::new(HashSet::new()));
    if probed.lock().unwrap_or_else(|p| p.into_inner()).contains(&key) {
        return Ok(());
    }
    let program = worker_program()
        .map_err(|m| Error::Worker { fmu: fmu.to_path_buf(), message: format!("cannot probe its library `{rel}`: {m}; or {HINT}") })?;
    let fail = |how: String| Error::ProbeFailed { fmu: fmu.to_path_buf(), library: rel.to_string(), how, hint: HINT };
    let mut child = Command::new(&program)
        .arg(if fmi3 { "probe3" } else { "probe" })
        .arg(library)
        .arg(guid)
        .arg(resource_uri)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .env(NO_PROBE_ENV, "1")
        .spawn()
        .map_err(|e| Error::Worker { fmu: fmu.to_path_buf(), message: format!("cannot start {} to probe its library: {e}", program.display()) })?;
    // The loader's message, if it refuses the library (read apart: a library's own process
    // may keep the pipe open).
    let (tx, report) = std::sync::mpsc::channel();
    if let Some(out) = child.stdout.take() {
        std::thread::spawn(move || {
            let mut text = String::new();
            let _ = std::io::Read::read_to_string(&mut std::io::Read::take(out, 4096), &mut text);
            let _ = tx.send(text);
        });
    }
    let limit = timeout();
    let status = match wait_timeout(&mut child, limit) {
        Some(s) => s,
        None => {
            let _ = child.kill();
            let _ = child.wait();
            return Err(fail(format!("did not finish loading and instantiating within {} s", seconds(limit))));
        }
    };
    match status.code() {
        Some(PROBE_OK) => {
            probed.lock().unwrap_or_else(|p| p.into_inner()).insert(key);
            Ok(())
        }
        Some(PROBE_REFUSED) => {
            let reason = report.recv_timeout(Duration::from_secs(1)).unwrap_or_default();
            let reason = reason.trim();
            Err(Error::LoadLibrary {
                fmu: fmu.to_path_buf(),
                library: rel.to_string(),
                reason: if reason.is_empty() { "the loader refused it (in the probe process)".into() } else { reason.to_string() },
            })
        }
        // Loaded here it fails naming the missing function.
        Some(PROBE_NO_SYMBOL) => Ok(()),
        _ => Err(fail(describe_exit(status))),
    }
}

/// (`.fmu` path, its size and modification time, the library's size): what identifies a
/// probed library within a process.
type Key = (PathBuf, u64, Option<SystemTime>, u64);

fn key_of(fmu: &Path, library: &Path) -> Key {
    let meta = std::fs::metadata(fmu).ok();
    let path = std::fs::canonicalize(fmu).unwrap_or_else(|_| fmu.to_path_buf());
    let lib_len = std::fs::metadata(library).map(|m| m.len()).unwrap_or(0);
    (path, meta.as_ref().map_or(0, |m| m.len()), meta.and_then(|m| m.modified().ok()), lib_len)
}

/// Wait for `child` at most `limit` (polling, from 0.1 ms up to 5 ms between looks).
pub(crate) fn wait_timeout(child: &mut std::process::Child, limit: Duration) -> Option<ExitStatus> {
    let start = Instant::now();
    let mut pause = Duration::from_micros(100);
    loop {
        match child.try_wait() {
            Ok(Some(s)) => return Some(s),
            Ok(None) => {}
            Err(_) => return child.wait().ok(),
        }
        if start.elapsed() >= limit {
            return None;
        }
        std::thread::sleep(pause);
        pause = (pause * 2).min(Duration::from_millis(5));
    }
}

/// How a child process ended: "crashed (SIGSEGV)", "exited with code 3".
pub fn describe_exit(status: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            return format!("crashed ({})", signal_name(sig));
        }
    }
    match status.code() {
        Some(c) => format!("exited with code {c} before finishing"),
        None => "ended abnormally".to_string(),
    }
}

/// `SIGSEGV` for 11 (on Linux), "signal N" for a number without a name here.
pub fn signal_name(sig: i32) -> String {
    #[cfg(unix)]
    {
        let names = [
            (libc::SIGSEGV, "SIGSEGV"),
            (libc::SIGBUS, "SIGBUS"),
            (libc::SIGILL, "SIGILL"),
            (libc::SIGTRAP, "SIGTRAP"),
            (libc::SIGABRT, "SIGABRT"),
            (libc::SIGFPE, "SIGFPE"),
            (libc::SIGKILL, "SIGKILL"),
            (libc::SIGTERM, "SIGTERM"),
            (libc::SIGSYS, "SIGSYS"),
            (libc::SIGPIPE, "SIGPIPE"),
            (libc::SIGINT, "SIGINT"),
            (libc::SIGHUP, "SIGHUP"),
            (libc::SIGXCPU, "SIGXCPU"),
            (libc::SIGXFSZ, "SIGXFSZ"),
        ];
        if let Some((_, n)) = names.iter().find(|(s, _)| *s == sig) {
            return n.to_string();
        }
    }
    format!("signal {sig}")
}

pub(crate) fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s.fract() == 0.0 {
        format!("{s:.0}")
    } else {
        format!("{s}")
    }
}

/// The probe, in the child (`fescycle-fmu-worker probe <library> <guid> <resource-uri>`):
/// load, resolve, `fmi2GetVersion`, `fmi2GetTypesPlatform`, instantiate once and free; the
/// exit code for the master ([`PROBE_OK`], [`PROBE_REFUSED`]).
pub fn child_main(library: &Path, guid: &str, resource_uri: &str) -> i32 {
    child_probe(library, guid, resource_uri, false)
}

/// The probe of an FMI 3.0 library, in the child (`fescycle-fmu-worker probe3 <library>
/// <instantiationToken> <resource-path>`): load, resolve, `fmi3GetVersion`,
/// `fmi3InstantiateCoSimulation` once and free.
pub fn child_main3(library: &Path, token: &str, resource_path: &str) -> i32 {
    child_probe(library, token, resource_path, true)
}

fn child_probe(library: &Path, guid: &str, resource_uri: &str, fmi3: bool) -> i32 {
    use fmi2_spec::c::{Fmi2CallbackFunctions, FMI2_COSIMULATION, FMI2_FALSE};
    use std::ffi::{c_void, CString};
    use std::io::Write;
    // The report goes to the stdout the master reads; the library's own output to stderr.
    let mut report = report_stdout();
    // SAFETY: this process exists to run the library's initialisers; if they crash, only
    // this process dies.
    let lib = match unsafe { libloading::Library::new(library) } {
        Ok(lib) => lib,
        Err(e) => {
            if let Some(r) = report.as_mut() {
                let _ = writeln!(r, "{e}");
                let _ = r.flush();
            }
            return PROBE_REFUSED;
        }
    };
    if fmi3 {
        let code = crate::fmi3::probe_loaded(&lib, library, guid, resource_uri);
        drop(lib);
        return code;
    }
    // SAFETY: an FMI 2.0 binary by the archive's claim; a wrong signature crashes only here.
    let Ok(api) = (unsafe { Fmi2Api::resolve(&lib, library, "") }) else {
        return PROBE_NO_SYMBOL;
    };
    let log: crate::log::SharedLog = Default::default();
    let callbacks = Fmi2CallbackFunctions {
        logger: crate::instance::logger_ptr(),
        allocate_memory: Some(crate::instance::calloc_cb),
        free_memory: Some(crate::instance::free_cb),
        step_finished: None,
        component_environment: std::sync::Arc::as_ptr(&log) as *mut c_void,
    };
    let c = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
    let (name, guid, res) = (c("probe"), c(guid), c(resource_uri));
    // SAFETY: static strings; valid C strings and callbacks that outlive the instance.
    unsafe {
        let _ = crate::api::c_text((api.get_version)());
        let _ = crate::api::c_text((api.get_types_platform)());
        let component = (api.instantiate)(name.as_ptr(), FMI2_COSIMULATION, guid.as_ptr(), res.as_ptr(), &callbacks, FMI2_FALSE, FMI2_FALSE);
        if !component.is_null() {
            (api.free_instance)(component);
        }
    }
    drop(lib);
    PROBE_OK
}

/// This process's stdout as a file, with fd 1 (where a library's `printf` goes) pointed at
/// stderr.
pub(crate) fn report_stdout() -> Option<std::fs::File> {
    #[cfg(unix)]
    {
        use std::os::fd::FromRawFd;
        // SAFETY: plain fd calls on this process's standard descriptors.
        unsafe {
            let fd = libc::dup(1);
            if fd < 0 || libc::dup2(2, 1) < 0 {
                return None;
            }
            Some(std::fs::File::from_raw_fd(fd))
        }
    }
    #[cfg(not(unix))]
    {
        None
    }
}
