//! How fast the co-simulation is, and what the FMI boundary costs (`fescycle bench`).
//!
//! Measured (all wall-clock, `std::time::Instant`; median and minimum of `--repeat` runs):
//!
//! - **FMUs**: `--seconds` of the scenario through the FMUs (FMI 2.0 CS calls through the C
//!   ABI), the system built once (unzip, `dlopen`, instantiate: reported as `build_s`) and
//!   reused between runs with `fmi2Reset`, each run = initialisation + every step, with no
//!   observer (the master still gathers the recorded row every `record.every` steps);
//! - **monolithic**: the same with the model crates linked directly (same master, no FMI);
//! - **FMUs with results**: as `fescycle run --no-figures` does (CSV streamed, metrics,
//!   summary), to show what writing results adds;
//! - the ratio FMU / monolithic and the **FMI overhead** `FMU time / monolithic time - 1`;
//!   steps per second, microseconds per step, the real-time factor (simulated s per wall s);
//! - **single FMU, FMPy vs ours**: `fes_bike` alone driven by the inputs it received in the
//!   scenario run (muscle torques, clutch command: recorded from the co-simulation and
//!   written to `bike_inputs.csv`), once by `fmpy.simulate_fmu` (FMPy's own master, the FMU
//!   pre-extracted, times from Python's `perf_counter` around the call, so interpreter start
//!   and imports are not counted, but each call instantiates the FMU) and once by our
//!   master (an input table, same step); the final crank angle of both is compared with
//!   each other and with the co-simulation's (the replay reproduces the bike's trajectory);
//! - **each instance alone** (`per_instance_alone`): every FMU replayed with its recorded
//!   inputs, to show where the step time goes;
//! - with `--long`, the **peak memory** (peak RSS, `ru_maxrss` from `wait4`) of a child
//!   `fescycle run --quiet --no-figures` of a `--long-seconds` (1200 s) version of the
//!   scenario, which streams its results instead of holding them.
//!
//! Results: a table on stdout and `<out>/bench.json`.

use fescycle::observe::{Column, LastSample, Observer};
use fescycle::paths;
use fescycle::run::{run_system, RunOptions};
use fescycle::scenario::{Override, ParamValue, Scenario, VarRef};
use fescycle::system::{BuildOptions, RunControl, System};
use fescycle::{Error, Result};
use fmi2_import::ModelInfo;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to measure (the `fescycle bench` options).
#[derive(Debug, Clone)]
pub struct Options {
    /// A scenario file or shipped scenario name [default: ch4.5.2 when shipped, else example].
    pub scenario: Option<String>,
    /// Simulated seconds per timed run.
    pub seconds: f64,
    /// Timed runs per path (median and minimum are reported).
    pub repeat: usize,
    /// Output directory for bench.json and the recorded inputs.
    pub out: PathBuf,
    /// Directory holding the .fmu files [default: see [`fescycle::paths::fmu_dir`]].
    pub fmu_dir: Option<PathBuf>,
    /// Also measure the peak memory of a long run (a child `fescycle run`).
    pub long: bool,
    /// Simulated seconds of the long run.
    pub long_seconds: f64,
    /// Python with FMPy [default: `$FES_PYTHON`, else the workspace's `.venv` (which
    /// `cargo xtask test` creates), else `python3` on the `PATH`].
    pub python: Option<PathBuf>,
    /// Skip the FMPy comparison.
    pub no_fmpy: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            scenario: None,
            seconds: 10.0,
            repeat: 5,
            out: PathBuf::from("results/bench"),
            fmu_dir: None,
            long: false,
            long_seconds: 1200.0,
            python: None,
            no_fmpy: false,
        }
    }
}

/// Timing statistics of repeated runs.
#[derive(Clone, Debug)]
pub struct Timing {
    pub runs_s: Vec<f64>,
    pub median_s: f64,
    pub min_s: f64,
}

impl Timing {
    pub fn new(runs_s: Vec<f64>) -> Timing {
        let mut v = runs_s.clone();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median_s = if n == 0 {
            f64::NAN
        } else if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Timing { runs_s, median_s, min_s: v.first().copied().unwrap_or(f64::NAN) }
    }

