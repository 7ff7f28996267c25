//! Each class of bad scenario (and bad FMU) gives its own message: file, line, key, and what
//! is wrong, naming the variable and the value.

#![allow(clippy::result_large_err)]
use crate::common;
use crate::rezip;
use common::*;
use std::path::Path;

/// 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("no line with {needle:?}")) + 1
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn unknown_key_with_file_and_line() {
    let d = tmp();
    let text = example_text().replace("step = 0.005 ", "step = 0.005\nsteps = 3 ");
    let line = line_of(&text, "steps = 3");
    let e = build_error(d.path(), &text);
    let file = d.path().join("t.toml");
    assert!(
        e.starts_with(&format!("{}:{line}: key `simulation.steps`: unknown key: unknown field `steps`", file.display())),
        "{e}"
    );
}

#[test]
fn unknown_key_in_a_parameter_free_table() {
    let d = tmp();
    let text = example_text().replace("from_time = 2.0", "from_time = 2.0\nto_time = 3.0");
    let line = line_of(&text, "to_time");
    let e = build_error(d.path(), &text);
    assert!(e.contains(&format!("t.toml:{line}: key `metrics.to_time`: unknown key")), "{e}");
}

#[test]
fn bad_unit() {
    let d = tmp();
    let text = example_text().replace("initial_crank_angle = \"110 deg\"", "initial_crank_angle = \"110 kg\"");
    let line = line_of(&text, "110 kg");
    let e = build_error(d.path(), &text);
    assert!(
        e.ends_with(&format!(
            "t.toml:{line}: key `parameters.bike.initial_crank_angle`: bad unit 'kg' for bike.initial_crank_angle: its unit is 'rad'; accepted: 'rad', 'deg'"
        )),
        "{e}"
    );
}

#[test]
fn unit_conversion_through_the_model_description() {
    // "35 rpm" and "110 deg" arrive in SI: read them back from the initialised instances.
    let d = tmp();
    let text = example_text()
        .replace("variables = [\n", "variables = [\n    \"bike.initial_crank_angle\",\n    \"controller.cadence_reference\",\n");
    let mut s = scenario_in(d.path(), "t.toml", &text).unwrap();
    s.set_stop_time(0.01).unwrap();
    let m = run_memory(&s, false);
    assert!((m.rows[0][0] - 110f64.to_radians()).abs() < 1e-12, "{}", m.rows[0][0]);
    assert!((m.rows[0][1] - 35.0 * std::f64::consts::PI / 30.0).abs() < 1e-12, "{}", m.rows[0][1]);
}

#[test]
fn bad_value_type() {
    let d = tmp();
    let text = example_text().replace("reference_mode = \"cadence\" ", "reference_mode = 2.5 ");
    let e = build_error(d.path(), &text);
    assert!(e.contains("key `parameters.controller.reference_mode`: bad value for controller.reference_mode: the variable is an Integer; 2.5 is not an integer"), "{e}");
    let text = example_text().replace("flywheel_enabled = true", "flywheel_enabled = 1");
    let e = build_error(d.path(), &text);
    assert!(e.contains("bad value for bike.flywheel_enabled: the variable is a Boolean; write true or false, not 1"), "{e}");
    let text = example_text().replace("flywheel_mass = 5.0", "flywheel_mass = \"heavy\"");
    let e = build_error(d.path(), &text);
    assert!(e.contains("bad value for bike.flywheel_mass: \"heavy\" is not a number or \"<number> <unit>\" (accepted units: 'kg')"), "{e}");
}

#[test]
fn unknown_instance() {
    let d = tmp();
    let text = example_text().replace("to = \"muscle_left.pulse_width\"", "to = \"muscle_middle.pulse_width\"");
    let line = line_of(&text, "muscle_middle");
    let e = build_error(d.path(), &text);
    assert!(
        e.ends_with(&format!("t.toml:{line}: key `connections[1].to`: no instance 'muscle_middle' in the scenario (its instances: controller, muscle_right, muscle_left, bike)")),
        "{e}"
    );
}

