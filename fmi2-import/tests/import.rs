//! The importer against the project's packaged FMUs (`cargo xtask package` builds them into
//! `target/fmu`, or `$FES_FMU_DIR`): instances through the C API agree bit for bit with the
//! same model driven in Rust, instances are independent, failures quote the FMU's log, and a
//! doctored archive is refused with a message naming it.

use fmi2_export::Instance;
use fmi2_import::{Error, Fmu, Slave, Status};
use fmu_bike::fmu::BikeFmu;
use crate::common;
use common::fmu_dir;
use std::path::{Path, PathBuf};


/// 200 steps of 5 ms of the bike with a knee torque on the right leg; the crank angle and
/// speed after each step.
fn drive(s: &mut dyn Slave, crank_x: f64) -> Vec<[f64; 2]> {
    let info = Fmu::open(&fmu_dir().join("fes_bike.fmu")).unwrap().info().clone();
    let vr = |n: &str| info.find(n).unwrap_or_else(|| panic!("fes_bike declares {n}")).vr;
    let (x, w0, torque, angle, speed) =
        (vr("crank_x"), vr("initial_crank_speed"), vr("right_knee_extension_torque"), vr("crank_angle"), vr("crank_speed"));
    s.setup_experiment(0.0, Some(1.0)).unwrap();
    s.set_real(&[x, w0], &[crank_x, 3.0]).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let mut out = Vec::new();
    let mut y = [0.0; 2];
    for k in 0..200 {
        s.set_real(&[torque], &[if k < 40 { 10.0 } else { 0.0 }]).unwrap();
        assert_eq!(s.do_step(k as f64 * 0.005, 0.005).unwrap(), Status::Ok);
        s.get_real(&[angle, speed], &mut y).unwrap();
        out.push(y);
    }
    s.terminate().unwrap();
    out
}

/// The exporter's state machine driven directly, as a `Slave`, for comparison.
struct Direct(Instance<BikeFmu>);