    fn json(&self, steps: u64, seconds: f64) -> Value {
        json!({
            "runs_s": self.runs_s,
            "median_s": self.median_s,
            "min_s": self.min_s,
            "steps_per_s": steps as f64 / self.median_s,
            "us_per_step": 1e6 * self.median_s / steps as f64,
            "real_time_factor": seconds / self.median_s,
        })
    }
}

/// Run a built system `repeat` times (reset between runs), no observers.
fn time_runs(system: &mut System, repeat: usize) -> Result<Timing> {
    let mut runs = Vec::with_capacity(repeat);
    for k in 0..repeat {
        if k > 0 {
            system.reset()?;
        }
        let t = Instant::now();
        let mut none: [&mut dyn Observer; 0] = [];
        system.run(&mut none, RunControl::default())?;
        runs.push(t.elapsed().as_secs_f64());
    }
    Ok(Timing::new(runs))
}

/// Keeps every sample (the short input recording only).
#[derive(Default)]
struct Rows {
    columns: Vec<Column>,
    rows: Vec<Vec<f64>>,
}

impl Observer for Rows {
    fn start(&mut self, columns: &[Column]) -> Result<()> {
        self.columns = columns.to_vec();
        Ok(())
    }
    fn sample(&mut self, _t: f64, values: &[f64]) -> Result<()> {
        self.rows.push(values.to_vec());
        Ok(())
    }
}

fn var(instance: &str, variable: &str) -> VarRef {
    VarRef { instance: instance.into(), variable: variable.into(), at: Default::default() }
}

/// The default scenario: the chapter 4.5.2 one when shipped, else the example.
pub fn default_scenario() -> String {
    if paths::scenarios_dir().join("ch4.5.2.toml").is_file() {
        "ch4.5.2".into()
    } else {
        "example".into()
    }
}

