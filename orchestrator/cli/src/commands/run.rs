//! `fescycle run`, `validate`, `list` and `plot`: one scenario.

use fescycle::TomlFile;
use crate::figures::{draw_run, FigureOptions};
use fescycle::paths;
use fescycle::run::{default_out_dir, run_system_locked, RunOptions};
use fescycle::scenario::{Algorithm, Scenario};
use fescycle::system::{BuildOptions, System};
use fescycle::{Error, Result};
use std::path::{Path, PathBuf};

/// What `run` and `validate` take.
#[derive(clap::Args, Debug)]
pub struct Common {
    /// A scenario file, the name of a shipped scenario (see `fescycle list`), or an SSP
    /// system (.ssp archive, its unpacked directory, or its .ssd file).
    pub scenario: String,
    /// Directory holding the .fmu files [default: <workspace>/target/fmu].
    #[arg(long, value_name = "DIR", env = fescycle::paths::FMU_DIR_ENV)]
    pub fmu_dir: Option<PathBuf>,
    /// Link the model crates directly instead of loading the FMUs (the monolithic reference
    /// path: same master, no FMI calls through the C ABI).
    #[arg(long)]
    pub monolithic: bool,
}

/// `fescycle run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub common: Common,
    /// Output directory [default: results/<scenario file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// No progress bar and no messages (errors still go to stderr).
    #[arg(long, short)]
    pub quiet: bool,
    /// Do not draw the figures (by default <out>/figures/*.svg and *.png, see `fescycle plot`).
    #[arg(long)]
    pub no_figures: bool,
}

fn load(common: &Common) -> Result<(Scenario, BuildOptions)> {
    let path = paths::find_scenario(&common.scenario)?;
    let scenario = fescycle::ssp::load(&path)?;
    let build = BuildOptions { fmu_dir: paths::fmu_dir(common.fmu_dir.as_deref()), monolithic: common.monolithic, metrics: true };
    Ok((scenario, build))
}

/// Run a scenario: results, summary, figures.
pub fn run(args: RunArgs) -> Result<()> {
    let RunArgs { common, out, quiet, no_figures } = args;
    let (scenario, build) = load(&common)?;
    let out_dir = out.unwrap_or_else(|| default_out_dir(&scenario.path));
    let stop = crate::signals::stop_flag();
    let mut system = System::build(&scenario, &build)?;
    // the folder held before its old figures go: a run already writing there keeps them
    let lock = fescycle::lock::OutputLock::acquire(&out_dir)?;
    remove_old_figures(&out_dir)?;
    let opts = RunOptions { out_dir, build };
    if !quiet {
        eprintln!(
            "running '{}' ({} s, step {} s, {} steps, {})",
            scenario.name,
            scenario.stop_time - scenario.start_time,
            scenario.step,
            scenario.steps,
            if opts.build.monolithic { "monolithic" } else { "FMUs" }
        );
    }
    let progress = crate::progress::or_quiet(quiet, || crate::progress::Bar::steps(&scenario.name));
    let r = run_system_locked(&mut system, &opts, lock, Some(&stop), &*progress);
    match &r {
        Ok(out) => {
            let s = &out.summary;
            if !quiet {
                eprintln!(
                    "done: {} steps in {:.3} s wall ({:.0}x real time), {} rows",
                    s.steps, s.wall_time_s, s.real_time_factor, s.rows
                );
                if let Some(t) = &s.terminated_by {
                    eprintln!(
                        "terminated by the FMU: instance '{}' asked to end the simulation at t = {} s",
                        t.instance,
                        fescycle::Num(t.time)
                    );
                }
                if s.warning_count > 0 {
                    eprintln!("{} warnings from the instances, e.g.:", s.warning_count);
                    for w in s.warnings.iter().take(5) {
                        eprintln!("  {w}");
                    }
                }
            }
            let figures = if no_figures {
                Vec::new()
            } else {
                draw_run(&opts.out_dir, system.scenario(), s.start_time, s.time_reached, &FigureOptions::default())?
            };
            println!("{}", out.csv.display());
            println!("{}", out.summary_file.display());
            for f in &figures {
                println!("{}", f.display());
            }
        }
        Err(_) => {
            let dir = opts.out_dir.display();
            if opts.out_dir.join("summary.json").is_file() {
                eprintln!("what was recorded is in {dir}/results.csv, the summary in {dir}/summary.json");
            }
        }
    }
    r.map(|_| ())
}

