//! FMU instances in a worker process (`isolation = "process"`): [`RemoteInstance`] is a
//! [`crate::Slave`] whose calls go over pipes to `fescycle-fmu-worker serve`, which opens the
//! FMU, instantiates it and answers each call ([`serve`]). A library that crashes then kills
//! only the worker: the call in progress returns [`crate::Error::WorkerDied`] naming the FMU,
//! the instance, the function and the signal, and the master carries on (a run ends with
//! status "failed" and the rows it recorded). The worker's temporary folders live in one
//! the master owns and removes, so a crashed worker leaves none.
//!
//! The protocol ([`Request`], [`Response`]) is postcard (a compact binary serde
//! format: varint lengths, raw little-endian floats) in frames of a 4-byte little-endian
//! length and the message; one response per request, in order. The `fmi2Set*` calls are
//! pipelined: the master sends them without waiting and reads their answers with the next
//! call's (a failed set is the error of that call, naming `fmi2Set*`; a warning is merged
//! into its status); and `fmi2DoStep` carries the Real, Integer and Boolean reads that followed
//! the previous step, whose values come back with its answer. So a communication step costs one
//! round trip per instance. The worker writes its
//! responses to the stdout it was started with and points its own stdout at stderr, so an
//! FMU that prints cannot corrupt the stream.

mod proxy;
mod serve;

pub use proxy::RemoteInstance;
pub use serve::serve;

use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::io::{self, Read, Write};

