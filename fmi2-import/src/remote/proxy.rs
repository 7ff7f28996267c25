//! The master's side: a [`Slave`] whose every call is one request to the worker process and
//! one response.

use super::{read_frame, static_function, write_frame_unflushed, Request, Response, WireError};
use crate::error::{Error, LogLines, Result};
use crate::log::LogLine;
use crate::probe::{call_timeout, describe_exit, wait_timeout, worker_program, CALL_TIMEOUT_ENV, NO_PROBE_ENV};
use crate::{Slave, Status};
use std::collections::VecDeque;
use std::io::{BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Duration;

/// One FMU instance running in its own worker process (`fescycle-fmu-worker serve`).
pub struct RemoteInstance {
    fmu: PathBuf,
    name: String,
    child: Child,
    to: Option<BufWriter<ChildStdin>>,
    from: BufReader<ChildStdout>,
    /// The functions of the set calls sent and not answered yet, oldest first.
    pending: VecDeque<&'static str>,
    /// The worst status of the answered set calls, merged into the next call's.
    carried: Status,
    /// The Real, Integer and Boolean reads that followed the last step (being recorded) and
    /// the previous one (sent with the next step).
    recording: Reads,
    recording_on: bool,
    plan: Reads,
    /// The values read with the last step, until another call than those reads.
    prefetched: Option<(Vec<f64>, Vec<i32>, Vec<bool>)>,
    wbuf: Vec<u8>,
    rbuf: Vec<u8>,
    /// How the worker ended, once it has died (every later call fails the same way).
    dead: Option<String>,
    /// The worker's temporary folder (its extracted FMU): removed here, even after a crash.
    dir: Option<tempfile::TempDir>,
    /// How long a call may wait for its answer ([`CALL_TIMEOUT_ENV`]); `None`: as long as it
    /// takes.
    timeout: Option<Duration>,
}

impl RemoteInstance {
    /// Start a worker that opens `fmu` and instantiates `instance` in it; the errors of
    /// opening or instantiating are the worker's, naming the FMU.
    pub fn spawn(fmu: &Path, instance: &str) -> Result<RemoteInstance> {
        let worker_err = |message: String| Error::Worker { fmu: fmu.to_path_buf(), message };
        let program = worker_program().map_err(|m| worker_err(format!("cannot run instance '{instance}' in a worker process: {m}")))?;
        // The worker's own folders go inside this one, named after the master (crate::temp), so
        // a master that dies leaves a folder the next run removes.
        let dir = crate::temp::temp_folder("worker").map_err(|e| Error::io(std::env::temp_dir(), "create a temporary directory", e))?;
        let mut cmd = Command::new(&program);
        cmd.arg("serve").arg(fmu).arg(instance).arg(super::PROTOCOL.to_string()).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::inherit());
        cmd.env(NO_PROBE_ENV, "1");
        for var in ["TMPDIR", "TMP", "TEMP"] {
            cmd.env(var, dir.path());
        }
        let mut child = cmd.spawn().map_err(|e| worker_err(format!("cannot start {} for instance '{instance}': {e}", program.display())))?;
        let (Some(to), Some(from)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            return Err(worker_err("the worker's pipes are missing".into()));
        };
        let mut r = RemoteInstance {
            fmu: fmu.to_path_buf(),
            name: instance.to_string(),
            child,
            to: Some(BufWriter::new(to)),
            from: BufReader::new(from),
            pending: VecDeque::new(),
            carried: Status::Ok,
            recording: Reads::default(),
            recording_on: false,
            plan: Reads::default(),
            prefetched: None,
            wbuf: Vec::new(),
            rbuf: Vec::new(),
            dead: None,
            dir: Some(dir),
            timeout: call_timeout(),
        };
        match r.receive("fmi2Instantiate", None)? {
            Response::Status(_) => Ok(r),
            other => Err(r.unexpected(other, "fmi2Instantiate")),
        }
    }

    /// The `.fmu` file it runs.
    pub fn fmu_path(&self) -> &Path {
        &self.fmu
    }

    /// Any call but the reads after a step: the values read with the step are stale now, and
    /// the reads recorded since the step are the ones to send with the next.
    fn other_call(&mut self) {
        self.prefetched = None;
        self.finish_recording();
    }

    fn finish_recording(&mut self) {
        if self.recording_on {
            std::mem::swap(&mut self.plan, &mut self.recording);
            self.recording_on = false;
        }
    }

    /// `fmi2DoStep`, with the reads that followed the previous step in the same round trip.
    fn step(&mut self, t: f64, h: f64) -> Result<Status> {
        self.finish_recording();
        self.prefetched = None;
        let plan = std::mem::take(&mut self.plan);
        let r = if plan.is_empty() {
            self.call(&Request::DoStep(t, h), "fmi2DoStep", Some(t))
        } else {
            self.call(&Request::DoStepGet(t, h, plan.real[..].into(), plan.int[..].into(), plan.bool[..].into()), "fmi2DoStep", Some(t))
        };
        self.plan = plan;
        self.recording.real.clone_from(&self.plan.real);
        self.recording.int.clone_from(&self.plan.int);
        self.recording.bool.clone_from(&self.plan.bool);
        self.recording_on = true;
        match r? {
            Response::Status(s) => Ok(self.merged(s)),
            Response::Stepped(s, values) => {
                self.prefetched = values;
                Ok(self.merged(s))
            }
            other => Err(self.unexpected(other, "fmi2DoStep")),
        }
    }

    /// One request and its response; a `Failed` response is the error it carries. The
    /// answers of the pipelined set calls are read first: the first failed one is the error,
    /// the worst status is kept in `carried`.
    fn call(&mut self, req: &Request, function: &'static str, time: Option<f64>) -> Result<Response> {
        self.send(req, function, time, true)?;
        let failed_set = self.drain();
        let r = self.receive(function, time);
        match failed_set {
            Some(e) => Err(e),
            None => r,
        }
    }

    /// A set call, sent without waiting for its answer (read with the next call's).
    fn defer(&mut self, req: &Request, function: &'static str) -> Result<Status> {
        self.other_call();
        self.send(req, function, None, false)?;
        self.pending.push_back(function);
        if self.pending.len() >= 64 {
            if let Some(e) = self.drain() {
                return Err(e);
            }
        }
        Ok(Status::Ok)
    }

    fn send(&mut self, req: &Request, function: &'static str, time: Option<f64>, flush: bool) -> Result<()> {
        if let Some(how) = &self.dead {
            return Err(self.died(how.clone(), function, time));
        }
        let sent = match self.to.as_mut() {
            Some(to) => write_frame_unflushed(to, &mut self.wbuf, req).is_ok() && (!flush || to.flush().is_ok()),
            None => false,
        };
        if !sent {
            let first = self.pending.front().copied().unwrap_or(function);
            return Err(self.death(first, time));
        }
        Ok(())
    }

    /// Read the answers of the pending set calls: the first error (a dead worker at once).
    fn drain(&mut self) -> Option<Error> {
        if let Some(to) = self.to.as_mut() {
            let _ = to.flush();
        }
        let mut first = None;
        while let Some(function) = self.pending.pop_front() {
            match self.receive(function, None) {
                Ok(Response::Status(s)) => self.carried = self.carried.max(Status::from_c(s)),
                Ok(other) => {
                    first.get_or_insert(self.unexpected(other, function));
                }
                Err(e @ Error::WorkerDied { .. }) => {
                    self.pending.clear();
                    return Some(e);
                }
                Err(e) => {
                    first.get_or_insert(e);
                }
            }
        }
        first
    }

    /// `s` merged with the carried status of the set calls answered since the last call.
    fn merged(&mut self, s: i32) -> Status {
        std::mem::replace(&mut self.carried, Status::Ok).max(Status::from_c(s))
    }

    fn receive(&mut self, function: &'static str, time: Option<f64>) -> Result<Response> {
        if let Some(limit) = self.timeout {
            if self.from.buffer().is_empty() && !answers_within(self.from.get_ref(), limit) {
                return Err(self.hung(function, time, limit));
            }
        }
        match read_frame(&mut self.from, &mut self.rbuf) {
            Ok(true) => {}
            _ => return Err(self.death(function, time)),
        }
        match postcard::from_bytes::<Response>(&self.rbuf) {
            Ok(Response::Failed(e)) => Err(self.error(e)),
            Ok(r) => Ok(r),
            Err(e) => Err(Error::Worker { fmu: self.fmu.clone(), message: format!("instance '{}': undecodable answer from the worker ({e})", self.name) }),
        }
    }

    /// The worker stopped answering: wait for it (killing it after 2 s) and say how it ended.
    fn death(&mut self, function: &'static str, time: Option<f64>) -> Error {
        self.to = None;
        let how = match wait_timeout(&mut self.child, Duration::from_secs(2)) {
            Some(s) => describe_exit(s),
            None => {
                let _ = self.child.kill();
                let _ = self.child.wait();
                "stopped answering (killed)".to_string()
            }
        };
        let how = how.replace(" before finishing", "");
        self.dead = Some(how.clone());
        self.dir = None;
        self.died(how, function, time)
    }

    /// The worker did not answer within `limit`: killed, and every later call fails the same way.
    fn hung(&mut self, function: &'static str, time: Option<f64>, limit: Duration) -> Error {
        self.to = None;
        let _ = self.child.kill();
        let _ = self.child.wait();
        let how = format!("did not answer within {} s ({CALL_TIMEOUT_ENV}) and was killed", limit.as_secs_f64());
        self.dead = Some(how.clone());
        self.dir = None;
        self.died(how, function, time)
    }

    fn died(&self, how: String, function: &'static str, time: Option<f64>) -> Error {
        Error::WorkerDied { fmu: self.fmu.clone(), instance: self.name.clone(), function, time, how }
    }

    fn error(&self, e: WireError) -> Error {
        match e {
            WireError::FmuCall { instance, function, status, time, log } => {
                Error::FmuCall { instance, function: static_function(&function), status: Status::from_c(status), time, log: LogLines(log) }
            }
            WireError::Other(m) => {
                // The worker's message names the FMU first, as this error does.
                let prefix = format!("{}: ", self.fmu.display());
                let m = m.strip_prefix(&prefix).unwrap_or(&m);
                Error::Worker { fmu: self.fmu.clone(), message: format!("instance '{}' (in a worker process): {m}", self.name) }
            }
        }
    }

    fn unexpected(&self, r: Response, function: &'static str) -> Error {
        Error::Worker {
            fmu: self.fmu.clone(),
            message: format!("instance '{}': the worker answered {function} with {}", self.name, variant(&r)),
        }
    }

    fn status(&mut self, req: &Request, function: &'static str, time: Option<f64>) -> Result<Status> {
        self.other_call();
        match self.call(req, function, time)? {
            Response::Status(s) => Ok(self.merged(s)),
            other => Err(self.unexpected(other, function)),
        }
    }
}

