//! Shared set-up of the conformance harness: where the packaged FMUs are, loading them with
//! the `fmi` crate, and each FMU's standard case (a parameter that changes an output, inputs
//! to drive it with).
//!
//! The FMUs are found in `$FES_FMU_DIR`, else `<workspace>/target/fmu` (where
//! `cargo xtask package` writes them). A missing FMU fails the test with that instruction.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use std::path::PathBuf;

/// Directory holding the packaged `.fmu` files.
pub fn fmu_dir() -> PathBuf {
    std::env::var_os("FES_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("target").join("fmu"))
}

/// Path of a packaged FMU; panics with what to do when it is missing.
pub fn fmu_path(id: &str) -> PathBuf {
    let p = fmu_dir().join(format!("{id}.fmu"));
    assert!(p.exists(), "{} is missing: run `cargo xtask package` (or `cargo xtask test`) first", p.display());
    p
}

/// Load (unzip, parse) an FMU with the `fmi` crate.
pub fn load(id: &str) -> Fmi2Import {
    let p = fmu_path(id);
    fmi::import::from_path::<Fmi2Import>(&p).unwrap_or_else(|e| panic!("the fmi crate cannot import {}: {e}", p.display()))
}

/// Value reference of a variable by name.
pub fn vr(import: &Fmi2Import, name: &str) -> u32 {
    use fmi::traits::FmiImport;
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable '{name}' in the modelDescription"))
        .value_reference
}

/// A scalar value for a standard case.
#[derive(Clone, Copy, Debug)]
pub enum Val {
    R(f64),
    I(i32),
    B(bool),
}

/// What the harness needs to know of one FMU beyond its modelDescription.
pub struct Case {
    pub id: &'static str,
    /// A parameter and two values of it that give different values of `observed`.
    pub parameter: (&'static str, Val, Val),
    /// Inputs held constant while stepping.
    pub inputs: &'static [(&'static str, Val)],
    /// A Real output that the parameter changes.
    pub observed: &'static str,
    /// Simulated time of the standard run.
    pub stop: f64,
}

pub const RPM: f64 = std::f64::consts::PI / 30.0;

/// The standard case of each FMU.
pub fn case(id: &str) -> Case {
    match id {
        "fes_bike" => Case {
            id: "fes_bike",
            parameter: ("initial_crank_angle", Val::R(110.0 * std::f64::consts::PI / 180.0), Val::R(200.0 * std::f64::consts::PI / 180.0)),
            inputs: &[("right_knee_extension_torque", Val::R(10.0)), ("clutch_command", Val::B(false))],
            observed: "crank_angle",
            stop: 1.0,
        },
        "fes_muscle" => Case {
            id: "fes_muscle",
            parameter: ("pulse_width_max", Val::R(500.0), Val::R(150.0)),
            inputs: &[("pulse_width", Val::R(300.0)), ("knee_angle", Val::R(1.0)), ("hip_angle", Val::R(1.2))],
            observed: "knee_extension_torque",
            stop: 1.0,
        },
        "fes_controller" => Case {
            id: "fes_controller",
            parameter: ("cadence_reference", Val::R(35.0 * RPM), Val::R(50.0 * RPM)),
            inputs: &[("crank_angle", Val::R(1.0)), ("crank_speed", Val::R(30.0 * RPM))],
            observed: "cadence_error",
            stop: 1.0,
        },
        other => panic!("no standard case for {other}"),
    }
}

/// Set a value by name.
pub fn set(inst: &mut InstanceCS, import: &Fmi2Import, name: &str, v: Val) -> Result<(), fmi::fmi2::Fmi2Error> {
    let r = vr(import, name);
    match v {
        Val::R(x) => inst.set_real(&[r], &[x]).map(|_| ()),
        Val::I(x) => inst.set_integer(&[r], &[x]).map(|_| ()),
        Val::B(x) => inst.set_boolean(&[r], &[x as i32]).map(|_| ()),
    }
}

/// Set the case's inputs.
pub fn set_inputs(inst: &mut InstanceCS, import: &Fmi2Import, c: &Case) {
    for (n, v) in c.inputs {
        set(inst, import, n, *v).unwrap_or_else(|e| panic!("set input {n}: {e}"));
    }
}

/// Initialise an instance just instantiated (or reset) with the case: the experiment from
/// 0 s, the case's parameter at `param`, Initialization Mode with the inputs set, then exit.
pub fn initialise(inst: &mut InstanceCS, import: &Fmi2Import, c: &Case, param: Val) {
    inst.setup_experiment(None, 0.0, None).expect("setupExperiment");
    set(inst, import, c.parameter.0, param).expect("set parameter");
    inst.enter_initialization_mode().expect("enterInitializationMode");
    set_inputs(inst, import, c);
    inst.exit_initialization_mode().expect("exitInitializationMode");
}

/// Resident set size of this process in kB (Linux `/proc/self/statm`, 4 kB pages).
pub fn rss_kb() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm")
        .expect("/proc/self/statm: the resident set size is read the Linux way, not supported on this platform");
    let pages: u64 = s.split_whitespace().nth(1).and_then(|x| x.parse().ok()).expect("statm format");
    pages * 4
}
