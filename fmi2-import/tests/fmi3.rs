//! The importer's FMI 3.0 path against the packaged FMI 3.0 archives (`target/fmu3`): the
//! same variables as the FMI 2.0 archive, instances that step bit for bit as the FMI 2.0
//! ones, and FMI 3.0 features the master cannot use refused with a message naming the
//! variable.

use crate::common::{self, fmu3_dir, fmu_dir, rezip::{edit_text, rezip}};
use fmi2_import::{Error, Fmu, FmuInstance, Slave, Status};

fn open(dir: &std::path::Path) -> std::sync::Arc<Fmu> {
    Fmu::open(&dir.join("fes_bike.fmu")).unwrap()
}

#[test]
fn the_fmi3_archive_reads_as_the_fmi2_one() {
    let (a, b) = (open(&fmu_dir()), open(&fmu3_dir()));
    assert_eq!((a.fmi_version(), b.fmi_version()), ("2.0", "3.0"));
    assert_eq!(a.info().variables, b.info().variables, "same variables, units, ranges, items and dependencies");
    assert_eq!(a.info().guid, b.info().guid);
    assert_eq!(a.info().units, b.info().units);
    assert!(b.info().find("time").is_none(), "the independent variable is not exchanged");
    assert!(b.resource_uri().ends_with(std::path::MAIN_SEPARATOR), "FMI 3.0 passes a path: {}", b.resource_uri());
}

/// 300 steps of the bike with a pulse of knee torque: crank angle and speed after each.
fn drive(s: &mut FmuInstance, fmu: &Fmu) -> Vec<[f64; 2]> {
    let vr = |n: &str| fmu.info().find(n).unwrap().vr;
    let (torque, angle, speed, w0) = (vr("right_knee_extension_torque"), vr("crank_angle"), vr("crank_speed"), vr("initial_crank_speed"));
    s.setup_experiment(0.0, Some(1.5)).unwrap();
    s.set_real(&[w0], &[3.0]).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let (mut out, mut y) = (Vec::new(), [0.0; 2]);
    for k in 0..300 {
        s.set_real(&[torque], &[if k < 60 { 12.0 } else { 0.0 }]).unwrap();
        assert_eq!(s.do_step(k as f64 * 0.005, 0.005).unwrap(), Status::Ok);
        s.get_real(&[angle, speed], &mut y).unwrap();
        out.push(y);
    }
    s.terminate().unwrap();
    out
}

#[test]
fn fmi3_instances_step_as_fmi2_ones_bit_for_bit() {
    let (a, b) = (open(&fmu_dir()), open(&fmu3_dir()));
    let mut i2 = a.instantiate("two").unwrap();
    let mut i3 = b.instantiate("three").unwrap();
    assert!(matches!(i3, FmuInstance::V3(_)) && i3.types_platform().is_none());
    let (x, y) = (drive(&mut i2, &a), drive(&mut i3, &b));
    assert_eq!(x.len(), 300);
    assert_eq!(x, y);
    // A reset instance runs the same again.
    i3.reset().unwrap();
    assert_eq!(drive(&mut i3, &b), y);
}

#[test]
fn an_fmi3_call_that_fails_quotes_the_fmus_message() {
    let b = open(&fmu3_dir());
    let mut s = b.instantiate("bad").unwrap();
    let max = b.info().variables.iter().find(|v| v.max.is_some() && v.causality == fmi2_import::Causality::Parameter).unwrap().clone();
    let e = s.set_real(&[max.vr], &[max.max.unwrap() * 10.0 + 1.0]).unwrap_err().to_string();
    assert!(e.contains("fmi3SetFloat64 returned") && e.contains(&max.name), "{e}");
    assert!(!e.contains("fmi2"), "an FMI 2.0 name in an FMI 3.0 message: {e}");
}

#[test]
fn the_termination_request_of_an_fmi3_fmu_reads_as_fmi2s() {
    let fmu = Fmu::open(&common::fmu_dir().with_file_name("fmu-test3").join("feature_probe.fmu")).unwrap();
    let vr = |n: &str| fmu.info().find(n).unwrap().vr;
    let mut s = fmu.instantiate("probe").unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.set_real(&[vr("stop_at")], &[0.02]).unwrap();
    s.set_integer(&[vr("mode")], &[2]).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let mut mode = [0];
    s.get_integer(&[vr("mode_out")], &mut mode).unwrap();
    assert_eq!(mode, [2], "an Enumeration through fmi3GetInt64");
    assert_eq!(s.do_step(0.0, 0.01).unwrap(), Status::Ok);
    let e = s.do_step(0.01, 0.01).unwrap_err();
    assert!(matches!(e, Error::FmuCall { status: Status::Discard, function: "fmi3DoStep", .. }), "{e}");
    assert!(s.terminated().unwrap());
    assert!((s.last_successful_time().unwrap() - 0.02).abs() < 1e-12);
}

/// The FMI 3.0 bike with its modelDescription edited by `edit`.
fn edited(name: &str, edit: impl Fn(&str) -> String) -> (tempfile::TempDir, std::path::PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join(name);
    rezip(&fmu3_dir().join("fes_bike.fmu"), &p, |n, b| {
        if n == "modelDescription.xml" {
            edit_text(b, &edit)
        }
    });
    (d, p)
}

#[test]
fn fmi3_features_the_master_cannot_use_are_refused_naming_the_variable() {
    let cases: [(&str, Box<dyn Fn(&str) -> String>, &str); 5] = [
        ("array.fmu", Box::new(|x: &str| {
            // body_height's element, ended as an array instead of an empty element.
            let i = x.find("<Float64 name=\"body_height\"").unwrap();
            let j = i + x[i..].find("/>").unwrap();
            format!("{}><Dimension start=\"2\"/></Float64>{}", &x[..j], &x[j + 2..])
        }), "an array (Float64 with 1 <Dimension>)"),
        ("float32.fmu", Box::new(|x: &str| x.replacen("<Float64 name=\"body_height\"", "<Float32 name=\"body_height\"", 1)), "variable 'body_height' is a Float32"),
        ("clock.fmu", Box::new(|x: &str| x.replace("</ModelVariables>", "<Clock name=\"tick\" valueReference=\"4000\" causality=\"input\" variability=\"discrete\" intervalVariability=\"triggered\"/></ModelVariables>")), "variable 'tick' is a Clock"),
        ("structural.fmu", Box::new(|x: &str| x.replacen("causality=\"parameter\"", "causality=\"structuralParameter\"", 1)), "a structural parameter"),
        ("no-cs.fmu", Box::new(|x: &str| { let i = x.find("<CoSimulation").unwrap(); let j = i + x[i..].find("/>").unwrap() + 2; format!("{}{}", &x[..i], &x[j..]) }), "no <CoSimulation> element"),
    ];
    for (name, edit, want) in cases {
        let (_d, p) = edited(name, edit);
        let e = Fmu::open(&p).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::ModelDescription { .. }), "{name}: {msg}");
        assert!(msg.contains(want), "{name}: {msg}");
    }
}