/// The value references of the Real, Integer and Boolean reads after a step.
#[derive(Default)]
struct Reads {
    real: Vec<u32>,
    int: Vec<u32>,
    bool: Vec<u32>,
}

impl Reads {
    fn is_empty(&self) -> bool {
        self.real.is_empty() && self.int.is_empty() && self.bool.is_empty()
    }
}

fn variant(r: &Response) -> &'static str {
    match r {
        Response::Status(_) => "a status",
        Response::Reals(..) => "Reals",
        Response::Integers(..) => "Integers",
        Response::Booleans(..) => "Booleans",
        Response::Strings(..) => "Strings",
        Response::Flag(_) => "a flag",
        Response::Time(_) => "a time",
        Response::Log(_) => "a log",
        Response::Failed(_) => "an error",
        Response::Stepped(..) => "a step's values",
    }
}

/// Copy `got` into `out`, which must have as many values.
fn fill<T: Copy>(out: &mut [T], got: &[T], name: &str, function: &'static str) -> Result<()> {
    if got.len() != out.len() {
        return Err(Error::FmuCall {
            instance: name.to_string(),
            function,
            status: Status::Error,
            time: None,
            log: LogLines(vec![format!("(importer) {} values asked for, {} received from the worker", out.len(), got.len())]),
        });
    }
    out.copy_from_slice(got);
    Ok(())
}

