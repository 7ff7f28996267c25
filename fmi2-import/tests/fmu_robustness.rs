//! Every value the project's FMUs accept is safe (issue 13): driven through the packaged FMUs
//! (C ABI), no call crashes, hangs or returns a non-finite output behind `fmi2OK`.
//!
//! - the findings of the adversarial review, each reproduced: parameters that used to abort
//!   the importer, hang `fmi2DoStep` or make NaN outputs with `fmi2OK`, an over-long step,
//!   time that could not advance;
//! - a property test: every Real parameter of every FMU at the edges of its declared range
//!   (and inside it: subnormal, tiny, midpoint), every Real input at extreme values of both
//!   signs, each case initialised and stepped in a thread of its own with a time limit.

use fmi2_import::{Causality, Fmu, FmuInstance, Slave, Status, VarType};
use crate::common;
use common::fmu_dir;
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};


fn open(id: &str) -> Arc<Fmu> {
    Fmu::open(&fmu_dir().join(format!("{id}.fmu"))).unwrap()
}

/// How a case ended.
#[derive(Debug, PartialEq)]
enum End {
    /// Every call succeeded and every output stayed finite.
    Ran,
    /// A call returned fmi2Error (with the FMU's message): the value was refused.
    Refused(String),
}

/// Set `reals`, initialise, step `steps` times by `h` with the inputs `inputs` held, reading
/// every Real output after each call; a non-finite output behind a successful call panics.
fn case(s: &mut FmuInstance, reals: &[(u32, f64)], inputs: &[(u32, f64)], h: f64, steps: usize) -> End {
    let info = s.fmu().info().clone();
    let outputs: Vec<(u32, String)> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| (v.vr, v.name.clone()))
        .collect();
    let vrs: Vec<u32> = outputs.iter().map(|o| o.0).collect();
    let mut out = vec![0.0; vrs.len()];
    let check = |s: &mut FmuInstance, out: &mut [f64], when: &str| {
        s.get_real(&vrs, out).unwrap();
        for (x, (_, name)) in out.iter().zip(&outputs) {
            assert!(x.is_finite(), "{} after {when}: output {name} = {x} behind a successful call", info.model_identifier);
        }
    };
    let refused = |e: fmi2_import::Error| End::Refused(e.to_string());
    if let Err(e) = s.setup_experiment(0.0, None) {
        return refused(e);
    }
    for &(vr, x) in reals.iter().chain(inputs) {
        if let Err(e) = s.set_real(&[vr], &[x]) {
            return refused(e);
        }
    }
    if let Err(e) = s.enter_initialization_mode().and_then(|_| s.exit_initialization_mode()) {
        return refused(e);
    }
    check(s, &mut out, "fmi2ExitInitializationMode");
    for k in 0..steps {
        for &(vr, x) in inputs {
            if let Err(e) = s.set_real(&[vr], &[x]) {
                return refused(e);
            }
        }
        match s.do_step(k as f64 * h, h) {
            Ok(_) => check(s, &mut out, "fmi2DoStep"),
            Err(e) => return refused(e),
        }
    }
    End::Ran
}

/// Run a case in a thread of its own, failing the test if it takes longer than `limit`.
fn timed(fmu: &Arc<Fmu>, label: String, reals: Vec<(u32, f64)>, inputs: Vec<(u32, f64)>, h: f64, steps: usize) -> End {
    let (tx, rx) = mpsc::channel();
    let f = fmu.clone();
    let l = label.clone();
    std::thread::spawn(move || {
        let mut s = f.instantiate("case").unwrap();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| case(&mut s, &reals, &inputs, h, steps)));
        let _ = tx.send(r.map_err(|p| p.downcast_ref::<String>().cloned().unwrap_or_else(|| format!("{l}: panicked"))));
    });
    match rx.recv_timeout(Duration::from_secs(10)) {
        Ok(Ok(end)) => end,
        Ok(Err(msg)) => panic!("{label}: {msg}"),
        Err(_) => panic!("{label}: no answer within 10 s (a hang)"),
    }
}

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.info().find(name).unwrap_or_else(|| panic!("{name}")).vr
}

fn refused_with(end: End, needle: &str) {
    match end {
        End::Refused(m) => assert!(m.contains(needle), "expected a refusal mentioning {needle:?}: {m}"),
        End::Ran => panic!("expected a refusal mentioning {needle:?}, the case ran"),
    }
}

// ----- the findings, one by one -----

#[test]
fn finding_1_a_tiny_internal_step_of_the_muscle_is_refused_not_an_abort() {
    let m = open("fes_muscle");
    for x in [1e-12, 1e-10] {
        let t = Instant::now();
        let end = timed(&m, format!("max_internal_step {x}"), vec![(vr(&m, "max_internal_step"), x)], vec![], 0.005, 1);
        refused_with(end, "max_internal_step");
        assert!(t.elapsed() < Duration::from_secs(2));
    }
}

#[test]
fn finding_5_a_tiny_controller_sample_period_is_refused_not_a_hang() {
    let c = open("fes_controller");
    for x in [1e-12, 5e-324, 1e-8] {
        refused_with(timed(&c, format!("sample_period {x}"), vec![(vr(&c, "sample_period"), x)], vec![], 0.005, 1), "sample_period");
    }
}