/// A parameter value in the variable's declared unit, as JSON (for FMPy's `start_values`).
fn declared_value(info: &ModelInfo, variable: &str, v: &ParamValue) -> Option<Value> {
    let var = info.find(variable)?;
    let real = matches!(var.ty, fmi2_import::VarType::Real);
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
        candidates.push(paths::workspace_root().join(".venv/bin/python"));
        candidates.push(PathBuf::from("python3"));
    }
    for c in candidates {
        let ok = std::process::Command::new(&c)
            .args(["-c", "import fmpy"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if ok {
            return Ok(c);
        }
        tried.push(c.display().to_string());
    }
    Err(format!("no Python with FMPy found (tried {}; pass --python or set FES_PYTHON)", tried.join(", ")))
}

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

fn tool(message: impl Into<String>) -> Error {
    Error::Tool { what: "bench", message: message.into() }
}

/// A copy of the scenario file with another stop time, written to `dest`: relative input
/// table files and FMUs found next to the original become absolute paths.
fn long_scenario(original: &Path, stop_time: f64, dest: &Path) -> Result<()> {
    let text = std::fs::read_to_string(original).map_err(|e| Error::io(original, "read the scenario", e))?;
    let mut doc: toml::Table = text
        .parse()
        .map_err(|e| Error::Data { message: format!("{}: not TOML: {e}", original.display()) })?;
    let dir = original.parent().unwrap_or(Path::new("."));
    let sim = doc
        .entry("simulation")
        .or_insert_with(|| toml::Value::Table(Default::default()))
        .as_table_mut()
        .ok_or_else(|| Error::Data { message: format!("{}: key `simulation` is not a table", original.display()) })?;
    sim.insert("stop_time".into(), toml::Value::Float(stop_time));
    let absolute = |v: &mut toml::Value, must_exist: bool| {
        if let Some(s) = v.as_str() {
            let p = Path::new(s);
            if p.is_relative() && (!must_exist || dir.join(p).is_file()) {
                *v = toml::Value::String(dir.join(p).display().to_string());
            }
        }
    };
    if let Some(inst) = doc.get_mut("instances").and_then(|v| v.as_table_mut()) {
        for (_, v) in inst.iter_mut() {
            absolute(v, true);
        }
    }
    if let Some(inputs) = doc.get_mut("inputs").and_then(|v| v.as_array_mut()) {
        for t in inputs.iter_mut().filter_map(|t| t.as_table_mut()) {
            if let Some(f) = t.get_mut("file") {
                absolute(f, false);
            }
        }
    }
    let out = toml::to_string(&doc).map_err(|e| tool(format!("cannot write the long scenario: {e}")))?;
    std::fs::write(dest, out).map_err(|e| Error::io(dest, "write the long scenario", e))
}

/// The `fescycle` binary for the child run: this executable when it is `fescycle`, else the
/// one built next to it.
fn fescycle_exe() -> Result<PathBuf> {
    let me = std::env::current_exe().map_err(|e| tool(format!("cannot find this executable: {e}")))?;
    if me.file_stem().is_some_and(|s| s == "fescycle") {
        return Ok(me);
    }
    for dir in me.ancestors().skip(1).take(3) {
        let c = dir.join("fescycle");
        if c.is_file() {
            return Ok(c);
        }
    }
    Err(tool(format!("no `fescycle` binary near {} (build it: cargo build -p fescycle-cli)", me.display())))
}

/// Run a child and wait for it with `wait4`, returning (exit ok, peak RSS in bytes, wall s).
fn run_child_peak_rss(cmd: &mut std::process::Command) -> Result<(bool, u64, f64)> {
    let t = Instant::now();
    let child = cmd.spawn().map_err(|e| tool(format!("cannot start {cmd:?}: {e}")))?;
    let pid = child.id() as libc::pid_t;
    let mut status: libc::c_int = 0;
    // SAFETY: rusage is plain data, zero-initialised; wait4 fills it for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    let wall = t.elapsed().as_secs_f64();
    if r != pid {
        return Err(tool(format!("wait4 failed: {}", std::io::Error::last_os_error())));
    }
    let ok = libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0;
    // Linux reports ru_maxrss in kilobytes.
    Ok((ok, usage.ru_maxrss as u64 * 1024, wall))
}

/// Run the benchmark; returns the JSON written to `<out>/bench.json`.
pub fn bench(args: &Options) -> Result<Value> {
    if args.repeat == 0 {
        return Err(tool("--repeat must be at least 1"));
    }
    let name = args.scenario.clone().unwrap_or_else(default_scenario);
    let path = paths::find_scenario(&name)?;
    let mut scenario = Scenario::from_file(&path)?;
    scenario.set_stop_time(scenario.start_time + args.seconds)?;
    let seconds = scenario.steps as f64 * scenario.step;
    let steps = scenario.steps;
    let fmu_dir = paths::fmu_dir(args.fmu_dir.as_deref());
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, "create the output directory", e))?;
    let build = |monolithic: bool, metrics: bool| BuildOptions { fmu_dir: fmu_dir.clone(), monolithic, metrics };

    // 1. FMUs and monolithic, no observers.
    let t = Instant::now();
    let mut fmu_sys = System::build(&scenario, &build(false, false))?;
    let build_s = t.elapsed().as_secs_f64();
    let fmu = time_runs(&mut fmu_sys, args.repeat)?;
    drop(fmu_sys);
    let mut mono_sys = System::build(&scenario, &build(true, false))?;
    let mono = time_runs(&mut mono_sys, args.repeat)?;
    drop(mono_sys);

    // 2. FMUs with results (CSV, metrics, summary), as `fescycle run --no-figures`.
    let mut full_sys = System::build(&scenario, &build(false, true))?;
    let opts = RunOptions { out_dir: args.out.join("run"), build: build(false, true) };
    let mut full = Vec::new();
    for k in 0..args.repeat {
        if k > 0 {
            full_sys.reset()?;
        }
        let t = Instant::now();
        run_system(&mut full_sys, &opts, None, &())?;
        full.push(t.elapsed().as_secs_f64());
    }
    drop(full_sys);
    let full = Timing::new(full);

    // 3. The bike alone with its recorded inputs: ours and FMPy's; every instance alone.
    let single = single_bike(args, &scenario, &fmu_dir)?;
    let instances = per_instance(args, &scenario, &fmu_dir)?;

    // 4. Peak memory of a long run.
    let long = if args.long { Some(long_run(args, &path, &fmu_dir)?) } else { None };

    let ratio = fmu.median_s / mono.median_s;
    let report = json!({
        "scenario": scenario.name,
        "scenario_file": path.display().to_string(),
        "seconds": seconds,
        "step": scenario.step,
        "steps": steps,
        "repeat": args.repeat,
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
        "cores_used": 1,
        "fmu": { "build_s": build_s, "timing": fmu.json(steps, seconds) },
        "monolithic": { "timing": mono.json(steps, seconds) },
        "fmu_with_results": { "timing": full.json(steps, seconds) },
        "ratio_fmu_over_monolithic": ratio,
        "fmi_overhead": ratio - 1.0,
        "fmi_overhead_min": fmu.min_s / mono.min_s - 1.0,
        "single_fmu": single,
        "per_instance_alone": instances,
        "peak_memory": long,
    });
    let file = args.out.join("bench.json");
    let text = serde_json::to_string_pretty(&report).expect("serialisable") + "\n";
    std::fs::write(&file, text).map_err(|e| Error::io(&file, "write the benchmark results", e))?;
    Ok(report)
}