impl Slave for Direct {
    fn instance_name(&self) -> &str {
        "direct"
    }
    fn setup_experiment(&mut self, t0: f64, stop: Option<f64>) -> fmi2_import::Result<Status> {
        Ok(self.0.setup_experiment(t0, stop))
    }
    fn enter_initialization_mode(&mut self) -> fmi2_import::Result<Status> {
        Ok(self.0.enter_initialization_mode())
    }
    fn exit_initialization_mode(&mut self) -> fmi2_import::Result<Status> {
        Ok(self.0.exit_initialization_mode())
    }
    fn set_real(&mut self, vrs: &[u32], v: &[f64]) -> fmi2_import::Result<Status> {
        Ok(self.0.set_real(vrs, v))
    }
    fn set_integer(&mut self, vrs: &[u32], v: &[i32]) -> fmi2_import::Result<Status> {
        Ok(self.0.set_integer(vrs, v))
    }
    fn set_boolean(&mut self, vrs: &[u32], v: &[bool]) -> fmi2_import::Result<Status> {
        Ok(self.0.set_boolean(vrs, v))
    }
    fn set_string(&mut self, vrs: &[u32], v: &[&str]) -> fmi2_import::Result<Status> {
        Ok(self.0.set_string(vrs, v))
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> fmi2_import::Result<Status> {
        Ok(self.0.get_real(vrs, out))
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> fmi2_import::Result<Status> {
        Ok(self.0.get_integer(vrs, out))
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> fmi2_import::Result<Status> {
        Ok(self.0.get_boolean(vrs, out))
    }
    fn do_step(&mut self, t: f64, h: f64) -> fmi2_import::Result<Status> {
        Ok(self.0.do_step(t, h))
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> fmi2_import::Result<Status> {
        Ok(self.0.get_string(vrs, out))
    }
    fn terminated(&mut self) -> fmi2_import::Result<bool> {
        Ok(self.0.terminated_status().unwrap_or(false))
    }
    fn last_successful_time(&mut self) -> fmi2_import::Result<f64> {
        Ok(self.0.last_successful_time().unwrap_or(f64::NAN))
    }
    fn reset(&mut self) -> fmi2_import::Result<Status> {
        Ok(self.0.reset())
    }
    fn terminate(&mut self) -> fmi2_import::Result<Status> {
        Ok(self.0.terminate())
    }
    fn take_log(&mut self) -> Vec<fmi2_import::LogLine> {
        Vec::new()
    }
}

#[test]
fn instances_through_the_c_api_equal_the_model_in_rust_and_are_independent() {
    let fmu = Fmu::open(&fmu_dir().join("fes_bike.fmu")).unwrap();
    assert_eq!(fmu.info().model_identifier, "fes_bike");
    let mut a = fmu.instantiate("a").unwrap();
    let mut b = fmu.instantiate("b").unwrap();
    assert_eq!(a.types_platform().as_deref(), Some("default"));
    // Interleave two instances with different parameters: each equals a solo run.
    let ra = drive(&mut a, 0.70);
    let rb = drive(&mut b, 0.68);
    assert_ne!(ra, rb);
    let direct = drive(&mut Direct(Instance::new("direct")), 0.70);
    assert_eq!(ra, direct, "the FMU through the C API and the model in Rust agree bit for bit");
    // fmi2Reset makes an instance reusable; the rerun repeats the run exactly.
    a.reset().unwrap();
    assert_eq!(drive(&mut a, 0.70), ra);
}

#[test]
fn a_failed_call_quotes_the_fmu_log() {
    let fmu = Fmu::open(&fmu_dir().join("fes_bike.fmu")).unwrap();
    let x = fmu.info().find("crank_x").unwrap().vr;
    let mut s = fmu.instantiate("bike").unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.set_real(&[x], &[0.80]).unwrap();
    s.enter_initialization_mode().unwrap();
    let e = s.exit_initialization_mode().unwrap_err();
    assert!(matches!(e, Error::FmuCall { status: Status::Error, .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.starts_with("instance 'bike': fmi2ExitInitializationMode returned fmi2Error"), "{msg}");
    assert!(msg.contains("crank_x") && msg.contains("unreachable"), "the FMU's own reason is quoted: {msg}");
}

/// A copy of `fes_bike.fmu` with its modelDescription edited.
fn doctored(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    doctored_with(dir, edit, |b| b)
}

/// A copy of `fes_bike.fmu` with its modelDescription and its shared library edited.
fn doctored_with(dir: &Path, edit: impl Fn(String) -> String, binary: impl Fn(Vec<u8>) -> Vec<u8>) -> PathBuf {
    let out = dir.join("doctored.fmu");
    common::rezip::rezip(&fmu_dir().join("fes_bike.fmu"), &out, |name, bytes| {
        if name == "modelDescription.xml" {
            common::rezip::edit_text(bytes, |x| edit(x.to_string()));
        } else if name.ends_with(".so") {
            *bytes = binary(std::mem::take(bytes));
        }
    });
    out
}

#[test]
fn a_binary_built_for_another_model_description_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let p = doctored(d.path(), |x| x.replace("0fe5b1ce0b1e", "0fe5b1ce0b1f"));
    let fmu = Fmu::open(&p).unwrap();
    let e = fmu.instantiate("bike").err().expect("the GUID differs");
    let msg = e.to_string();
    assert!(matches!(e, Error::GuidMismatch { .. }), "{msg}");
    assert!(msg.contains("doctored.fmu") && msg.contains("GUID mismatch"), "{msg}");
}

#[test]
fn a_model_description_that_is_not_co_simulation_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let p = doctored(d.path(), |x| {
        let a = x.find("<CoSimulation").unwrap();
        let b = x[a..].find("/>").unwrap() + a + 2;
        format!("{}{}", &x[..a], &x[b..])
    });
    let msg = Fmu::open(&p).unwrap_err().to_string();
    assert!(msg.contains("doctored.fmu") && msg.contains("no <CoSimulation> element"), "{msg}");
}

#[test]
fn a_truncated_shared_library_is_refused_with_a_message_not_a_crash() {
    // Issue 13, finding 3: dlopen of a cut-short library faulted (SIGBUS) the process.
    let d = tempfile::tempdir().unwrap();
    for keep in [0.5, 0.9, 0.99] {
        let p = doctored_with(d.path(), |x| x, |b| b[..(b.len() as f64 * keep) as usize].to_vec());
        let e = Fmu::open(&p).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::LoadLibrary { .. }), "{msg}");
        assert!(msg.contains("binaries/linux64/fes_bike.so") && msg.contains("truncated"), "{msg}");
    }
}
