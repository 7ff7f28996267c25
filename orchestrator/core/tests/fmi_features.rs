//! FMI 2.0 features the thesis's FMUs do not use, through the test FMU `feature_probe`
//! (tests/feature-probe, built with the same glue): enumerations with their items, String
//! parameters, inputs and recorded outputs, a declared type with a unit, settable start
//! values of states, input tables with repeated times and held discrete inputs, the
//! terminate request, initial values exchanged in Initialization Mode (also around a loop,
//! and the error when it does not settle), the nanosecond time grid, and the
//! needsExecutionTool warning. `tests/python/test_feature_probe.py` compares the same runs
//! with FMPy.

use crate::common;
use crate::rezip;

use fescycle::TomlFile;
use common::{scenario_in, test_fmu_dir, Memory};
use fescycle::run::{run, RunOptions};
use fescycle::scenario::Scenario;
use fescycle::system::{BuildOptions, RunControl, System};
use std::path::Path;

/// The table and the one-probe scenario (tests/feature-probe/scenario, shared with the FMPy
/// test): mode grow, gravity in the declared type's unit, the state x started at 2,
/// termination requested at 1.25 s.
const INPUTS: &str = include_str!("../../../tests/feature-probe/scenario/inputs.csv");
const PROBE: &str = include_str!("../../../tests/feature-probe/scenario/probe.toml");

fn opts() -> BuildOptions {
    BuildOptions { fmu_dir: test_fmu_dir(), monolithic: false, metrics: false }
}

fn scenario(dir: &Path, text: &str) -> Scenario {
    std::fs::write(dir.join("inputs.csv"), INPUTS).unwrap();
    scenario_in(dir, "probe.toml", text).unwrap_or_else(|e| panic!("{e}"))
}

fn run_memory(s: &Scenario) -> Memory {
    let mut sys = System::build(s, &opts()).unwrap_or_else(|e| panic!("{e}"));
    let mut m = Memory::default();
    sys.run(&mut [&mut m], RunControl::default()).unwrap_or_else(|e| panic!("{e}"));
    m
}