/// One instance replayed alone with the inputs it received in the co-simulation.
struct Replay {
    fmu: PathBuf,
    csv: PathBuf,
    scenario: Scenario,
    scenario_file: PathBuf,
    inputs: Vec<String>,
    params: Vec<Override>,
    timing: Timing,
    /// Final values of `outputs`, replayed and in the co-simulation.
    final_values: Vec<f64>,
    cosim_final: Vec<f64>,
}

/// Record instance `inst`'s inputs in the scenario (every step), write them as an input table
/// (`<out>/<inst>_inputs.csv`) and a scenario of `inst` alone driven by it
/// (`<out>/<inst>_alone.toml`), and time that through our master.
fn replay(args: &Options, scenario: &Scenario, inst: &str, fmu_dir: &Path, outputs: &[&str]) -> Result<Replay> {
    let decl = &scenario.instances[scenario.instance_index(inst).expect("an instance of the scenario")];
    let fmu = paths::resolve_fmu(&decl.fmu, &scenario.path, fmu_dir, &decl.at)?;
    let fmu = std::fs::canonicalize(&fmu).unwrap_or(fmu);
    // The instance's inputs driven by connections or tables.
    let mut inputs: Vec<String> = scenario
        .connections
        .iter()
        .filter(|c| c.to.instance == inst)
        .map(|c| c.to.variable.clone())
        .chain(scenario.inputs.iter().flat_map(|i| i.columns.iter()).filter(|c| c.1.instance == inst).map(|c| c.1.variable.clone()))
        .collect();
    inputs.dedup();
    let mut rec = scenario.clone();
    rec.record.every = 1;
    rec.record.variables =
        inputs.iter().map(String::as_str).chain(outputs.iter().copied()).map(|v| var(inst, v)).collect();
    let mut sys = System::build(&rec, &BuildOptions { fmu_dir: fmu_dir.to_path_buf(), monolithic: false, metrics: false })?;
    let mut rows = Rows::default();
    sys.run(&mut [&mut rows], RunControl::default())?;
    drop(sys);
    let n_in = inputs.len();
    let cosim_final: Vec<f64> = rows.rows.last().map(|r| r[n_in..].to_vec()).unwrap_or_default();

    // The input applied in step k (from t_k) is what the instance held when sample k+1 was
    // taken (inputs are set just before each step).
    let out_dir = std::fs::canonicalize(&args.out).unwrap_or(args.out.clone());
    let csv = out_dir.join(format!("{inst}_inputs.csv"));
    let mut text = String::from("time");
    for v in &inputs {
        text.push(',');
        text.push_str(v);
    }
    text.push('\n');
    let n = rows.rows.len();
    for k in 0..n {
        let t = scenario.start_time + k as f64 * scenario.step; // as System::time_at
        text.push_str(&format!("{t}"));
        for x in &rows.rows[(k + 1).min(n - 1)][..n_in] {
            text.push_str(&format!(",{x}"));
        }
        text.push('\n');
    }
    std::fs::write(&csv, text).map_err(|e| Error::io(&csv, "write the recorded inputs", e))?;

    let params: Vec<Override> =
        scenario.parameters.iter().filter(|p| p.target.instance == inst).cloned().collect();
    let mut doc = toml::Table::new();
    doc.insert("name".into(), format!("bench: {inst} alone with recorded inputs").into());
    let mut sim = toml::Table::new();
    sim.insert("start_time".into(), scenario.start_time.into());
    sim.insert("stop_time".into(), scenario.stop_time.into());
    sim.insert("step".into(), scenario.step.into());
    doc.insert("simulation".into(), sim.into());
    let mut instances = toml::Table::new();
    instances.insert(inst.into(), fmu.display().to_string().into());
    doc.insert("instances".into(), instances.into());
    let mut pt = toml::Table::new();
    for p in &params {
        let v: toml::Value = match &p.value {
            ParamValue::Real(x, None) => (*x).into(),
            ParamValue::Real(x, Some(u)) => format!("{x} {u}").into(),
            ParamValue::Integer(k) => (*k).into(),
            ParamValue::Boolean(b) => (*b).into(),
            ParamValue::Text(s) => s.clone().into(),
        };
        pt.insert(p.target.variable.clone(), v);
    }
    let mut ptab = toml::Table::new();
    ptab.insert(inst.into(), pt.into());
    doc.insert("parameters".into(), ptab.into());
    if !inputs.is_empty() {
        let mut table = toml::Table::new();
        table.insert("file".into(), csv.display().to_string().into());
        table.insert("interpolation".into(), "linear".into());
        let mut cols = toml::Table::new();
        for v in &inputs {
            cols.insert(v.clone(), format!("{inst}.{v}").into());
        }
        table.insert("columns".into(), cols.into());
        doc.insert("inputs".into(), toml::Value::Array(vec![table.into()]));
    }
    let mut record = toml::Table::new();
    record.insert("variables".into(), outputs.iter().map(|o| format!("{inst}.{o}")).collect::<Vec<_>>().into());
    doc.insert("record".into(), record.into());
    let scenario_file = out_dir.join(format!("{inst}_alone.toml"));
    let text = toml::to_string(&doc).map_err(|e| tool(format!("cannot write the single-FMU scenario: {e}")))?;
    std::fs::write(&scenario_file, text).map_err(|e| Error::io(&scenario_file, "write the single-FMU scenario", e))?;
    let alone = Scenario::from_file(&scenario_file)?;
    let mut sys = System::build(&alone, &BuildOptions { fmu_dir: fmu_dir.to_path_buf(), monolithic: false, metrics: false })?;
    let timing = time_runs(&mut sys, args.repeat)?;
    sys.reset()?;
    let mut last = LastSample::default();
    sys.run(&mut [&mut last], RunControl::default())?;
    Ok(Replay { fmu, csv, scenario: alone, scenario_file, inputs, params, timing, final_values: last.values, cosim_final })
}

