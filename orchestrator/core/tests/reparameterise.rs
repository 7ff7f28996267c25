//! [`System::reparameterise`]: a system built once and given other parameter values (fmi2Reset
//! plus the new values) runs exactly as a system built afresh with those values, on the FMU
//! path and the monolithic path; parameters left out fall back to their start values; a bad
//! value is refused with the message a build gives and leaves the system as it was.

#[allow(dead_code)]
use crate::common;
use fescycle::TomlFile;
use common::*;
use fescycle::scenario::Scenario;
use fescycle::values::{Override, ParamValue, VarRef};
use fescycle::system::{RunControl, System};

fn example() -> Scenario {
    let mut s = Scenario::from_file(&example_path()).unwrap();
    s.set_stop_time(3.0).unwrap();
    s
}

fn with(s: &Scenario, extra: &[(&str, &str, ParamValue)]) -> Vec<Override> {
    let at = s.parameters.first().map(|d| d.at.clone()).unwrap_or_default();
    let extra: Vec<Override> = extra
        .iter()
        .map(|(inst, var, v)| Override::new(VarRef { instance: inst.to_string(), variable: var.to_string(), at: at.clone() }, v.clone()))
        .collect();
    s.parameters_with(&extra)
}

fn run(sys: &mut System) -> Memory {
    let mut m = Memory::default();
    sys.run(&mut [&mut m], RunControl::default()).unwrap_or_else(|e| panic!("{e}"));
    m
}

fn fresh(s: &Scenario, params: &[Override], monolithic: bool) -> Memory {
    let mut s = s.clone();
    s.parameters = params.to_vec();
    run(&mut System::build(&s, &opts(monolithic)).unwrap())
}

#[test]
fn a_reparameterised_system_runs_as_one_built_afresh() {
    let s = example();
    let a = with(&s, &[("bike", "gear_ratio", ParamValue::Real(0.6, None)), ("controller", "push_end", ParamValue::Real(140.0, Some("deg".into())))]);
    let b = with(&s, &[("bike", "gear_ratio", ParamValue::Real(1.1, None)), ("bike", "flywheel_mass", ParamValue::Real(3.5, None))]);
    for monolithic in [false, true] {
        let mut s0 = s.clone();
        s0.parameters = a.clone();
        let mut sys = System::build(&s0, &opts(monolithic)).unwrap();
        let ra = run(&mut sys);
        assert_eq!(ra.rows, fresh(&s, &a, monolithic).rows);
        sys.reparameterise(&b).unwrap();
        let rb = run(&mut sys);
        // b leaves push_end out: it is back at its start value, as in a fresh build with b
        assert_eq!(rb.rows, fresh(&s, &b, monolithic).rows, "monolithic {monolithic}");
        assert_ne!(rb.rows, ra.rows);
        sys.reparameterise(&a).unwrap();
        assert_eq!(run(&mut sys).rows, ra.rows);
        assert_eq!(sys.scenario().parameters.len(), a.len());

        // a bad value: the build's message, and the system still runs its previous values
        let bad = with(&s, &[("bike", "gear_ratio", ParamValue::Real(-2.0, None))]);
        let mut sb = s.clone();
        sb.parameters = bad.clone();
        let built = System::build(&sb, &opts(monolithic)).err().map(|e| e.to_string());
        let e = sys.reparameterise(&bad).unwrap_err().to_string();
        assert_eq!(Some(e.clone()), built);
        assert!(e.contains("gear_ratio") && e.contains("outside the declared range"), "{e}");
        sys.reset().unwrap();
        assert_eq!(run(&mut sys).rows, ra.rows);
    }
}
