//! How fast the co-simulation is, and what the FMI boundary costs, measured in this process:
//! the library part of `fescycle bench`.
//!
//! Measured (all wall-clock, `std::time::Instant`; median and minimum of `repeat` runs):
//!
//! - **FMUs**: `seconds` of the scenario through the FMUs (FMI 2.0 CS calls through the C
//!   ABI), the system built once (unzip, `dlopen`, instantiate: reported as `build_s`) and
//!   reused between runs with `fmi2Reset`, each run = initialisation + every step, with no
//!   observer (the master still gathers the recorded row every `record.every` steps);
//! - **FMUs, isolated**: the same with every FMU in a worker process of its own
//!   (`isolation = "process"`: each FMI call one request and one response over pipes);
//! - **monolithic**: the same with the model crates linked directly (same master, no FMI);
//! - **FMUs with results**: as `fescycle run --no-figures` does (CSV streamed, metrics,
//!   summary), to show what writing results adds;
//! - **FMUs, exact kinematics**: the FMU path with `kinematics = "exact"` on every `fes_bike`
//!   (the closed-chain solution in every Runge-Kutta stage instead of the table, the bike's
//!   computation before the tables): what the table buys;
//! - **FMUs of a baseline build** (`--baseline-fmu-dir`, say the previous release's FMUs):
//!   the same scenario through those FMUs, for a before/after in one run;
//! - the FMU path, the monolithic path, the exact one and the baseline run interleaved (run 1 of each, then
//!   run 2 of each, ...), and each ratio is the median of the ratios of the same round, so a
//!   drift of the machine's speed cancels;
//! - the ratio FMU / monolithic and the **FMI overhead** `FMU time / monolithic time - 1`;
//!   steps per second, microseconds per step, the real-time factor (simulated s per wall s);
//! - **single FMU**: `fes_bike` alone driven by the inputs it received in the scenario run
//!   (muscle torques, clutch command: recorded from the co-simulation and written to
//!   `<out>/bike_inputs.csv`, with a scenario of the bike alone, `<out>/bike_alone.toml`),
//!   through our master (an input table, same step); its final crank angle is compared with
//!   the co-simulation's (the replay reproduces the bike's trajectory). [`Measured::bike`]
//!   is that replay, for comparing with another master (the command line's FMPy run);
//! - **each instance alone** (`per_instance_alone`): every FMU replayed with its recorded
//!   inputs, to show where the step time goes ([`Measured::replays`]: the command line runs
//!   each through FMPy too).
//!
//! [`measure`] returns these as the JSON `fescycle bench` writes to `<out>/bench.json`; the
//! command line adds what takes other processes (FMPy in Python, the peak memory of a child
//! `fescycle run`) and prints the table (crate `fescycle-cli`, module `bench`).

use fescycle::TomlFile;
use fescycle::observe::{Column, LastSample, Observer};
use fescycle::paths;
use fescycle::run::{run_system, RunOptions};
use fescycle::scenario::{Override, ParamValue, Scenario, VarRef};
use fescycle::system::{BuildOptions, RunControl, System};
use fescycle::{Error, Result};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to measure (the in-process options of `fescycle bench`).
#[derive(Debug, Clone)]
pub struct Options {
    /// A scenario file or shipped scenario name [default: ch4.5.2 when shipped, else example].
    pub scenario: Option<String>,
    /// Simulated seconds per timed run.
    pub seconds: f64,
    /// Timed runs per path (median and minimum are reported).
    pub repeat: usize,
    /// Output directory for the recorded inputs, the replay scenarios and the results run.
    pub out: PathBuf,
    /// Directory holding the .fmu files [default: see [`fescycle::paths::fmu_dir`]].
    pub fmu_dir: Option<PathBuf>,
    /// Another build's .fmu files (say, the last release's) to time beside these, interleaved.
    pub baseline_fmu_dir: Option<PathBuf>,
}