/// Each instance alone through its FMU with its recorded inputs: where the step time goes.
fn per_instance(args: &Options, scenario: &Scenario, fmu_dir: &Path) -> Result<Value> {
    let models = scenario.models();
    let mut out = serde_json::Map::new();
    for (inst, model) in &models {
        let r = replay(args, scenario, inst, fmu_dir, &[])?;
        out.insert(
            inst.clone(),
            json!({ "model": model, "timing": r.timing.json(r.scenario.steps, r.scenario.steps as f64 * r.scenario.step) }),
        );
    }
    Ok(Value::Object(out))
}

/// The bike alone with its recorded inputs through our master and through FMPy.
fn single_bike(args: &Options, scenario: &Scenario, fmu_dir: &Path) -> Result<Value> {
    let models = scenario.models();
    let Some(bike) = models.iter().find(|m| m.1 == "fes_bike").map(|m| m.0.clone()) else {
        return Ok(json!({ "skipped": "the scenario has no fes_bike instance" }));
    };
    let outputs = ["crank_angle", "crank_speed"];
    let r = replay(args, scenario, &bike, fmu_dir, &outputs)?;
    let (bike_fmu, csv_path, replay, ours, ours_final, cosim_final) =
        (r.fmu, r.csv, r.scenario, r.timing, r.final_values, r.cosim_final);
    let bike_params: Vec<&Override> = r.params.iter().collect();
    let steps = replay.steps;
    let seconds = steps as f64 * replay.step;

    let mut out = json!({
        "fmu": bike_fmu.display().to_string(),
        "inputs_csv": csv_path.display().to_string(),
        "scenario": r.scenario_file.display().to_string(),
        "inputs": r.inputs,
        "steps": steps,
        "ours": { "timing": ours.json(steps, seconds), "final": { "crank_angle": ours_final[0], "crank_speed": ours_final[1] } },
        "cosimulation_final": { "crank_angle": cosim_final[0], "crank_speed": cosim_final[1] },
        "replay_vs_cosimulation_abs_diff_crank_angle": (ours_final[0] - cosim_final[0]).abs(),
        "fmpy": Value::Null,
    });
    if args.no_fmpy {
        out["fmpy_skipped"] = json!("--no-fmpy");
        return Ok(out);
    }
    let python = match find_python(args.python.as_deref()) {
        Ok(p) => p,
        Err(why) => {
            out["fmpy_skipped"] = json!(why);
            return Ok(out);
        }
    };
    let info = fescycle::linked::linked_model_info("fes_bike").expect("fes_bike is linked");
    let mut start = Vec::new();
    for p in &bike_params {
        let v = declared_value(&info, &p.target.variable, &p.value)
            .ok_or_else(|| tool(format!("cannot convert {} for FMPy", p.target)))?;
        start.push(json!([p.target.variable, v]));
    }
    let o = std::process::Command::new(&python)
        .arg("-c")
        .arg(FMPY_SCRIPT)
        .arg(&bike_fmu)
        .arg(&csv_path)
        .arg(format!("{}", replay.start_time))
        .arg(format!("{}", replay.stop_time))
        .arg(format!("{}", replay.step))
        .arg(args.repeat.to_string())
        .arg(Value::Array(start).to_string())
        .arg(json!(outputs).to_string())
        .output()
        .map_err(|e| tool(format!("cannot run {}: {e}", python.display())))?;
    if !o.status.success() {
        return Err(tool(format!(
            "FMPy ({}) failed on {}: {}",
            python.display(),
            bike_fmu.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout.lines().rev().find(|l| l.starts_with('{')).unwrap_or("");
    let r: Value = serde_json::from_str(line).map_err(|e| tool(format!("FMPy printed no result ({e}): {stdout}")))?;
    let runs: Vec<f64> = r["runs_s"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    let ft = Timing::new(runs);
    let fa = r["final"]["crank_angle"].as_f64().unwrap_or(f64::NAN);
    out["fmpy"] = json!({
        "python": python.display().to_string(),
        "fmpy_version": r["fmpy_version"],
        "python_version": r["python"],
        "rows": r["rows"],
        "timing": ft.json(steps, seconds),
        "final": r["final"],
    });
    out["fmpy_over_ours"] = json!(ft.median_s / ours.median_s);
    out["fmpy_vs_ours_abs_diff_crank_angle"] = json!((fa - ours_final[0]).abs());
    Ok(out)
}

/// Peak memory of a child `fescycle run` of a long version of the scenario.
fn long_run(args: &Options, scenario_file: &Path, fmu_dir: &Path) -> Result<Value> {
    let dir = args.out.join("long_run");
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, "create the output directory", e))?;
    let stem = scenario_file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scenario".into());
    let long_file = dir.join(format!("{stem}_{}s.toml", args.long_seconds));
    long_scenario(scenario_file, args.long_seconds, &long_file)?;
    let exe = fescycle_exe()?;
    let out = dir.join("out");
    let mut cmd = std::process::Command::new(&exe);
    cmd.arg("run")
        .arg(&long_file)
        .arg("--quiet")
        .arg("--no-figures")
        .arg("--out")
        .arg(&out)
        .arg("--fmu-dir")
        .arg(fmu_dir)
        .stdout(std::process::Stdio::null());
    let (ok, rss, wall) = run_child_peak_rss(&mut cmd)?;
    if !ok {
        return Err(tool(format!("the long run failed: {cmd:?} (see {}/summary.json)", out.display())));
    }
    let csv = out.join("results.csv");
    let csv_bytes = std::fs::metadata(&csv).map(|m| m.len()).unwrap_or(0);
    let summary: Value = std::fs::read_to_string(out.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(Value::Null);
    Ok(json!({
        "seconds": args.long_seconds,
        "command": format!("{cmd:?}"),
        "peak_rss_bytes": rss,
        "peak_rss_mb": rss as f64 / 1e6,
        "wall_s": wall,
        "rows": summary["rows"],
        "steps": summary["steps"],
        "status": summary["status"],
        "real_time_factor_in_run": summary["real_time_factor"],
        "csv_bytes": csv_bytes,
    }))
}

/// The report as a table for a terminal.
pub fn report(r: &Value) -> String {
    let mut out = String::new();

    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    let _ = writeln!(out, 
        "bench: {} ({})\n  {} s simulated at step {} s ({} steps), {} runs per path, {} build, one core",
        r["scenario"].as_str().unwrap_or(""),
        r["scenario_file"].as_str().unwrap_or(""),
        f(&r["seconds"]),
        f(&r["step"]),
        r["steps"],
        r["repeat"],
        r["build"].as_str().unwrap_or("")
    );
    let _ = writeln!(out, "  {:<34} {:>10} {:>10} {:>12} {:>9} {:>12}", "path", "median s", "min s", "steps/s", "us/step", "x real time");
    let row = |out: &mut String, name: &str, t: &Value| {
        let _ = writeln!(out, 
            "  {:<34} {:>10.5} {:>10.5} {:>12.0} {:>9.2} {:>12.0}",
            name,
            f(&t["median_s"]),
            f(&t["min_s"]),
            f(&t["steps_per_s"]),
            f(&t["us_per_step"]),
            f(&t["real_time_factor"])
        );
    };
    row(&mut out, "FMUs (FMI 2.0 CS)", &r["fmu"]["timing"]);
    row(&mut out, "monolithic (crates linked)", &r["monolithic"]["timing"]);
    row(&mut out, "FMUs + CSV + metrics + summary", &r["fmu_with_results"]["timing"]);
    let _ = writeln!(out, 
        "  FMU / monolithic = {:.3}; FMI overhead {:+.1} % (median), {:+.1} % (min); FMU build (unzip, dlopen, instantiate) {:.3} s",
        f(&r["ratio_fmu_over_monolithic"]),
        100.0 * f(&r["fmi_overhead"]),
        100.0 * f(&r["fmi_overhead_min"]),
        f(&r["fmu"]["build_s"])
    );
    let s = &r["single_fmu"];
    if s.get("ours").is_some() {
        let _ = writeln!(out, "  fes_bike alone with recorded inputs ({} steps, {}):", s["steps"], s["inputs_csv"].as_str().unwrap_or(""));
        row(&mut out, "  our master", &s["ours"]["timing"]);
        if s["fmpy"].is_object() {
            row(&mut out, 
                &format!("  FMPy {} simulate_fmu", s["fmpy"]["fmpy_version"].as_str().unwrap_or("")),
                &s["fmpy"]["timing"],
            );
            let _ = writeln!(out, 
                "    FMPy / ours = {:.1}; final crank angle: ours {:.9}, FMPy {:.9} (|diff| {:.2e}), co-simulation {:.9} (|diff| {:.2e})",
                f(&s["fmpy_over_ours"]),
                f(&s["ours"]["final"]["crank_angle"]),
                f(&s["fmpy"]["final"]["crank_angle"]),
                f(&s["fmpy_vs_ours_abs_diff_crank_angle"]),
                f(&s["cosimulation_final"]["crank_angle"]),
                f(&s["replay_vs_cosimulation_abs_diff_crank_angle"])
            );
        } else {
            let _ = writeln!(out, "    FMPy: skipped ({})", s["fmpy_skipped"].as_str().unwrap_or(""));
        }
    }
    if let Some(m) = r["per_instance_alone"].as_object() {
        let _ = writeln!(out, "  each instance alone through its FMU with its recorded inputs (input table, no other FMU):");
        let mut sum = 0.0;
        for (name, v) in m {
            sum += f(&v["timing"]["us_per_step"]);
            row(&mut out, &format!("  {name} ({})", v["model"].as_str().unwrap_or("")), &v["timing"]);
        }
        let _ = writeln!(out, 
            "    sum {:.2} us/step of {:.2} us/step in the co-simulation",
            sum,
            f(&r["fmu"]["timing"]["us_per_step"])
        );
    }
    if let Some(m) = r["peak_memory"].as_object() {
        let _ = writeln!(out, 
            "  peak memory of a {} s run (child fescycle run --quiet --no-figures): {:.1} MB peak RSS, {:.1} s wall, {} rows, CSV {:.1} MB",
            f(&m["seconds"]),
            f(&m["peak_rss_mb"]),
            f(&m["wall_s"]),
            m["rows"],
            f(&m["csv_bytes"]) / 1e6
        );
    }
    out
}
