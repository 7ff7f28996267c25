//! Per-FMU conformance suite through the `fmi` crate (an importer we did not write).
//!
//! `suite!(module, "model_identifier")` generates the same tests for every packaged FMU;
//! adding an FMU is one line here and one standard case in `src/lib.rs`.

use conformance::{case, initialise, load, set, set_inputs, vr, Case, Val};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiStatus};

const H: f64 = 0.005;

/// Value references of every Real output.
fn real_outputs(import: &Fmi2Import) -> Vec<u32> {
    import
        .model_description()
        .get_model_variables()
        .filter(|v| v.causality == Causality::Output && matches!(v.elem, ScalarVariableElement::Real(_)))
        .map(|v| v.value_reference)
        .collect()
}

fn instantiate(import: &Fmi2Import, name: &str) -> InstanceCS {
    import.instantiate_cs(name, false, true).unwrap_or_else(|e| panic!("instantiate {name}: {e}"))
}

/// Instantiate, set the parameter value, initialise; inputs set.
fn ready(import: &Fmi2Import, c: &Case, name: &str, param: Val) -> InstanceCS {
    let mut inst = instantiate(import, name);
    initialise(&mut inst, import, c, param);
    inst
}

/// Step `n` steps from step index `k0`, returning every Real output after each step.
fn run(inst: &mut InstanceCS, outs: &[u32], k0: usize, n: usize) -> Vec<Vec<f64>> {
    let mut rows = Vec::with_capacity(n);
    for k in k0..k0 + n {
        inst.do_step(k as f64 * H, H, true).unwrap_or_else(|e| panic!("doStep at step {k}: {e}"));
        let mut row = vec![0.0; outs.len()];
        inst.get_real(outs, &mut row).expect("getReal");
        assert!(row.iter().all(|x| x.is_finite()), "non-finite output at step {k}: {row:?}");
        rows.push(row);
    }
    rows
}

fn get1(inst: &mut InstanceCS, r: u32) -> f64 {
    let mut v = [0.0];
    inst.get_real(&[r], &mut v).expect("getReal");
    v[0]
}

fn steps(c: &Case) -> usize {
    (c.stop / H).round() as usize
}

/// Every output read in Initialization Mode (after the parameter and the inputs are set)
/// equals its value right after fmi2ExitInitializationMode (FMI 2.0 section 4.2.4; issue 14).
fn outputs_in_initialization_mode_equal_those_after_exit(id: &str) {
    use fmi::schema::fmi2::ScalarVariableElement as E;
    let c = case(id);
    let import = load(id);
    let outputs = || import.model_description().get_model_variables().filter(|v| v.causality == Causality::Output);
    let reals: Vec<u32> = outputs().filter(|v| matches!(v.elem, E::Real(_))).map(|v| v.value_reference).collect();
    let ints: Vec<u32> = outputs().filter(|v| matches!(v.elem, E::Integer(_))).map(|v| v.value_reference).collect();
    let bools: Vec<u32> = outputs().filter(|v| matches!(v.elem, E::Boolean(_))).map(|v| v.value_reference).collect();
    let read = |inst: &mut InstanceCS| {
        let mut r = vec![0.0; reals.len()];
        let mut i = vec![0; ints.len()];
        let mut b = vec![0; bools.len()];
        inst.get_real(&reals, &mut r).expect("getReal");
        inst.get_integer(&ints, &mut i).expect("getInteger");
        inst.get_boolean(&bools, &mut b).expect("getBoolean");
        (r, i, b)
    };
    let mut inst = instantiate(&import, "init");
    inst.setup_experiment(None, 0.0, None).expect("setupExperiment");
    set(&mut inst, &import, c.parameter.0, c.parameter.2).expect("set parameter");
    inst.enter_initialization_mode().expect("enterInitializationMode");
    let before_inputs = read(&mut inst);
    set_inputs(&mut inst, &import, &c);
    let in_init = read(&mut inst);
    inst.exit_initialization_mode().expect("exitInitializationMode");
    let after = read(&mut inst);
    assert_eq!(in_init, after, "{id}: outputs in Initialization Mode differ from those after exit");
    assert!(in_init.0.iter().all(|x| x.is_finite()));
    // The values follow the inputs set so far: at least one output changed with them.
    if !c.inputs.is_empty() {
        assert_ne!(before_inputs, in_init, "{id}: setting the inputs in Initialization Mode changed no output");
    }
}

fn standard_case_runs(id: &str) {
    let c = case(id);
    let import = load(id);
    let outs = real_outputs(&import);
    assert!(!outs.is_empty());
    let mut inst = ready(&import, &c, "standard", c.parameter.1);
    let mut all = vec![0.0; outs.len()];
    inst.get_real(&outs, &mut all).expect("outputs readable right after exitInitializationMode");
    assert!(all.iter().all(|x| x.is_finite()));
    run(&mut inst, &outs, 0, steps(&c));
    assert_eq!(inst.last_successful_time().expect("lastSuccessfulTime"), steps(&c) as f64 * H);
    assert!(!inst.terminated().expect("terminated status"));
    inst.terminate().expect("terminate");
}