impl Slave for RemoteInstance {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status> {
        self.status(&Request::SetupExperiment(start_time, stop_time), "fmi2SetupExperiment", None)
    }
    fn enter_initialization_mode(&mut self) -> Result<Status> {
        self.status(&Request::EnterInitializationMode, "fmi2EnterInitializationMode", None)
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        self.status(&Request::ExitInitializationMode, "fmi2ExitInitializationMode", None)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        self.defer(&Request::SetReal(vrs.into(), values.into()), "fmi2SetReal")
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        self.defer(&Request::SetInteger(vrs.into(), values.into()), "fmi2SetInteger")
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        self.defer(&Request::SetBoolean(vrs.into(), values.into()), "fmi2SetBoolean")
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        self.defer(&Request::SetString(vrs.into(), values.into()), "fmi2SetString")
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status> {
        if reused(self.recording_on, &mut self.recording.real, &self.plan.real, self.prefetched.as_ref().map(|p| &p.0[..]), vrs, out) {
            return Ok(Status::Ok);
        }
        match self.call(&Request::GetReal(vrs.into()), "fmi2GetReal", None)? {
            Response::Reals(s, v) => fill(out, &v, &self.name, "fmi2GetReal").map(|_| self.merged(s)),
            other => Err(self.unexpected(other, "fmi2GetReal")),
        }
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status> {
        if reused(self.recording_on, &mut self.recording.int, &self.plan.int, self.prefetched.as_ref().map(|p| &p.1[..]), vrs, out) {
            return Ok(Status::Ok);
        }
        match self.call(&Request::GetInteger(vrs.into()), "fmi2GetInteger", None)? {
            Response::Integers(s, v) => fill(out, &v, &self.name, "fmi2GetInteger").map(|_| self.merged(s)),
            other => Err(self.unexpected(other, "fmi2GetInteger")),
        }
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status> {
        if reused(self.recording_on, &mut self.recording.bool, &self.plan.bool, self.prefetched.as_ref().map(|p| &p.2[..]), vrs, out) {
            return Ok(Status::Ok);
        }
        match self.call(&Request::GetBoolean(vrs.into()), "fmi2GetBoolean", None)? {
            Response::Booleans(s, v) => fill(out, &v, &self.name, "fmi2GetBoolean").map(|_| self.merged(s)),
            other => Err(self.unexpected(other, "fmi2GetBoolean")),
        }
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        self.step(t, h)
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> Result<Status> {
        match self.call(&Request::GetString(vrs.into()), "fmi2GetString", None)? {
            Response::Strings(s, v) => {
                *out = v;
                Ok(self.merged(s))
            }
            other => Err(self.unexpected(other, "fmi2GetString")),
        }
    }
    fn terminated(&mut self) -> Result<bool> {
        match self.call(&Request::Terminated, "fmi2GetBooleanStatus", None)? {
            Response::Flag(b) => Ok(b),
            other => Err(self.unexpected(other, "fmi2GetBooleanStatus")),
        }
    }
    fn last_successful_time(&mut self) -> Result<f64> {
        match self.call(&Request::LastSuccessfulTime, "fmi2GetRealStatus", None)? {
            Response::Time(t) => Ok(t),
            other => Err(self.unexpected(other, "fmi2GetRealStatus")),
        }
    }
    fn reset(&mut self) -> Result<Status> {
        self.status(&Request::Reset, "fmi2Reset", None)
    }
    fn terminate(&mut self) -> Result<Status> {
        self.status(&Request::Terminate, "fmi2Terminate", None)
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        match self.call(&Request::TakeLog, "fmi2GetBooleanStatus", None) {
            Ok(Response::Log(lines)) => lines.into_iter().map(|(status, category, message)| LogLine { status, category, message, fmi3: false }).collect(),
            _ => Vec::new(),
        }
    }
}

impl Drop for RemoteInstance {
    fn drop(&mut self) {
        // Closing its stdin ends the worker (fmi2FreeInstance, then exit).
        self.to = None;
        if self.dead.is_none() && wait_timeout(&mut self.child, Duration::from_secs(5)).is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        self.dir = None;
    }
}

/// A read after a step: its value references noted while `recording` (the reads to send with
/// the next step), and answered from the values read with the step when it asks for the
/// planned ones. Whether `out` was filled.
fn reused<T: Copy>(recording: bool, noted: &mut Vec<u32>, plan: &[u32], prefetched: Option<&[T]>, vrs: &[u32], out: &mut [T]) -> bool {
    if recording && noted.as_slice() != vrs {
        noted.clear();
        noted.extend_from_slice(vrs);
    }
    match prefetched {
        Some(v) if plan == vrs && out.len() == vrs.len() && v.len() == out.len() => {
            out.copy_from_slice(v);
            true
        }
        _ => false,
    }
}

/// Whether the worker's pipe has something to read (an answer, or its end) within `limit`.
#[cfg(unix)]
fn answers_within(pipe: &ChildStdout, limit: Duration) -> bool {
    use std::os::fd::AsRawFd;
    use std::time::Instant;
    let deadline = Instant::now() + limit;
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        let ms = left.as_micros().div_ceil(1000).min(i32::MAX as u128) as libc::c_int;
        let mut fd = libc::pollfd { fd: pipe.as_raw_fd(), events: libc::POLLIN, revents: 0 };
        // SAFETY: one valid pollfd, alive for the duration of the call.
        let n = unsafe { libc::poll(&mut fd, 1, ms) };
        if n > 0 {
            return true;
        }
        if n < 0 && std::io::Error::last_os_error().kind() != std::io::ErrorKind::Interrupted {
            return true; // the read that follows says what is wrong with the pipe
        }
        if n == 0 && Instant::now() >= deadline {
            return false;
        }
    }
}

/// Without poll(2), no limit (the worker serves on Unix only).
#[cfg(not(unix))]
fn answers_within(_pipe: &ChildStdout, _limit: Duration) -> bool {
    true
}
