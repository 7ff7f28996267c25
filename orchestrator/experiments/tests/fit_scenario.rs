//! A scenario loads a fitted force-drop parameter file (`[parameter_files]`) into a
//! fes_muscle instance, and the muscle's force_drop output follows those coefficients
//! (eq. 2.6 at the recorded stimulus count X and mean burst pulse width Y).

// The core's test helpers (one copy for the three crates).
use crate::common;

use common::*;
use fescycle_experiments::fit as fd;
use std::path::Path;

/// Alternate bursts of 250 us and 350 us, 0.1 s each, with 0.1 s gaps (period 0.4 s).
const PW: &str = "time,pw\n0,250\n0.1,0\n0.2,350\n0.3,0\n";

fn scenario(extra: &str) -> String {
    format!(
        r#"
name = "force drop from a fitted parameter file"
[simulation]
stop_time = 3.0
step = 0.005
[instances]
muscle_right = "fes_muscle.fmu"
[parameter_files]
muscle_right = "force_drop_params.toml"
[parameters.muscle_right]
model = 2
{extra}
[[inputs]]
file = "pw.csv"
period = 0.4
interpolation = "hold"
columns = {{ pw = "muscle_right.pulse_width" }}
[record]
variables = ["muscle_right.stimulus_count", "muscle_right.mean_burst_pulse_width", "muscle_right.force_drop"]
"#
    )
}

/// Fit the shipped example with `fescycle fit force-drop`'s code into `dir`; the fit's
/// coefficients.
fn fitted_params(dir: &Path) -> [f64; 9] {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/isometric_example.csv");
    let o = fd::run_force_drop(&data, dir).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(o.params, dir.join("force_drop_params.toml"));
    o.fit.coefficients
}

/// (X, Y, force_drop) of each recorded row after the first stimulus.
fn run(dir: &Path, text: &str, monolithic: bool) -> Vec<(f64, f64, f64)> {
    let s = scenario_in(dir, "fd.toml", text).unwrap_or_else(|e| panic!("{e}"));
    let m = run_memory(&s, monolithic);
    let col = |n: &str| m.columns.iter().position(|c| c.name == n).unwrap();
    let (cx, cy, cf) = (col("muscle_right.stimulus_count"), col("muscle_right.mean_burst_pulse_width"), col("muscle_right.force_drop"));
    m.rows.iter().filter(|r| r[cx] > 0.0).map(|r| (r[cx], r[cy], r[cf])).collect()
}

#[test]
fn a_scenario_uses_the_coefficients_of_a_fitted_parameter_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = fitted_params(dir.path());
    std::fs::write(dir.path().join("pw.csv"), PW).unwrap();
    for monolithic in [false, true] {
        let rows = run(dir.path(), &scenario(""), monolithic);
        let (x, y, _) = *rows.last().unwrap();
        assert!(x >= 7.0, "bursts counted: {x}");
        assert!(y > 250.0 && y < 350.0, "mean burst pulse width {y}");
        let mut worst_default: f64 = 0.0;
        for &(x, y, f) in &rows {
            let expected = fd::evaluate(&p, x, y);
            assert!((f - expected).abs() <= 1e-9 * expected.abs().max(1e-3), "X {x}, Y {y}: {f} vs eq. 2.6 {expected}");
            worst_default = worst_default.max((f - fd::evaluate(&fd::TABLE_2_5, x, y)).abs());
        }
        // ...and not Table 2.5's (the FMU's defaults): the fit moved the surface.
        assert!(worst_default > 1e-3, "the output is indistinguishable from Table 2.5's: {worst_default}");
    }
}

#[test]
fn parameters_of_the_scenario_override_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = fitted_params(dir.path());
    std::fs::write(dir.path().join("pw.csv"), PW).unwrap();
    let rows = run(dir.path(), &scenario("fd_p00 = 0.5"), false);
    let mut q = p;
    q[0] = 0.5;
    for &(x, y, f) in &rows {
        assert!((f - fd::evaluate(&q, x, y)).abs() < 1e-9, "X {x}, Y {y}");
    }
}

#[test]
fn parameter_file_errors_name_the_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pw.csv"), PW).unwrap();
    // missing file: the scenario's entry
    let e = scenario_in(dir.path(), "fd.toml", &scenario("")).unwrap_err().to_string();
    assert!(e.contains("fd.toml:9: key `parameter_files.muscle_right`") && e.contains("cannot read the parameter file"), "{e}");
    assert!(e.contains("force_drop_params.toml"), "{e}");
    // an unknown variable in the file: the file, its line and the key
    std::fs::write(dir.path().join("force_drop_params.toml"), "# fitted\nfd_p00 = 0.01\nfd_p99 = 1.0\n").unwrap();
    let e = build_error(dir.path(), &scenario(""));
    assert!(e.contains("force_drop_params.toml:3: key `fd_p99`: unknown variable 'fd_p99' of instance 'muscle_right'"), "{e}");
    // a TOML error in the file
    std::fs::write(dir.path().join("force_drop_params.toml"), "fd_p00 = 0.01\nfd_p10 = \n").unwrap();
    let e = scenario_in(dir.path(), "fd.toml", &scenario("")).unwrap_err().to_string();
    assert!(e.contains("force_drop_params.toml:2"), "{e}");
    // a nested table is not a parameter value
    std::fs::write(dir.path().join("force_drop_params.toml"), "[muscle]\nfd_p00 = 0.01\n").unwrap();
    let e = scenario_in(dir.path(), "fd.toml", &scenario("")).unwrap_err().to_string();
    assert!(e.contains("force_drop_params.toml:1: key `muscle`") && e.contains("not a table"), "{e}");
    // an unknown instance
    let e = scenario_in(dir.path(), "fd.toml", &scenario("").replace("muscle_right = \"force", "muscle_left = \"force"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("key `parameter_files.muscle_left`: no instance 'muscle_left' in the scenario"), "{e}");
}