fn two_instances_are_independent(id: &str) {
    let c = case(id);
    let import = load(id);
    let outs = real_outputs(&import);
    let n = steps(&c);
    let solo = {
        let mut a = ready(&import, &c, "solo", c.parameter.1);
        run(&mut a, &outs, 0, n)
    };
    let mut a = ready(&import, &c, "a", c.parameter.1);
    let mut b = ready(&import, &c, "b", c.parameter.2);
    let mut ra = Vec::new();
    let mut rb = Vec::new();
    for k in 0..n {
        ra.extend(run(&mut a, &outs, k, 1));
        rb.extend(run(&mut b, &outs, k, 1));
    }
    assert_eq!(ra, solo, "instance a is affected by instance b");
    let obs = vr(&import, c.observed);
    let (xa, xb) = (get1(&mut a, obs), get1(&mut b, obs));
    assert!(
        (xa - xb).abs() > 1e-9 * (1.0 + xa.abs()),
        "{} = {xa} and {xb}: the parameter {} did not reach its instance",
        c.observed,
        c.parameter.0
    );
}

fn legal_call_sequence(id: &str) {
    let c = case(id);
    let import = load(id);
    let mut inst = instantiate(&import, "legal");
    assert_eq!(inst.get_version(), "2.0");
    assert_eq!(inst.get_types_platform(), "default");
    inst.set_debug_logging(true, &[]).expect("setDebugLogging all");
    inst.set_debug_logging(true, &["logEvents", "logStatusError"]).expect("setDebugLogging categories");
    inst.setup_experiment(Some(1e-6), 0.0, Some(c.stop)).expect("setupExperiment");
    inst.enter_initialization_mode().expect("enter");
    for (n, v) in c.inputs {
        set(&mut inst, &import, n, *v).expect("set input in initialisation mode");
    }
    inst.exit_initialization_mode().expect("exit");
    let outs = real_outputs(&import);
    run(&mut inst, &outs, 0, steps(&c));
    // stepping past the stop time declared in setupExperiment is an error
    assert!(matches!(inst.do_step(c.stop, H, true), Err(Fmi2Error::Error)));
    inst.reset().expect("reset");
    inst.setup_experiment(None, 0.0, None).expect("setupExperiment after reset");
    inst.enter_initialization_mode().expect("enter");
    inst.exit_initialization_mode().expect("exit");
    inst.do_step(0.0, H, true).expect("doStep after reset");
    inst.terminate().expect("terminate");
}

type Illegal = fn(&mut InstanceCS, &Fmi2Import, &Case) -> Result<(), Fmi2Error>;

fn initialised(inst: &mut InstanceCS) {
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
}

fn first_real_input(import: &Fmi2Import) -> u32 {
    import
        .model_description()
        .get_model_variables()
        .find(|v| v.causality == Causality::Input && matches!(v.elem, ScalarVariableElement::Real(_)))
        .expect("a Real input")
        .value_reference
}

const ILLEGAL: &[(&str, Illegal)] = &[
    ("doStep before initialisation", |i, _, _| i.do_step(0.0, H, true).map(|_| ())),
    ("getReal before initialisation", |i, m, _| i.get_real(&real_outputs(m)[..1], &mut [0.0]).map(|_| ())),
    ("exitInitializationMode without enter", |i, _, _| i.exit_initialization_mode().map(|_| ())),
    ("setupExperiment inside initialisation mode", |i, _, _| {
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.setup_experiment(None, 0.0, None).map(|_| ())
    }),
    ("enterInitializationMode twice", |i, _, _| {
        i.enter_initialization_mode().unwrap();
        i.enter_initialization_mode().map(|_| ())
    }),
    ("terminate before initialisation", |i, _, _| i.terminate().map(|_| ())),
    ("terminate twice", |i, _, _| {
        initialised(i);
        i.terminate().unwrap();
        i.terminate().map(|_| ())
    }),
    ("doStep after terminate", |i, _, _| {
        initialised(i);
        i.terminate().unwrap();
        i.do_step(0.0, H, true).map(|_| ())
    }),
    ("doStep not continuing the last step", |i, _, _| {
        initialised(i);
        i.do_step(0.0, H, true).unwrap();
        i.do_step(3.0 * H, H, true).map(|_| ())
    }),
    ("doStep with h = 0", |i, _, _| {
        initialised(i);
        i.do_step(0.0, 0.0, true).map(|_| ())
    }),
    ("doStep with h < 0", |i, _, _| {
        initialised(i);
        i.do_step(0.0, -H, true).map(|_| ())
    }),
    ("setReal of an output", |i, m, _| {
        initialised(i);
        i.set_real(&real_outputs(m)[..1], &[1.0]).map(|_| ())
    }),
    ("setReal of an unknown value reference", |i, _, _| i.set_real(&[987_654], &[1.0]).map(|_| ())),
    ("getReal of an unknown value reference", |i, _, _| {
        initialised(i);
        i.get_real(&[987_654], &mut [0.0]).map(|_| ())
    }),
    ("setReal NaN input", |i, m, _| i.set_real(&[first_real_input(m)], &[f64::NAN]).map(|_| ())),
    ("setReal +inf input", |i, m, _| i.set_real(&[first_real_input(m)], &[f64::INFINITY]).map(|_| ())),
    ("setReal -inf input", |i, m, _| i.set_real(&[first_real_input(m)], &[f64::NEG_INFINITY]).map(|_| ())),
    ("setDebugLogging unknown category", |i, _, _| i.set_debug_logging(true, &["noSuchCategory"]).map(|_| ())),
    ("cancelStep", |i, _, _| {
        initialised(i);
        i.cancel_step().map(|_| ())
    }),
    ("set a fixed parameter after initialisation", |i, m, c| {
        initialised(i);
        let fixed = m
            .model_description()
            .get_model_variables()
            .find(|v| {
                v.causality == Causality::Parameter
                    && v.variability.is_none_or(|x| x == fmi::schema::fmi2::Variability::Fixed)
                    && matches!(v.elem, ScalarVariableElement::Real(_))
            })
            .map(|v| v.value_reference);
        let _ = c;
        match fixed {
            Some(r) => i.set_real(&[r], &[1.0]).map(|_| ()),
            None => Err(Fmi2Error::Error),
        }
    }),
];