#[test]
fn unknown_variable() {
    let d = tmp();
    let text = example_text().replace("\"bike.crank_speed\",", "\"bike.crank_sped\",");
    let line = line_of(&text, "crank_sped");
    let e = build_error(d.path(), &text);
    assert!(
        e.ends_with(&format!("t.toml:{line}: key `record.variables[1]`: unknown variable 'crank_sped' of instance 'bike' (fes_bike); did you mean 'crank_speed'?")),
        "{e}"
    );
    let text = example_text().replace("gear_ratio = 0.83", "gear_ration = 0.83");
    let e = build_error(d.path(), &text);
    assert!(e.contains("key `parameters.bike.gear_ration`: unknown variable 'gear_ration' of instance 'bike' (fes_bike); did you mean 'gear_ratio'?"), "{e}");
}

#[test]
fn type_mismatch_in_a_connection() {
    let d = tmp();
    let text = example_text().replace("from = \"controller.right_pulse_width\"", "from = \"controller.clutch_command\"");
    let line = line_of(&text, "to = \"muscle_right.pulse_width\"");
    let e = build_error(d.path(), &text);
    assert!(
        e.ends_with(&format!("t.toml:{line}: key `connections[0].to`: type mismatch: controller.clutch_command is Boolean but muscle_right.pulse_width is Real (a connection needs the same base type on both ends)")),
        "{e}"
    );
}

#[test]
fn connection_into_an_output() {
    let d = tmp();
    let text = example_text().replace("to = \"muscle_right.pulse_width\"", "to = \"muscle_right.applied_pulse_width\"");
    let e = build_error(d.path(), &text);
    assert!(e.contains("key `connections[0].to`: muscle_right.applied_pulse_width is an output: a connection must end at an input"), "{e}");
}

#[test]
fn input_driven_twice() {
    let d = tmp();
    let text = example_text().replace("to = \"muscle_left.pulse_width\"", "to = \"muscle_right.pulse_width\"");
    let e = build_error(d.path(), &text);
    assert!(e.contains("muscle_right.pulse_width is already driven by controller.right_pulse_width"), "{e}");
}

#[test]
fn setting_an_output_as_a_parameter() {
    let d = tmp();
    let text = example_text().replace("gear_ratio = 0.83", "gear_ratio = 0.83\ncrank_speed = 1.0");
    let e = build_error(d.path(), &text);
    assert!(e.contains("key `parameters.bike.crank_speed`: bike.crank_speed is a continuous output variable: [parameters] sets parameters, start values of inputs, and start values of variables with initial=\"exact\" or \"approx\" (such as states)"), "{e}");
}

#[test]
fn missing_fmu_file() {
    let d = tmp();
    let text = example_text().replace("bike = \"fes_bike.fmu\"", "bike = \"fes_bicycle.fmu\"");
    let line = line_of(&text, "fes_bicycle");
    let e = build_error(d.path(), &text);
    assert!(e.starts_with(&format!("{}:{line}: key `instances.bike`: FMU file not found: 'fes_bicycle.fmu' (looked for {} and {})",
        d.path().join("t.toml").display(), d.path().join("fes_bicycle.fmu").display(), fmu_dir().join("fes_bicycle.fmu").display())), "{e}");
    assert!(e.ends_with("run `cargo xtask package` to build the FMUs, or pass --fmu-dir / set FES_FMU_DIR"), "{e}");
}

#[test]
fn bad_zip() {
    let d = tmp();
    std::fs::write(d.path().join("fes_bike.fmu"), b"PK\x03\x04 definitely not a zip").unwrap();
    // The file next to the scenario wins over the FMU directory.
    let e = build_error(d.path(), &example_text());
    assert_eq!(
        e,
        format!(
            "{}: not a readable FMU: the file is not a valid zip archive (invalid Zip archive: Could not find EOCD)",
            d.path().join("fes_bike.fmu").display()
        )
    );
}

/// A copy of a packaged FMU with `edit` applied to its modelDescription and `binary` (when
/// given) as the shared library.
fn doctored_fmu(dir: &Path, name: &str, edit: impl Fn(String) -> String, binary: Option<Vec<u8>>) {
    rezip::rezip(&fmu_dir().join(name), &dir.join(name), |fname, bytes| {
        if fname == "modelDescription.xml" {
            rezip::edit_text(bytes, |x| edit(x.to_string()));
        }
        if let (true, Some(b)) = (fname.ends_with(".so"), &binary) {
            bytes.clone_from(b);
        }
    });
}

