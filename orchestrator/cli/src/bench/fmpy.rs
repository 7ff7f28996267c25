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
            None => json!(s),
        },
    })
}

/// Run the bike's replay through FMPy (`repeat` timed calls) and add to `single` (the
/// report's `single_fmu`) `fmpy` (null when skipped, with `fmpy_skipped` saying why: `--no-fmpy`
/// or no Python with FMPy), `fmpy_over_ours` and `fmpy_vs_ours_abs_diff_crank_angle`. A Python
/// that imports FMPy and then fails is an error.
pub fn compare(bike: &Replay, python: Option<&Path>, no_fmpy: bool, repeat: usize, single: &mut Value) -> Result<()> {
    single["fmpy"] = Value::Null;
    if no_fmpy {
        single["fmpy_skipped"] = json!("--no-fmpy");
        return Ok(());
    }
    let python = match find_python(python) {
        Ok(p) => p,
        Err(why) => {
            single["fmpy_skipped"] = json!(why);
            return Ok(());
        }
    };
    let info = fescycle::linked::linked_model_info("fes_bike").expect("fes_bike is linked");
    let mut start = Vec::new();
    for p in &bike.params {
        let v = declared_value(&info, &p.target.variable, &p.value)
            .ok_or_else(|| tool(format!("cannot convert {} for FMPy", p.target)))?;
        start.push(json!([p.target.variable, v]));
    }
    let replay = &bike.scenario;
    let o = Command::new(&python)
        .arg("-c")
        .arg(FMPY_SCRIPT)
        .arg(&bike.fmu)
        .arg(&bike.csv)
        .arg(format!("{}", replay.start_time))
        .arg(format!("{}", replay.stop_time))
        .arg(format!("{}", replay.step))
        .arg(repeat.to_string())
        .arg(Value::Array(start).to_string())
        .arg(json!(BIKE_OUTPUTS).to_string())
        .output()
        .map_err(|e| tool(format!("cannot run {}: {e}", python.display())))?;
    if !o.status.success() {
        return Err(tool(format!(
            "FMPy ({}) failed on {}: {}",
            python.display(),
            bike.fmu.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout.lines().rev().find(|l| l.starts_with('{')).unwrap_or("");
    let r: Value = serde_json::from_str(line).map_err(|e| tool(format!("FMPy printed no result ({e}): {stdout}")))?;
    let runs: Vec<f64> = r["runs_s"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    let ft = Timing::new(runs);
    let fa = r["final"]["crank_angle"].as_f64().unwrap_or(f64::NAN);
    let steps = replay.steps;
    single["fmpy"] = json!({
        "python": python.display().to_string(),
        "fmpy_version": r["fmpy_version"],
        "python_version": r["python"],
        "rows": r["rows"],
        "timing": ft.json(steps, steps as f64 * replay.step),
        "final": r["final"],
    });
    single["fmpy_over_ours"] = json!(ft.median_s / bike.timing.median_s);
    single["fmpy_vs_ours_abs_diff_crank_angle"] = json!((fa - bike.final_values[0]).abs());
    Ok(())
}