/// The figures an earlier run left in `<dir>/figures/` (SVG, PNG): a new run into the same
/// directory must not leave them beside its own results.
fn remove_old_figures(dir: &Path) -> Result<()> {
    let figures = dir.join("figures");
    for e in std::fs::read_dir(&figures).into_iter().flatten().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "svg" || x == "png") {
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, "remove an old figure", e))?;
        }
    }
    Ok(())
}

/// Build and initialise a scenario without stepping.
pub fn validate(common: Common) -> Result<()> {
    let (scenario, build) = load(&common)?;
    let mut system = System::build(&scenario, &build)?;
    system.initialize()?;
    println!("{}: OK", scenario.path.display());
    println!("  name: {}", scenario.name);
    println!(
        "  {} s from {} s, step {} s ({} steps), {}",
        scenario.stop_time - scenario.start_time,
        scenario.start_time,
        scenario.step,
        scenario.steps,
        match scenario.algorithm {
            Algorithm::GaussSeidel => "Gauss-Seidel",
            Algorithm::Jacobi => "Jacobi",
        }
    );
    for (name, info) in system.instances() {
        println!("  instance {name}: {} ({} variables)", info.model_identifier, info.variables.len());
    }
    for f in system.fmu_files() {
        println!("  FMU {}", f.display());
    }
    println!(
        "  {} parameters, {} connections, {} input tables, {} recorded variables",
        scenario.parameters.len(),
        scenario.connections.len(),
        scenario.inputs.len(),
        scenario.record.variables.len()
    );
    Ok(())
}

/// The shipped scenarios.
pub fn list() -> Result<()> {
    let list = paths::list_scenarios();
    if list.is_empty() {
        println!("no scenarios in {}", paths::scenarios_dir().display());
    }
    for (name, path) in list {
        match Scenario::from_file(&path) {
            Ok(s) => println!("{name:<24} {} ({} s)", s.name, s.stop_time - s.start_time),
            Err(e) => println!("{name:<24} (does not parse: {e})"),
        }
    }
    Ok(())
}

/// Redraw the figures of a finished or interrupted run from its output directory.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// A run's output directory (holding results.csv and summary.json).
    pub dir: PathBuf,
    /// SVG only (no PNG).
    #[arg(long)]
    pub svg_only: bool,
}

/// Entry point of `fescycle plot`: reads `<dir>/summary.json` for the scenario file and the
/// time reached, then [`draw_run`]; prints the files written.
pub fn plot(args: PlotArgs) -> Result<()> {
    let summary_path = args.dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path).map_err(|e| Error::io(&summary_path, "read the run summary", e))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::Data { message: format!("{}: not JSON: {e}", summary_path.display()) })?;
    let get = |k: &str| -> Result<&serde_json::Value> {
        v.get(k).ok_or_else(|| Error::Data { message: format!("{}: no key `{k}`", summary_path.display()) })
    };
    let file = get("scenario_file")?.as_str().unwrap_or_default().to_string();
    let scenario = fescycle::ssp::load(Path::new(&file))?;
    let t0 = get("start_time")?.as_f64().unwrap_or(scenario.start_time);
    let t1 = get("time_reached")?.as_f64().filter(|t| *t > t0).unwrap_or(scenario.stop_time);
    let opts = FigureOptions { png: !args.svg_only, ..FigureOptions::default() };
    for f in draw_run(&args.dir, &scenario, t0, t1, &opts)? {
        println!("{}", f.display());
    }
    Ok(())
}