/// A request: the master writes it borrowing its buffers, the worker reads it into its own
/// (the strings of `SetString` borrowed from the frame it read).
#[derive(Debug, Serialize, Deserialize, PartialEq)]
pub enum Request<'a> {
    SetupExperiment(f64, Option<f64>),
    EnterInitializationMode,
    ExitInitializationMode,
    SetReal(Cow<'a, [u32]>, Cow<'a, [f64]>),
    SetInteger(Cow<'a, [u32]>, Cow<'a, [i32]>),
    SetBoolean(Cow<'a, [u32]>, Cow<'a, [bool]>),
    SetString(Cow<'a, [u32]>, #[serde(borrow)] Cow<'a, [&'a str]>),
    GetReal(Cow<'a, [u32]>),
    GetInteger(Cow<'a, [u32]>),
    GetBoolean(Cow<'a, [u32]>),
    GetString(Cow<'a, [u32]>),
    DoStep(f64, f64),
    Terminated,
    LastSuccessfulTime,
    Reset,
    Terminate,
    TakeLog,
    /// `fmi2DoStep(t, h)`, then `fmi2GetReal`, `fmi2GetInteger` and `fmi2GetBoolean` of
    /// these value references (the reads that followed the previous step), in one round trip.
    DoStepGet(f64, f64, Cow<'a, [u32]>, Cow<'a, [u32]>, Cow<'a, [u32]>),
}

/// The worker's answer to a request (or, first of all, to opening the FMU: `Status(0)`).
#[derive(Debug, Serialize, Deserialize, PartialEq)]
pub enum Response {
    /// The fmi2Status of a call that returned no values.
    Status(i32),
    Reals(i32, Vec<f64>),
    Integers(i32, Vec<i32>),
    Booleans(i32, Vec<bool>),
    Strings(i32, Vec<String>),
    Flag(bool),
    Time(f64),
    /// (status, category, message) of each log line.
    Log(Vec<(i32, String, String)>),
    Failed(WireError),
    /// The answer to `DoStepGet`: the worst status, and the values read (`None` when a
    /// read failed: the master then asks again, call by call, to get its error).
    Stepped(i32, Option<(Vec<f64>, Vec<i32>, Vec<bool>)>),
}

/// An error of the worker, as sent back.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
pub enum WireError {
    /// An [`crate::Error::FmuCall`], field for field.
    FmuCall { instance: String, function: String, status: i32, time: Option<f64>, log: Vec<String> },
    /// Anything else, as its message.
    Other(String),
}

/// The protocol's version: the master passes it to `serve`, which refuses another (a worker
/// program left from another build). Bumped with any change to [`Request`] or [`Response`].
pub const PROTOCOL: u32 = 2;

/// The largest frame either side accepts (a bound for a corrupted length).
const MAX_FRAME: usize = 1 << 30;

/// Encode `msg` as one frame into `buf` (cleared first), write it in one call and flush.
pub(crate) fn write_frame<T: Serialize, W: Write>(w: &mut W, buf: &mut Vec<u8>, msg: &T) -> io::Result<()> {
    write_frame_unflushed(w, buf, msg)?;
    w.flush()
}

/// [`write_frame`] without the flush (requests that are answered later, see
/// [`RemoteInstance`]'s pipelined set calls).
pub(crate) fn write_frame_unflushed<T: Serialize, W: Write>(w: &mut W, buf: &mut Vec<u8>, msg: &T) -> io::Result<()> {
    buf.clear();
    buf.extend_from_slice(&[0; 4]);
    let mut v = postcard::to_extend(msg, std::mem::take(buf)).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
    let len = (v.len() - 4) as u32;
    v[..4].copy_from_slice(&len.to_le_bytes());
    let r = w.write_all(&v);
    *buf = v;
    r
}

/// Read one frame into `buf`; `Ok(false)` at a clean end of the stream.
pub(crate) fn read_frame<R: Read>(r: &mut R, buf: &mut Vec<u8>) -> io::Result<bool> {
    let mut len = [0u8; 4];
    match r.read_exact(&mut len) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(false),
        Err(e) => return Err(e),
    }
    let n = u32::from_le_bytes(len) as usize;
    if n > MAX_FRAME {
        return Err(io::Error::new(io::ErrorKind::InvalidData, format!("a frame of {n} bytes")));
    }
    buf.resize(n, 0);
    r.read_exact(buf)?;
    Ok(true)
}

/// The names of the functions a [`Request`] calls, for errors (which hold `&'static str`).
pub(crate) const FUNCTIONS: &[&str] = &[
    "fmi2Instantiate",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2DoStep",
    "fmi2GetBooleanStatus",
    "fmi2GetRealStatus",
    "fmi2Reset",
    "fmi2Terminate",
];

/// `name` as one of [`FUNCTIONS`] ("an fmi2 function" for another).
pub(crate) fn static_function(name: &str) -> &'static str {
    FUNCTIONS.iter().find(|f| **f == name).copied().unwrap_or("an fmi2 function")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `req` written as the master writes it and read back as the worker reads it.
    fn round_trip(req: &Request, check: impl FnOnce(Request)) {
        let mut buf = Vec::new();
        let mut wire = Vec::new();
        write_frame(&mut wire, &mut buf, req).unwrap();
        let mut back = Vec::new();
        assert!(read_frame(&mut wire.as_slice(), &mut back).unwrap());
        check(postcard::from_bytes(&back).unwrap())
    }

    #[test]
    fn borrowed_requests_are_read_back_as_written() {
        let (vrs, values, strings) = ([1u32, 2], [0.5, -1e300], ["a b"]);
        round_trip(&Request::SetReal(vrs[..].into(), values[..].into()), |r| assert_eq!(r, Request::SetReal(vec![1, 2].into(), vec![0.5, -1e300].into())));
        round_trip(&Request::SetString(vrs[..1].into(), strings[..].into()), |r| assert_eq!(r, Request::SetString(vec![1].into(), vec!["a b"].into())));
        round_trip(&Request::DoStep(0.25, 0.005), |r| assert_eq!(r, Request::DoStep(0.25, 0.005)));
        round_trip(&Request::TakeLog, |r| assert_eq!(r, Request::TakeLog));
        round_trip(&Request::SetupExperiment(0.0, None), |r| assert_eq!(r, Request::SetupExperiment(0.0, None)));
        round_trip(&Request::GetBoolean(vrs[..].into()), |r| assert_eq!(r, Request::GetBoolean(vec![1, 2].into())));
        let step = Request::DoStepGet(1.0, 0.5, vrs[..1].into(), (&[][..]).into(), vrs[..].into());
        round_trip(&step, |r| assert_eq!(r, Request::DoStepGet(1.0, 0.5, vec![1].into(), vec![].into(), vec![1, 2].into())));
    }

    #[test]
    fn a_clean_end_of_stream_is_not_an_error_and_a_cut_frame_is() {
        let mut buf = Vec::new();
        assert!(!read_frame(&mut [].as_slice(), &mut buf).unwrap());
        assert!(read_frame(&mut [5u8, 0, 0, 0, 1].as_slice(), &mut buf).is_err());
        assert!(read_frame(&mut [255u8, 255, 255, 255].as_slice(), &mut buf).is_err());
    }
}
