//! Interactive stepping with external inputs ([`System::begin`], [`System::advance`],
//! [`System::set_external`], [`System::sample`]): a program in the loop drives an input step
//! by step exactly as an input table with the same values would, bit for bit; misuse is an
//! error naming the input.

#[allow(dead_code)]
use crate::common;
use common::*;
use fescycle::scenario::{Scenario, VarRef};
use fescycle::system::System;

/// Pulse widths (us) held from each time (s): times between communication points, so which
/// value holds at each point is unambiguous.
const PULSES: [(f64, f64); 6] = [(0.0, 0.0), (0.1025, 180.0), (0.4025, 320.0), (0.7025, 0.0), (1.0025, 250.0), (1.5025, 90.0)];

fn held(t: f64) -> f64 {
    PULSES.iter().rev().find(|(t0, _)| *t0 <= t).map(|p| p.1).unwrap_or(0.0)
}

/// The example scenario (2 s; it records every step) with muscle_right.pulse_width cut from
/// the controller.
fn base(dir: &std::path::Path) -> String {
    let text = example_text()
        .replace("[[connections]]\nfrom = \"controller.right_pulse_width\"\nto = \"muscle_right.pulse_width\"\n", "");
    assert!(!text.contains("to = \"muscle_right.pulse_width\""), "the example's connection layout changed");
    assert!(text.contains("step = 0.005") && text.contains("interval = 0.005"), "the example no longer records every step");
    let mut csv = String::from("time,pw\n");
    for (t, pw) in PULSES {
        csv.push_str(&format!("{t},{pw}\n"));
    }
    std::fs::write(dir.join("pulses.csv"), csv).unwrap();
    text
}

fn two_seconds(mut s: Scenario) -> Scenario {
    s.set_stop_time(2.0).unwrap();
    s
}

#[test]
fn an_external_input_drives_the_system_as_a_table_does() {
    let d = tempfile::tempdir().unwrap();
    let text = base(d.path());
    let table = format!("{text}\n[[inputs]]\nfile = \"pulses.csv\"\ninterpolation = \"hold\"\ncolumns = {{ pw = \"muscle_right.pulse_width\" }}\n");
    let reference = run_memory(&two_seconds(scenario_in(d.path(), "table.toml", &table).unwrap()), false);

    let mut s = two_seconds(scenario_in(d.path(), "external.toml", &text).unwrap());
    s.external.push(VarRef { instance: "muscle_right".into(), variable: "pulse_width".into(), at: Default::default() });
    let mut sys = System::build(&s, &opts(false)).unwrap();
    let k = sys.external_index("muscle_right.pulse_width").expect("declared");
    assert_eq!(sys.external_names().collect::<Vec<_>>(), ["muscle_right.pulse_width"]);
    sys.begin().unwrap();
    let mut rows = vec![sys.sample().to_vec()];
    let mut times = vec![sys.now()];
    while !sys.finished() {
        sys.set_external(k, held(sys.now())).unwrap();
        assert_eq!(sys.advance(1).unwrap(), 1);
        rows.push(sys.sample().to_vec());
        times.push(sys.now());
    }
    assert_eq!(times, reference.times);
    assert_eq!(rows.len(), reference.rows.len());
    for (i, (a, b)) in rows.iter().zip(&reference.rows).enumerate() {
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "row {i} at t = {} differs", times[i]);
    }
    // the pulses reached the muscle: its torque moved
    let tq = sys.column_index("muscle_right.knee_extension_torque").unwrap();
    assert!(rows.iter().any(|r| r[tq] != rows[0][tq]));
    // past the stop time nothing more is taken; after a reset the same run again
    assert_eq!(sys.advance(10).unwrap(), 0);
    sys.reset().unwrap();
    sys.begin().unwrap();
    let mut again = vec![sys.sample().to_vec()];
    while !sys.finished() {
        sys.set_external(k, held(sys.now())).unwrap();
        sys.advance(1).unwrap();
        again.push(sys.sample().to_vec());
    }
    assert_eq!(again, rows);
}

#[test]
fn external_inputs_are_checked() {
    let d = tempfile::tempdir().unwrap();
    let text = base(d.path());
    let s = scenario_in(d.path(), "external.toml", &text).unwrap();
    let with = |name: &str| {
        let mut s = s.clone();
        let (i, v) = name.split_once('.').unwrap();
        s.external.push(VarRef { instance: i.into(), variable: v.into(), at: Default::default() });
        System::build(&s, &opts(false)).err().map(|e| e.to_string())
    };
    assert!(with("muscle_left.pulse_width").unwrap().contains("muscle_left.pulse_width is already driven by controller.left_pulse_width"));
    assert!(with("bike.crank_speed").unwrap().contains("an external input must be an input"));
    assert!(with("bike.clutch_commnd").unwrap().contains("clutch_commnd"));
    assert!(with("muscle_right.pulse_width").is_none());
    let mut s2 = s.clone();
    s2.external.push(VarRef { instance: "muscle_right".into(), variable: "pulse_width".into(), at: Default::default() });
    let mut sys = System::build(&s2, &opts(false)).unwrap();
    assert!(sys.set_external(0, f64::NAN).unwrap_err().to_string().contains("muscle_right.pulse_width = NaN: a value must be finite"));
    assert!(sys.set_external(3, 1.0).unwrap_err().to_string().contains("no external input 3 (the system has 1)"));
}
