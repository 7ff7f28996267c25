//! The worker's side: open the FMU, instantiate it, answer requests until the master closes
//! the pipe.

use super::{read_frame, write_frame, Request, Response, WireError, PROTOCOL};
use crate::error::Error;
use crate::{Fmu, FmuInstance, Slave, Status};
use std::path::Path;

/// `fescycle-fmu-worker serve <fmu> <instance> <protocol>`: open `fmu` (in this process: the
/// master turned probing off for it), instantiate `instance` and serve requests on
/// stdin/stdout until stdin ends; the process's exit code (0 after a clean end). A master
/// speaking another [`PROTOCOL`] gets an error saying so.
pub fn serve(fmu: &Path, instance: &str, protocol: &str) -> i32 {
    // Ctrl-C reaches the whole process group: the master stops the run cleanly and closes the
    // pipe, which ends this process; dying of SIGINT here would fail the run instead.
    #[cfg(unix)]
    // SAFETY: setting a signal disposition before any other thread exists.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_IGN);
    }
    let Some(mut out) = crate::probe::report_stdout().map(std::io::BufWriter::new) else {
        return 2;
    };
    let mut input = std::io::stdin().lock();
    let mut wbuf = Vec::new();
    let mut rbuf = Vec::new();
    if protocol != PROTOCOL.to_string() {
        let m = format!(
            "the worker program {} speaks protocol {PROTOCOL}, the master {protocol}: it is from another build (rebuild it, or point {} at this build's)",
            std::env::current_exe().map(|p| p.display().to_string()).unwrap_or_default(),
            crate::probe::WORKER_ENV
        );
        let _ = write_frame(&mut out, &mut wbuf, &Response::Failed(WireError::Other(m)));
        return 1;
    }
    let mut inst = match Fmu::open(fmu).and_then(|f| f.instantiate(instance)) {
        Ok(i) => i,
        Err(e) => {
            let _ = write_frame(&mut out, &mut wbuf, &Response::Failed(wire(e)));
            return 1;
        }
    };
    if write_frame(&mut out, &mut wbuf, &Response::Status(Status::Ok as i32)).is_err() {
        return 1;
    }
    let mut strings = Vec::new();
    loop {
        match read_frame(&mut input, &mut rbuf) {
            Ok(true) => {}
            Ok(false) => break,
            Err(_) => return 1,
        }
        let response = match postcard::from_bytes::<Request>(&rbuf) {
            Ok(req) => answer(&mut inst, req, &mut strings),
            Err(e) => Response::Failed(WireError::Other(format!("the worker cannot decode a request ({e})"))),
        };
        if write_frame(&mut out, &mut wbuf, &response).is_err() {
            return 1;
        }
    }
    drop(inst);
    0
}

fn status_or<T>(r: crate::Result<Status>, ok: impl FnOnce(i32) -> T, err: impl FnOnce(WireError) -> T) -> T {
    match r {
        Ok(s) => ok(s as i32),
        Err(e) => err(wire(e)),
    }
}

fn answer(inst: &mut FmuInstance, req: Request, strings: &mut Vec<String>) -> Response {
    let st = |r: crate::Result<Status>| status_or(r, Response::Status, Response::Failed);
    match req {
        Request::SetupExperiment(t, stop) => st(inst.setup_experiment(t, stop)),
        Request::EnterInitializationMode => st(inst.enter_initialization_mode()),
        Request::ExitInitializationMode => st(inst.exit_initialization_mode()),
        Request::SetReal(vrs, v) => st(inst.set_real(&vrs, &v)),
        Request::SetInteger(vrs, v) => st(inst.set_integer(&vrs, &v)),
        Request::SetBoolean(vrs, v) => st(inst.set_boolean(&vrs, &v)),
        Request::SetString(vrs, v) => st(inst.set_string(&vrs, &v)),
        Request::GetReal(vrs) => {
            let mut out = vec![0.0; vrs.len()];
            let r = inst.get_real(&vrs, &mut out);
            status_or(r, |s| Response::Reals(s, out), Response::Failed)
        }
        Request::GetInteger(vrs) => {
            let mut out = vec![0; vrs.len()];
            let r = inst.get_integer(&vrs, &mut out);
            status_or(r, |s| Response::Integers(s, out), Response::Failed)
        }
        Request::GetBoolean(vrs) => {
            let mut out = vec![false; vrs.len()];
            let r = inst.get_boolean(&vrs, &mut out);
            status_or(r, |s| Response::Booleans(s, out), Response::Failed)
        }
        Request::GetString(vrs) => {
            let r = inst.get_string(&vrs, strings);
            status_or(r, |s| Response::Strings(s, std::mem::take(strings)), Response::Failed)
        }
        Request::DoStep(t, h) => st(inst.do_step(t, h)),
        Request::Terminated => match inst.terminated() {
            Ok(b) => Response::Flag(b),
            Err(e) => Response::Failed(wire(e)),
        },
        Request::LastSuccessfulTime => match inst.last_successful_time() {
            Ok(t) => Response::Time(t),
            Err(e) => Response::Failed(wire(e)),
        },
        Request::Reset => st(inst.reset()),
        Request::Terminate => st(inst.terminate()),
        Request::DoStepGet(t, h, reals, ints, bools) => match inst.do_step(t, h) {
            Err(e) => Response::Failed(wire(e)),
            Ok(s) => {
                let (mut r, mut i, mut b) = (vec![0.0; reals.len()], vec![0; ints.len()], vec![false; bools.len()]);
                let read = [inst.get_real(&reals, &mut r), inst.get_integer(&ints, &mut i), inst.get_boolean(&bools, &mut b)];
                match read.iter().try_fold(s, |w, x| x.as_ref().ok().map(|x| w.max(*x))) {
                    Some(worst) => Response::Stepped(worst as i32, Some((r, i, b))),
                    None => Response::Stepped(s as i32, None),
                }
            }
        },
        Request::TakeLog => Response::Log(inst.take_log().into_iter().map(|l| (l.status, l.category, l.message)).collect()),
    }
}

/// An error as sent to the master.
fn wire(e: Error) -> WireError {
    match e {
        Error::FmuCall { instance, function, status, time, log } => {
            WireError::FmuCall { instance, function: function.to_string(), status: status as i32, time, log: log.0 }
        }
        other => WireError::Other(other.to_string()),
    }
}