#[test]
fn guid_mismatch() {
    let d = tmp();
    doctored_fmu(d.path(), "fes_bike.fmu", |x| x.replace("guid=\"{6f1c2a1e", "guid=\"{00000000"), None);
    let e = build_error(d.path(), &example_text());
    assert!(e.starts_with(&format!("{}: GUID mismatch: fmi2Instantiate of 'bike' rejected the modelDescription's GUID {{00000000", d.path().join("fes_bike.fmu").display())), "{e}");
    // The FMU's own log line is quoted.
    assert!(e.contains("the FMU logged:\n    [fmi2Error] logStatusError: fmi2Instantiate: GUID {00000000"), "{e}");
}

#[test]
fn missing_symbol() {
    // A real shared library that is not an FMU: the C library this test runs with.
    let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
    let libc = maps
        .lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .find(|p| p.contains("/libc.so") || p.contains("/libc-"))
        .expect("libc is mapped");
    let d = tmp();
    doctored_fmu(d.path(), "fes_bike.fmu", |x| x, Some(std::fs::read(libc).unwrap()));
    let e = build_error(d.path(), &example_text());
    assert!(
        e.starts_with(&format!(
            "{}: the shared library `binaries/linux64/fes_bike.so` does not export `fmi2GetVersion`, which an FMI 2.0 Co-Simulation FMU must provide",
            d.path().join("fes_bike.fmu").display()
        )),
        "{e}"
    );
}

#[test]
fn unreadable_model_description() {
    let d = tmp();
    doctored_fmu(d.path(), "fes_bike.fmu", |x| x.replace("<ModelVariables>", "<ModelVariables><oops"), None);
    let e = build_error(d.path(), &example_text());
    assert!(e.starts_with(&format!("{}: cannot read its modelDescription.xml: not a readable FMI 2.0 modelDescription", d.path().join("fes_bike.fmu").display())), "{e}");
}

#[test]
fn failed_fmu_call_quotes_the_fmu_log() {
    let d = tmp();
    // Inside crank_x's declared range, but the leg cannot reach the pedal: the FMU says so.
    let text = example_text().replace("flywheel_mass = 5.0", "flywheel_mass = 5.0\ncrank_x = 0.80");
    let e = build_error(d.path(), &text);
    // The first output read in Initialization Mode computes the geometry and fails.
    assert!(e.starts_with("instance 'bike': fmi2GetReal returned fmi2Error; the FMU logged:\n    [fmi2Error] logStatusError: fmi2GetReal: the outputs cannot be computed from the values set so far:"), "{e}");
    assert!(e.contains("crank_x") && e.contains("unreachable"), "{e}");
}

#[test]
fn a_parameter_outside_its_declared_range_is_refused_before_instantiation() {
    let d = tmp();
    let text = example_text().replace("flywheel_mass = 5.0", "flywheel_mass = -5.0");
    let e = build_error(d.path(), &text);
    assert!(e.contains("t.toml:") && e.contains("key `parameters.bike.flywheel_mass`"), "{e}");
    assert!(e.contains("-5 kg is outside the declared range [0.001, 1000] kg"), "{e}");
}

#[test]
fn monolithic_path_gives_the_same_fmu_call_errors() {
    let d = tmp();
    let text = example_text().replace("flywheel_mass = 5.0", "flywheel_mass = 5.0\ncrank_x = 0.80");
    let s = scenario_in(d.path(), "t.toml", &text).unwrap();
    let e = fescycle::system::System::build(&s, &opts(true)).and_then(|mut x| x.initialize()).unwrap_err().to_string();
    assert_eq!(e, build_error(d.path(), &text));
}

#[test]
fn input_table_errors() {
    let d = tmp();
    std::fs::write(d.path().join("load.csv"), "time,torque\n0,0\n1,2\n0.5,3\n").unwrap();
    let text = example_text().replace(
        "[record]",
        "[[inputs]]\nfile = \"load.csv\"\ncolumns = { torque = \"bike.load_torque\" }\n\n[record]",
    );
    let e = build_error(d.path(), &text);
    assert!(e.contains("input table") && e.contains("load.csv: line 4: column 'time' must not decrease (0.5 after 1; a repeated value writes a step)"), "{e}");
    let e = build_error(d.path(), &text.replace("torque = \"bike", "torq = \"bike"));
    assert!(e.contains("load.csv: no column 'torq' (columns: time, torque)"), "{e}");
}