fn illegal_sequences_fail_cleanly(id: &str) {
    let c = case(id);
    let import = load(id);
    let outs = real_outputs(&import);
    for (what, f) in ILLEGAL {
        let mut inst = instantiate(&import, "illegal");
        let r = f(&mut inst, &import, &c);
        assert!(matches!(r, Err(Fmi2Error::Error)), "{id}: {what}: expected fmi2Error, got {r:?}");
        inst.reset().unwrap_or_else(|e| panic!("{id}: {what}: reset failed: {e}"));
        initialised(&mut inst);
        run(&mut inst, &outs, 0, 2);
    }
}

fn fmu_state_round_trip(id: &str) {
    let c = case(id);
    let import = load(id);
    let outs = real_outputs(&import);
    let n = steps(&c);
    let mut inst = ready(&import, &c, "state", c.parameter.1);
    run(&mut inst, &outs, 0, n / 2);
    let saved = inst.get_fmu_state().expect("getFMUstate");
    let bytes = inst.serialize_fmu_state(&saved).expect("serializeFMUstate");
    let first = run(&mut inst, &outs, n / 2, n - n / 2);
    assert_eq!(inst.set_fmu_state(&saved).ok().is_ok(), true, "setFMUstate");
    assert_eq!(run(&mut inst, &outs, n / 2, n - n / 2), first, "set FMU state: different trajectory");
    let restored = inst.deserialize_fmu_state(&bytes).expect("deSerializeFMUstate");
    assert_eq!(inst.set_fmu_state(&restored).ok().is_ok(), true, "setFMUstate");
    assert_eq!(run(&mut inst, &outs, n / 2, n - n / 2), first, "deserialized FMU state: different trajectory");
    // a state moves between instances of the same FMU
    let mut other = instantiate(&import, "other");
    let into_other = other.deserialize_fmu_state(&bytes).expect("deserialize in another instance");
    assert_eq!(other.set_fmu_state(&into_other).ok().is_ok(), true, "setFMUstate");
    assert_eq!(run(&mut other, &outs, n / 2, n - n / 2), first, "state in another instance");
    assert!(inst.deserialize_fmu_state(&bytes[..bytes.len() / 3]).is_err(), "truncated state accepted");
}

fn reset_and_rerun_identical(id: &str) {
    let c = case(id);
    let import = load(id);
    let outs = real_outputs(&import);
    let mut inst = ready(&import, &c, "rerun", c.parameter.1);
    let first = run(&mut inst, &outs, 0, steps(&c));
    inst.reset().expect("reset");
    initialise(&mut inst, &import, &c, c.parameter.1);
    assert_eq!(run(&mut inst, &outs, 0, steps(&c)), first);
}

macro_rules! suite {
    ($m:ident, $id:literal) => {
        mod $m {
            #[test]
            fn standard_case_runs() {
                super::standard_case_runs($id)
            }
            #[test]
            fn outputs_in_initialization_mode_equal_those_after_exit() {
                super::outputs_in_initialization_mode_equal_those_after_exit($id)
            }
            #[test]
            fn two_instances_are_independent() {
                super::two_instances_are_independent($id)
            }
            #[test]
            fn legal_call_sequence() {
                super::legal_call_sequence($id)
            }
            #[test]
            fn illegal_sequences_fail_cleanly() {
                super::illegal_sequences_fail_cleanly($id)
            }
            #[test]
            fn fmu_state_round_trip() {
                super::fmu_state_round_trip($id)
            }
            #[test]
            fn reset_and_rerun_identical() {
                super::reset_and_rerun_identical($id)
            }
        }
    };
}

suite!(bike, "fes_bike");
suite!(muscle, "fes_muscle");
suite!(controller, "fes_controller");