fn error_of(dir: &Path, text: &str) -> String {
    std::fs::write(dir.join("inputs.csv"), INPUTS).unwrap();
    let s = match scenario_in(dir, "probe.toml", text) {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match System::build(&s, &opts()).and_then(|mut sys| sys.initialize()) {
        Ok(()) => panic!("expected an error for\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The table's values at `t` as the master applies them: u linear with a step at 0.5,
/// level, enabled and command held (the later row from a repeated time on).
fn table_at(t: f64) -> (f64, i32, bool, &'static str) {
    let eps = 1e-9;
    if t < 0.5 - eps {
        (2.0 * t, 0, true, "idle")
    } else if t < 1.0 - eps {
        (2.0 + 2.0 * (t - 0.5), 5, false, "run")
    } else {
        (3.0, 7, false, "stop")
    }
}

#[test]
fn every_feature_follows_its_closed_form_and_the_terminate_request_ends_the_run() {
    let d = tempfile::tempdir().unwrap();
    let m = run_memory(&scenario(d.path(), PROBE));
    // Rows at 0, 0.1, ..., 1.2 and the last one at the step that reached stop_at = 1.25.
    assert_eq!(m.times.len(), 14, "{:?}", m.times);
    assert!((m.times[13] - 1.3).abs() < 1e-12);
    let names: Vec<&str> = m.columns.iter().map(|c| c.name.as_str()).collect();
    let col = |n: &str| names.iter().position(|c| *c == format!("p.{n}")).unwrap();
    for (k, (&t, row)) in m.times.iter().zip(&m.rows).enumerate() {
        let x = 2.0 * (0.5 * t).exp();
        assert!((row[col("x")] - x).abs() < 1e-12 * x, "x at t = {t}: {} vs {x}", row[col("x")]);
        assert!((row[col("velocity")] + 9.0 * t).abs() < 1e-12, "velocity in m/s2 units at t = {t}");
        // Outputs at t_k follow the inputs held over the step from t_{k-1} (at t = 0, the
        // table's values applied in Initialization Mode).
        let (u, level, enabled, command) = table_at(if k == 0 { 0.0 } else { m.times[k - 1] });
        assert!((row[col("y")] - (2.0 * u + x)).abs() < 1e-12 * (1.0 + x), "y at t = {t}");
        assert_eq!(row[col("level_out")], level as f64, "level held at t = {t}");
        assert_eq!(row[col("enabled_out")], enabled as i32 as f64, "enabled held at t = {t}");
        assert_eq!(m.texts[k], [format!("P:{command}")], "echo at t = {t}");
        assert!(row[col("echo")].is_nan(), "String columns are NaN among the numbers");
        assert_eq!(row[col("mode_out")], 2.0, "mode = \"grow\" is item 2");
        assert_eq!(row[col("steps")], k as f64);
    }

    // Through run(): the CSV keeps the last row, the summary says who ended the run.
    let out = d.path().join("out");
    let r = run(&scenario(d.path(), PROBE), &RunOptions { out_dir: out.clone(), build: opts() }, None, &()).unwrap();
    assert_eq!(r.summary.status, "terminated by the FMU");
    let t = r.summary.terminated_by.as_ref().unwrap();
    assert_eq!((t.instance.as_str(), (t.time * 1e9).round() / 1e9), ("p", 1.3));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let last = csv.lines().last().unwrap();
    assert!(last.starts_with("1.3,") && last.contains(",P:stop,"), "{last}");
    assert_eq!(csv.lines().count(), 15);
}

#[test]
fn enumeration_values_by_item_name_or_value() {
    let d = tempfile::tempdir().unwrap();
    let by_value = run_memory(&scenario(d.path(), &PROBE.replace("mode = \"grow\"", "mode = 2")));
    let by_name = run_memory(&scenario(d.path(), PROBE));
    assert_eq!(format!("{:?}", by_value.rows), format!("{:?}", by_name.rows));
    let e = error_of(d.path(), &PROBE.replace("mode = \"grow\"", "mode = \"shrink\""));
    assert!(e.contains("key `parameters.p.mode`") && e.contains("\"shrink\" is not an item of its enumeration (decay = 1, grow = 2)"), "{e}");
    let e = error_of(d.path(), &PROBE.replace("mode = \"grow\"", "mode = 3"));
    assert!(e.contains("3 is not the value of an item of its enumeration (decay = 1, grow = 2)"), "{e}");
}

#[test]
fn the_unit_of_a_declared_type_applies() {
    let d = tempfile::tempdir().unwrap();
    let e = error_of(d.path(), &PROBE.replace("\"-9.0 m/s2\"", "\"-9.0 m/s\""));
    assert!(e.contains("bad unit 'm/s' for p.gravity: its unit is 'm/s2'"), "{e}");
}

#[test]
fn start_values_of_states_are_settable_calculated_outputs_are_not() {
    let d = tempfile::tempdir().unwrap();
    let m = run_memory(&scenario(d.path(), &PROBE.replace("x = 2.0", "x = 3.0\nvelocity = \"1.5 m/s\"")));
    assert_eq!(m.rows[0][0], 3.0);
    assert_eq!(m.rows[0][1], 1.5);
    let e = error_of(d.path(), &PROBE.replace("x = 2.0", "y = 1.0"));
    assert!(e.contains("p.y is a continuous output variable: [parameters] sets parameters"), "{e}");
}

#[test]
fn strings_cannot_be_connected_to_numbers_and_text_columns_take_no_unit() {
    let d = tempfile::tempdir().unwrap();
    let two = TWO.replace("from = \"a.y\"\nto = \"b.u\"", "from = \"a.echo\"\nto = \"b.u\"");
    let e = error_of(d.path(), &two);
    assert!(e.contains("type mismatch: a.echo is String but b.u is Real"), "{e}");
    let e = error_of(d.path(), &PROBE.replace("command = \"p.command\" }", "command = \"p.command\" }\nunits = { command = \"s\" }"));
    assert!(e.contains("drives the String input p.command, which has no unit"), "{e}");
}

/// Two probes: a.y -> b.u (y depends on u in Initialization Mode), b.level_out -> a.level,
/// a.echo -> b.command.
const TWO: &str = r#"
name = "two probes"
[simulation]
stop_time = 0.3
step = 0.1
algorithm = "gauss-seidel"
[instances]
a = "feature_probe.fmu"
b = "feature_probe.fmu"
[parameters.a]
x = 1.0
label = "A"
[parameters.b]
x = 0.5
label = "B"
[[inputs]]
file = "inputs.csv"
columns = { u = "a.u", level = "b.level" }
[[connections]]
from = "a.y"
to = "b.u"
[[connections]]
from = "b.level_out"
to = "a.level"
[[connections]]
from = "a.echo"
to = "b.command"
[record]
variables = ["a.y", "b.y", "a.level_out", "b.echo"]
"#;

#[test]
fn initial_values_are_exchanged_in_initialization_mode_under_both_algorithms() {
    let d = tempfile::tempdir().unwrap();
    for algorithm in ["gauss-seidel", "jacobi"] {
        let text = TWO.replace("algorithm = \"gauss-seidel\"", &format!("algorithm = \"{algorithm}\""));
        let m = run_memory(&scenario(d.path(), &text));
        let r = &m.rows[0];
        // a.y = 2 u_a + x_a = 2 * 0 + 1; b.y = 2 a.y + x_b: b saw a's initial output.
        assert_eq!((r[0], r[1]), (1.0, 2.0 * 1.0 + 0.5), "{algorithm}: the t = 0 row is consistent");
        assert_eq!(m.texts[0], ["B:A:idle"], "{algorithm}: Strings are exchanged too");
        assert_eq!(r[2], 0.0, "{algorithm}");
    }
    // Without the exchange b starts from its input's start value (0), as FMPy's simulate_ssp.
    let zero = TWO.replace("step = 0.1", "step = 0.1\ninitialization = \"zero-inputs\"");
    let m = run_memory(&scenario(d.path(), &zero));
    assert_eq!(m.rows[0][1], 0.5);
    assert_eq!(m.texts[0], ["B:idle"]);
}

#[test]
fn an_initial_loop_that_does_not_settle_is_an_error_naming_the_values() {
    let d = tempfile::tempdir().unwrap();
    // a.level_out = b.level_out + 1 and b.level_out = a.level_out + 1: no fixed point.
    let text = TWO
        .replace("columns = { u = \"a.u\", level = \"b.level\" }", "columns = { u = \"a.u\" }")
        .replace("[[connections]]\nfrom = \"a.echo\"", "[[connections]]\nfrom = \"a.level_out\"\nto = \"b.level\"\n\n[[connections]]\nfrom = \"a.echo\"")
        .replace("label = \"A\"", "label = \"A\"\noffset = 1")
        .replace("label = \"B\"", "label = \"B\"\noffset = 1");
    let e = error_of(d.path(), &text);
    assert!(e.starts_with("initialisation did not converge in 100 rounds of exchanging initial values; still changing: "), "{e}");
    assert!(e.contains("a.level_out") && e.contains("b.level_out"), "{e}");
    // With offset 0 the same loop settles at once.
    let m = run_memory(&scenario(d.path(), &text.replace("offset = 1", "offset = 0")));
    assert_eq!(m.rows[0][2], 0.0);
}

#[test]
fn the_thesis_systems_first_row_is_consistent_under_both_algorithms() {
    // The controller is initialised with the bike's initial crank speed (35 rpm, the
    // reference): no cadence error at t = 0, and the pulse it records is the one it sends.
    for algorithm in [fescycle::scenario::Algorithm::GaussSeidel, fescycle::scenario::Algorithm::Jacobi] {
        let mut s = Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
        s.algorithm = algorithm;
        s.set_stop_time(0.01).unwrap();
        let m = common::run_memory(&s, false);
        let col = |n: &str| m.columns.iter().position(|c| c.name == n).unwrap();
        let r = &m.rows[0];
        assert_eq!(r[col("controller.cadence_error")], 0.0, "{algorithm:?}");
        assert!((r[col("bike.crank_speed")] - 35.0 * std::f64::consts::PI / 30.0).abs() < 1e-12);
        assert!(r[col("controller.right_pulse_width")] > 0.0, "{algorithm:?}: the push law stimulates at 110 deg");
    }
}

#[test]
fn the_nanosecond_time_grid_is_libcosims_clock() {
    let d = tempfile::tempdir().unwrap();
    let step_count = run_memory(&scenario(d.path(), PROBE));
    let ns = run_memory(&scenario(d.path(), &PROBE.replace("step = 0.1", "step = 0.1\ntime_grid = \"nanoseconds\"")));
    for (k, (&a, &b)) in step_count.times.iter().zip(&ns.times).enumerate().take(13) {
        assert_eq!(a, k as f64 * 0.1);
        assert_eq!(b, (k as i64 * 100_000_000) as f64 / 1e9);
    }
    assert_ne!(step_count.times[3], ns.times[3], "3 * 0.1 != 0.3 in floating point");
    let e = scenario_in(d.path(), "probe.toml", &PROBE.replace("stop_time = 2.0\nstep = 0.1", "stop_time = 0.002000001\nstep = 0.0010000005\ntime_grid = \"nanoseconds\""))
        .unwrap_err()
        .to_string();
    assert!(e.contains("a nanosecond time grid needs a step and a start time in whole nanoseconds"), "{e}");
}

#[test]
fn an_fmu_that_needs_its_execution_tool_gets_a_warning() {
    let d = tempfile::tempdir().unwrap();
    // A copy of the probe whose modelDescription says needsExecutionTool="true".
    let copy = d.path().join("feature_probe.fmu");
    rezip::rezip(&test_fmu_dir().join("feature_probe.fmu"), &copy, |name, bytes| {
        if name == "modelDescription.xml" {
            rezip::edit_text(bytes, |x| x.replace("needsExecutionTool=\"false\"", "needsExecutionTool=\"true\""));
        }
    });
    // The scenario's own directory is searched first.
    let r = run(&scenario(d.path(), PROBE), &RunOptions { out_dir: d.path().join("out"), build: opts() }, None, &()).unwrap();
    assert!(
        r.summary.warnings.iter().any(|w| w.starts_with("p: its model feature_probe declares needsExecutionTool=\"true\"")),
        "{:?}",
        r.summary.warnings
    );
}
