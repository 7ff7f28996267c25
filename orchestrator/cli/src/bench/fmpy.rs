//! `fes_bike` alone with its recorded inputs through FMPy's `simulate_fmu`, in a Python
//! process, beside our master's replay of the same inputs.

use super::tool;
use fescycle::fmi2_import::{ModelInfo, VarType};
use fescycle::scenario::ParamValue;
use fescycle::Result;
use fescycle_experiments::bench::{Replay, Timing, BIKE_OUTPUTS};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Times `fmpy.simulate_fmu` in one Python process; prints one JSON line.
const FMPY_SCRIPT: &str = r#"
import json, sys, time
import fmpy
from fmpy import read_model_description, extract, simulate_fmu
from fmpy.util import read_csv
fmu, csv, t0, stop, step, repeat = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
start_values, outputs = json.loads(sys.argv[7]), json.loads(sys.argv[8])
md = read_model_description(fmu)
unzipped = extract(fmu)
inputs = read_csv(csv)
runs = []
for _ in range(repeat):
    t = time.perf_counter()
    r = simulate_fmu(unzipped, model_description=md, fmi_type='CoSimulation', start_time=t0, stop_time=stop,
                     step_size=step, output_interval=step, input=inputs, output=outputs,
                     start_values=dict(start_values))
    runs.append(time.perf_counter() - t)
print(json.dumps({"fmpy_version": fmpy.__version__, "python": sys.version.split()[0], "runs_s": runs,
                  "rows": int(len(r)), "final": {n: float(r[n][-1]) for n in outputs}}))
"#;