#[test]
fn finding_6_a_tiny_muscle_delay_is_refused_not_a_hang() {
    let m = open("fes_muscle");
    refused_with(timed(&m, "t_del 1e-12".into(), vec![(vr(&m, "t_del"), 1e-12)], vec![], 0.005, 1), "t_del");
    // 0 (no delay) and the smallest allowed delay run.
    for x in [0.0, 1e-3] {
        assert_eq!(timed(&m, format!("t_del {x}"), vec![(vr(&m, "t_del"), x)], vec![], 0.005, 20), End::Ran);
    }
}

#[test]
fn finding_7_an_enormous_communication_step_is_refused_quickly_by_every_fmu() {
    for id in ["fes_bike", "fes_muscle", "fes_controller"] {
        let f = open(id);
        let t = Instant::now();
        refused_with(timed(&f, format!("{id} h = 1e300"), vec![], vec![], 1e300, 1), "more than the 1000000");
        assert!(t.elapsed() < Duration::from_secs(2), "{id}");
    }
}

#[test]
fn finding_9_parameters_that_made_nan_outputs_are_refused() {
    let m = open("fes_muscle");
    for (name, x) in [("alpha", 1e200), ("t_fat", 1e-6), ("t_rec", 1e-300), ("rf_tau_ca", 5e-324), ("vs_tau_ca", 5e-324)] {
        refused_with(timed(&m, format!("{name} = {x}"), vec![(vr(&m, name), x)], vec![], 0.005, 1), name);
    }
}

#[test]
fn finding_10_a_start_time_where_steps_would_not_advance_time_is_an_error() {
    for id in ["fes_bike", "fes_muscle", "fes_controller"] {
        let f = open(id);
        let mut s = f.instantiate("late").unwrap();
        s.setup_experiment(1e20, None).unwrap();
        s.enter_initialization_mode().unwrap();
        s.exit_initialization_mode().unwrap();
        let e = s.do_step(1e20, 0.005).unwrap_err().to_string();
        assert!(e.contains("t + h == t"), "{id}: {e}");
    }
}

#[test]
fn a_tunable_parameter_out_of_range_mid_run_is_refused() {
    let c = open("fes_controller");
    let mut s = c.instantiate("c").unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    assert_eq!(s.do_step(0.0, 0.005).unwrap(), Status::Ok);
    let e = s.set_real(&[vr(&c, "cadence_reference")], &[1e300]).unwrap_err().to_string();
    assert!(e.contains("cadence_reference = 1e300 rad/s is invalid: allowed range [0, 100] rad/s"), "{e}");
}

// ----- the property test -----

/// Values to try for a variable declared in `[lo, hi]` (infinite bounds: none).
fn edge_values(lo: Option<f64>, hi: Option<f64>) -> Vec<f64> {
    let mut v = Vec::new();
    let (a, b) = (lo.unwrap_or(-1e300), hi.unwrap_or(1e300));
    v.extend([a, b, (a + b) / 2.0]);
    if a < b {
        v.push(f64::from_bits(if a >= 0.0 { a.to_bits() + 1 } else { a.to_bits() - 1 }).min(b)); // just above the minimum
        v.push(f64::from_bits(if b > 0.0 { b.to_bits() - 1 } else { b.to_bits() + 1 }).max(a)); // just below the maximum
    }
    for x in [0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e-6] {
        if x >= a && x <= b {
            v.push(x);
        }
    }
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

#[test]
fn every_real_parameter_and_input_of_every_fmu_is_safe_at_extreme_legal_values() {
    let mut cases = 0;
    let mut refused = 0;
    for id in ["fes_bike", "fes_muscle", "fes_controller"] {
        let f = open(id);
        let info = f.info().clone();
        for v in info.variables.iter().filter(|v| v.ty == VarType::Real) {
            let values = match v.causality {
                Causality::Parameter => edge_values(v.min, v.max),
                Causality::Input => vec![0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e6, -1e6, 1e300, -1e300],
                _ => continue,
            };
            for x in values {
                let label = format!("{id}.{} = {x:e}", v.name);
                let (reals, inputs) = if v.causality == Causality::Parameter { (vec![(v.vr, x)], vec![]) } else { (vec![], vec![(v.vr, x)]) };
                let t = Instant::now();
                let end = timed(&f, label.clone(), reals, inputs, 0.005, 40);
                assert!(t.elapsed() < Duration::from_secs(5), "{label}: took {:?}", t.elapsed());
                cases += 1;
                if let End::Refused(m) = &end {
                    refused += 1;
                    if std::env::var_os("FES_SHOW_REFUSED").is_some() {
                        eprintln!("refused {label}: {m}");
                    }
                }
            }
        }
    }
    eprintln!("{cases} cases, {refused} refused with fmi2Error, {} ran to the end with finite outputs", cases - refused);
    assert!(cases > 900, "{cases} cases");
    assert!(refused < cases / 2, "most legal values run: {refused} of {cases} refused");
}