impl Default for Options {
    fn default() -> Self {
        Options { scenario: None, seconds: 10.0, repeat: 5, out: PathBuf::from("results/bench"), fmu_dir: None, baseline_fmu_dir: None }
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

    /// As bench.json holds it: the runs, median, minimum, and the rates of `steps` steps
    /// simulating `seconds`, at the median.
    pub fn json(&self, steps: u64, seconds: f64) -> Value {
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
        runs.push(time_one(system)?);
    }
    Ok(Timing::new(runs))
}

/// One run of a built (initialised or reset) system, no observers: its wall time.
fn time_one(system: &mut System) -> Result<f64> {
    let t = Instant::now();
    let mut none: [&mut dyn Observer; 0] = [];
    system.run(&mut none, RunControl::default())?;
    Ok(t.elapsed().as_secs_f64())
}

/// Run every system `repeat` times, interleaved (run k of each, in order, then run k + 1):
/// a change of the machine's speed during the measurement (other work, frequency scaling)
/// falls on all of them alike, and [`paired_ratio`] cancels it run by run.
fn time_interleaved(systems: &mut [&mut System], repeat: usize) -> Result<Vec<Timing>> {
    let mut runs = vec![Vec::with_capacity(repeat); systems.len()];
    for k in 0..repeat {
        for (sys, r) in systems.iter_mut().zip(runs.iter_mut()) {
            if k > 0 {
                sys.reset()?;
            }
            r.push(time_one(sys)?);
        }
    }
    Ok(runs.into_iter().map(Timing::new).collect())
}

/// The median over runs of `a`'s time over `b`'s in the same round of an interleaved
/// measurement.
pub fn paired_ratio(a: &Timing, b: &Timing) -> f64 {
    let ratios: Vec<f64> = a.runs_s.iter().zip(&b.runs_s).map(|(x, y)| x / y).collect();
    Timing::new(ratios).median_s
}

/// The scenario with every `fes_bike` instance on its exact crank-angle terms
/// (`kinematics = "exact"`: the four-bar solution in every Runge-Kutta stage, as before the
/// tables), or none when it has no `fes_bike` instance.
fn with_exact_kinematics(scenario: &Scenario) -> Option<Scenario> {
    let bikes: Vec<String> = scenario.models().into_iter().filter(|m| m.1 == "fes_bike").map(|m| m.0).collect();
    if bikes.is_empty() {
        return None;
    }
    let mut exact = scenario.clone();
    for b in bikes {
        exact.parameters.retain(|p| !(p.target.instance == b && p.target.variable == "kinematics"));
        exact.parameters.push(Override::new(var(&b, "kinematics"), ParamValue::Text("exact".into())));
    }
    Some(exact)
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

fn tool(message: impl Into<String>) -> Error {
    Error::Tool { what: "bench", message: message.into() }
}

/// What [`measure`] found.
pub struct Measured {
    /// The scenario file measured.
    pub scenario_file: PathBuf,
    /// Where the FMUs were found.
    pub fmu_dir: PathBuf,
    /// The measurements, as `<out>/bench.json` holds them (`single_fmu`: the bike's replay
    /// through our master, or why there is none).
    pub report: Value,
    /// `fes_bike` replayed alone (none when the scenario has no `fes_bike` instance).
    pub bike: Option<Replay>,
    /// Every instance replayed alone, by instance name (the report's `per_instance_alone`).
    pub replays: Vec<(String, Replay)>,
}

/// Measure the scenario's paths (see the module docs) in this process.
pub fn measure(args: &Options) -> Result<Measured> {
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

    // 1. FMUs, monolithic and (with a bike) the FMUs on exact kinematics, no observers,
    // interleaved run by run.
    let t = Instant::now();
    let mut fmu_sys = System::build(&scenario, &build(false, false))?;
    let build_s = t.elapsed().as_secs_f64();
    let mut mono_sys = System::build(&scenario, &build(true, false))?;
    let mut exact_sys = with_exact_kinematics(&scenario).map(|s| System::build(&s, &build(false, false))).transpose()?;
    let mut baseline_sys = match &args.baseline_fmu_dir {
        Some(dir) => Some(System::build(&scenario, &BuildOptions { fmu_dir: dir.clone(), monolithic: false, metrics: false })?),
        None => None,
    };
    let mut systems: Vec<&mut System> = vec![&mut fmu_sys, &mut mono_sys];
    let exact_at = exact_sys.as_mut().map(|s| {
        systems.push(s);
        systems.len() - 1
    });
    let baseline_at = baseline_sys.as_mut().map(|s| {
        systems.push(s);
        systems.len() - 1
    });
    let timings = time_interleaved(&mut systems, args.repeat)?;
    drop(systems);
    drop((fmu_sys, mono_sys, exact_sys, baseline_sys));
    let (fmu, mono) = (timings[0].clone(), timings[1].clone());
    let exact = exact_at.map(|i| timings[i].clone());
    let baseline = baseline_at.map(|i| timings[i].clone());
    // 1b. Every FMU in a worker process of its own (`isolation = "process"`): each call
    // a request and a response over pipes.
    let mut isolated_scenario = scenario.clone();
    isolated_scenario.isolation = fescycle::scenario::Isolation::Process;
    let mut isolated_sys = System::build(&isolated_scenario, &build(false, false))?;
    let isolated = time_runs(&mut isolated_sys, args.repeat)?;
    drop(isolated_sys);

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

    // 3. The bike alone with its recorded inputs; every instance alone.
    let (single, bike) = single_bike(args, &scenario, &fmu_dir)?;
    let (instances, replays) = per_instance(args, &scenario, &fmu_dir)?;

    let ratio = paired_ratio(&fmu, &mono);
    let exact_report = match &exact {
        Some(e) => json!({
            "timing": e.json(steps, seconds),
            "overrides": "kinematics = \"exact\" on every fes_bike instance",
        }),
        None => Value::Null,
    };
    let baseline_report = match (&baseline, &args.baseline_fmu_dir) {
        (Some(b), Some(dir)) => json!({ "timing": b.json(steps, seconds), "fmu_dir": dir.display().to_string() }),
        _ => Value::Null,
    };
    let report = json!({
        "scenario": scenario.name,
        "scenario_arg": name,
        "scenario_file": path.display().to_string(),
        "seconds": seconds,
        "step": scenario.step,
        "steps": steps,
        "repeat": args.repeat,
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
        "cores_used": 1,
        "interleaved": "fmu, monolithic and fmu_exact run by run (A B C A B C ...); ratios are medians of the per-run ratios",
        "fmu": { "build_s": build_s, "timing": fmu.json(steps, seconds) },
        "fmu_exact": exact_report,
        "fmu_baseline": baseline_report,
        "fmu_isolated": { "timing": isolated.json(steps, seconds) },
        "monolithic": { "timing": mono.json(steps, seconds) },
        "fmu_with_results": { "timing": full.json(steps, seconds) },
        "ratio_fmu_over_monolithic": ratio,
        "ratio_of_medians_fmu_over_monolithic": fmu.median_s / mono.median_s,
        "fmi_overhead": ratio - 1.0,
        "fmi_overhead_min": fmu.min_s / mono.min_s - 1.0,
        "speedup_over_exact": exact.as_ref().map(|e| paired_ratio(e, &fmu)),
        "speedup_over_baseline": baseline.as_ref().map(|b| paired_ratio(b, &fmu)),
        "single_fmu": single,
        "per_instance_alone": instances,
    });
    Ok(Measured { scenario_file: path, fmu_dir, report, bike, replays })
}

/// One instance replayed alone with the inputs it received in the co-simulation.
pub struct Replay {
    /// The instance's FMU file (absolute).
    pub fmu: PathBuf,
    /// The recorded inputs: `time` and one column per input variable.
    pub csv: PathBuf,
    /// The instance alone, driven by `csv` (read back from `scenario_file`).
    pub scenario: Scenario,
    pub scenario_file: PathBuf,
    /// The input variables in `csv`.
    pub inputs: Vec<String>,
    /// The scenario's parameters of the instance.
    pub params: Vec<Override>,
    /// The replay through our master.
    pub timing: Timing,
    /// Final values of the recorded outputs, replayed and in the co-simulation.
    pub final_values: Vec<f64>,
    pub cosim_final: Vec<f64>,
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
fn per_instance(args: &Options, scenario: &Scenario, fmu_dir: &Path) -> Result<(Value, Vec<(String, Replay)>)> {
    let models = scenario.models();
    let mut out = serde_json::Map::new();
    let mut replays = Vec::new();
    for (inst, model) in &models {
        let r = replay(args, scenario, inst, fmu_dir, &[])?;
        out.insert(
            inst.clone(),
            json!({ "model": model, "timing": r.timing.json(r.scenario.steps, r.scenario.steps as f64 * r.scenario.step) }),
        );
        replays.push((inst.clone(), r));
    }
    Ok((Value::Object(out), replays))
}

/// The outputs of `fes_bike` its replay records ([`Replay::final_values`], in this order).
pub const BIKE_OUTPUTS: [&str; 2] = ["crank_angle", "crank_speed"];

/// The bike alone with its recorded inputs through our master: its `single_fmu` report and
/// the replay.
fn single_bike(args: &Options, scenario: &Scenario, fmu_dir: &Path) -> Result<(Value, Option<Replay>)> {
    let models = scenario.models();
    let Some(bike) = models.iter().find(|m| m.1 == "fes_bike").map(|m| m.0.clone()) else {
        return Ok((json!({ "skipped": "the scenario has no fes_bike instance" }), None));
    };
    let r = replay(args, scenario, &bike, fmu_dir, &BIKE_OUTPUTS)?;
    let steps = r.scenario.steps;
    let seconds = steps as f64 * r.scenario.step;
    let (ours, cosim) = (&r.final_values, &r.cosim_final);
    let out = json!({
        "fmu": r.fmu.display().to_string(),
        "inputs_csv": r.csv.display().to_string(),
        "scenario": r.scenario_file.display().to_string(),
        "inputs": r.inputs,
        "steps": steps,
        "ours": { "timing": r.timing.json(steps, seconds), "final": { "crank_angle": ours[0], "crank_speed": ours[1] } },
        "cosimulation_final": { "crank_angle": cosim[0], "crank_speed": cosim[1] },
        "replay_vs_cosimulation_abs_diff_crank_angle": (ours[0] - cosim[0]).abs(),
    });
    Ok((out, Some(r)))
}