/// The Python to use for FMPy, and why none when none: `explicit` (`--python`), else
/// `$FES_PYTHON`, else the workspace's `.venv/bin/python` (`cargo xtask test` creates it),
/// else `python3` on the `PATH`; the first that imports `fmpy`.
fn find_python(explicit: Option<&Path>) -> std::result::Result<PathBuf, String> {
    let mut tried = Vec::new();
    let mut candidates: Vec<PathBuf> = Vec::new();
    if let Some(p) = explicit {
        candidates.push(p.to_path_buf());
    } else {
        if let Some(p) = std::env::var_os("FES_PYTHON").filter(|p| !p.is_empty()) {
            candidates.push(PathBuf::from(p));
        }
        candidates.push(fescycle::paths::workspace_root().join(".venv/bin/python"));
        candidates.push(PathBuf::from("python3"));
    }
    for c in candidates {
        let ok = Command::new(&c)
            .args(["-c", "import fmpy"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if ok {
            return Ok(c);
        }
        tried.push(c.display().to_string());
    }
    Err(format!("no Python with FMPy found (tried {}; pass --python or set FES_PYTHON)", tried.join(", ")))
}

/// A parameter value in the variable's declared unit, as JSON (for FMPy's `start_values`).
fn declared_value(info: &ModelInfo, variable: &str, v: &ParamValue) -> Option<Value> {
    let var = info.find(variable)?;
    let real = matches!(var.ty, VarType::Real);
    let conv = |x: f64, u: &str| info.to_declared_unit(var, x, u).ok();
    Some(match v {
        ParamValue::Real(x, None) => json!(x),
        ParamValue::Real(x, Some(u)) => json!(conv(*x, u)?),
        ParamValue::Integer(k) if real => json!(*k as f64),
        ParamValue::Integer(k) => json!(k),
        ParamValue::Boolean(b) => json!(b),
        ParamValue::Text(s) => match fescycle::scenario::parse_quantity(s) {
            Some((x, None)) => json!(x),
            Some((x, Some(u))) => json!(conv(x, &u)?),
            // An item's name (`clutch_type = "electromagnetic"`): FMPy takes the Integer.
            None if matches!(var.ty, VarType::Integer) => json!(var.item(s)?),
            None => json!(s),
        },
    })
}

/// FMPy's timed runs of one replay: its report (`python`, versions, rows, timing, the final
/// values of `outputs`) and the timing.
fn run(python: &Path, replay: &Replay, outputs: &[&str], repeat: usize) -> Result<(Value, Timing)> {
    let model = replay.scenario.models().into_iter().next().map(|m| m.1).unwrap_or_default();
    let info = fescycle::linked::linked_model_info(&model)
        .ok_or_else(|| tool(format!("{} is not one of the linked models", replay.fmu.display())))?;
    let mut start = Vec::new();
    for p in &replay.params {
        let v = declared_value(&info, &p.target.variable, &p.value)
            .ok_or_else(|| tool(format!("cannot convert {} for FMPy", p.target)))?;
        start.push(json!([p.target.variable, v]));
    }
    let sc = &replay.scenario;
    let o = Command::new(python)
        .arg("-c")
        .arg(FMPY_SCRIPT)
        .arg(&replay.fmu)
        .arg(&replay.csv)
        .arg(format!("{}", sc.start_time))
        .arg(format!("{}", sc.stop_time))
        .arg(format!("{}", sc.step))
        .arg(repeat.to_string())
        .arg(Value::Array(start).to_string())
        .arg(json!(outputs).to_string())
        .output()
        .map_err(|e| tool(format!("cannot run {}: {e}", python.display())))?;
    if !o.status.success() {
        return Err(tool(format!(
            "FMPy ({}) failed on {}: {}",
            python.display(),
            replay.fmu.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout.lines().rev().find(|l| l.starts_with('{')).unwrap_or("");
    let r: Value = serde_json::from_str(line).map_err(|e| tool(format!("FMPy printed no result ({e}): {stdout}")))?;
    let runs: Vec<f64> = r["runs_s"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    let timing = Timing::new(runs);
    let steps = sc.steps;
    let report = json!({
        "python": python.display().to_string(),
        "fmpy_version": r["fmpy_version"],
        "python_version": r["python"],
        "rows": r["rows"],
        "timing": timing.json(steps, steps as f64 * sc.step),
        "final": r["final"],
    });
    Ok((report, timing))
}

/// The Python with FMPy to use, or (in `Err`) why there is none: `--no-fmpy`, or no Python
/// that imports FMPy.
pub fn python(explicit: Option<&Path>, no_fmpy: bool) -> std::result::Result<PathBuf, String> {
    if no_fmpy {
        return Err("--no-fmpy".into());
    }
    find_python(explicit)
}

/// Run the bike's replay through FMPy (`repeat` timed calls) and add to `single` (the
/// report's `single_fmu`) `fmpy` (null when skipped, with `fmpy_skipped` saying why: `--no-fmpy`
/// or no Python with FMPy), `fmpy_over_ours` and `fmpy_vs_ours_abs_diff_crank_angle`. A Python
/// that imports FMPy and then fails is an error.
pub fn compare(bike: &Replay, python: &std::result::Result<PathBuf, String>, repeat: usize, single: &mut Value) -> Result<()> {
    single["fmpy"] = Value::Null;
    let python = match python {
        Ok(p) => p,
        Err(why) => {
            single["fmpy_skipped"] = json!(why);
            return Ok(());
        }
    };
    let (report, ft) = run(python, bike, &BIKE_OUTPUTS, repeat)?;
    let fa = report["final"]["crank_angle"].as_f64().unwrap_or(f64::NAN);
    single["fmpy"] = report;
    single["fmpy_over_ours"] = json!(ft.median_s / bike.timing.median_s);
    single["fmpy_vs_ours_abs_diff_crank_angle"] = json!((fa - bike.final_values[0]).abs());
    Ok(())
}

/// Every instance's replay through FMPy: `fmpy` (its timing) and `fmpy_over_ours` added to
/// each entry of `per_instance` (the report's `per_instance_alone`); nothing when FMPy is
/// skipped (the bike's entry says why).
pub fn compare_each(replays: &[(String, Replay)], python: &std::result::Result<PathBuf, String>, repeat: usize, per_instance: &mut Value) -> Result<()> {
    let Ok(python) = python else { return Ok(()) };
    for (name, r) in replays {
        let (report, ft) = run(python, r, &[], repeat)?;
        per_instance[name]["fmpy"] = report;
        per_instance[name]["fmpy_over_ours"] = json!(ft.median_s / r.timing.median_s);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_values_for_fmpy_are_in_the_declared_types() {
        let info = fescycle::linked::linked_model_info("fes_bike").unwrap();
        let text = |s: &str| ParamValue::Text(s.into());
        // FMPy's start_values take an Integer as a number, not an item's name.
        let rigid = info.find("clutch_model").and_then(|v| v.item("rigid")).unwrap();
        assert_eq!(declared_value(&info, "clutch_model", &text("rigid")), Some(json!(rigid)));
        assert_eq!(declared_value(&info, "clutch_model", &text("no such item")), None);
        assert_eq!(declared_value(&info, "initial_crank_angle", &text("90 deg")), Some(json!(std::f64::consts::FRAC_PI_2)));
    }
}
