//! `fescycle`: run FES-cycling co-simulation scenarios.
#![allow(clippy::result_large_err)]
// The doc comments are clap help texts, where <out> means a placeholder, not HTML.
#![allow(rustdoc::invalid_html_tags)]

use clap::{Parser, Subcommand};
use orchestrator::master::{BuildOptions, System};
use orchestrator::paths;
use orchestrator::run::{default_out_dir, run_system_with_figures, RunOptions};
use orchestrator::scenario::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "fescycle",
    version,
    about = "FES-cycling co-simulation: runs scenarios of the fes_bike, fes_muscle and fes_controller FMUs",
    long_about = "FES-cycling co-simulation master.\n\n\
A scenario file (TOML) names FMU instances, their parameters, the connections between them, \
input tables, the communication step, the stop time, the master algorithm and what to record. \
`fescycle run` loads the FMUs (FMI 2.0 Co-Simulation), steps them at a fixed communication step \
and streams the recorded variables to a CSV file, with a JSON summary (status, timing, final values and the metrics of the thesis: cadence and knee tracking errors, pulse width, clutch engagement frequency, powers, efficiency, fitness) at the end.\n\n\
FMUs are looked up next to the scenario file, then in --fmu-dir, $FES_FMU_DIR, or \
<workspace>/target/fmu (built by `cargo xtask package`).\n\n\
See orchestrator/scenarios/example.toml for a commented scenario file."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Parser)]
struct Common {
    /// A scenario file, or the name of a shipped scenario (see `fescycle list`).
    scenario: String,
    /// Directory holding the .fmu files [default: $FES_FMU_DIR, else <workspace>/target/fmu].
    #[arg(long, value_name = "DIR")]
    fmu_dir: Option<PathBuf>,
    /// Link the model crates directly instead of loading the FMUs (the monolithic reference
    /// path: same master, no FMI calls through the C ABI).
    #[arg(long)]
    monolithic: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario: write <out>/results.csv (streamed as the run goes) and <out>/summary.json.
    ///
    /// The CSV is written out about every 0.5 s of simulated time, so a run that is killed
    /// keeps a readable prefix; Ctrl-C stops the run cleanly, keeping every row, and the
    /// summary says "interrupted". A progress bar appears on runs longer than 2 s.
    Run {
        #[command(flatten)]
        common: Common,
        /// Output directory [default: results/<scenario file stem>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// No progress bar and no messages (errors still go to stderr).
        #[arg(long, short)]
        quiet: bool,
        /// Do not draw the figures (by default <out>/figures/*.svg and *.png, see `fescycle plot`).
        #[arg(long)]
        no_figures: bool,
    },
    /// Check a scenario without running it: loads the FMUs, resolves every variable, unit,
    /// connection, input table and recorded variable, and initialises the instances (which
    /// checks the parameter values), without taking a step.
    Validate {
        #[command(flatten)]
        common: Common,
    },
    /// List the shipped scenarios (orchestrator/scenarios): each runs by its name.
    List,
    /// Redraw the figures of a run (crank speed, cadence error, knee angles, pulse widths,
    /// muscle torques, flywheel speed, clutch engagement, fitness, force drop) from its
    /// output directory into <dir>/figures/, e.g. after an interrupted run.
    Plot(orchestrator::plots::Args),
    /// Time 10 s of a scenario through the FMUs and through the monolithic path.
    Bench(orchestrator::bench::Args),
    /// Record reference knee trajectories: fes_bike in drive mode at the reference cadence.
    Reference(orchestrator::reference::Args),
    /// Sweep FMU parameters over lists, ranges or grids; each point a full scenario run.
    Sweep(orchestrator::sweep::Args),
    /// Optimise FMU parameters with the thesis's GA, its MOGA, or NSGA-II.
    Optimize(orchestrator::optimize::Args),
    /// Crank-referred inertia against crank angle (thesis eq. 5.3), measured through fes_bike.
    Inertia(orchestrator::inertia::Args),
    /// Fit models to data: `fescycle fit force-drop DATA.csv` (thesis eq. 2.6).
    Fit(orchestrator::force_drop_fit::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match real_main(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn load(common: &Common) -> orchestrator::Result<(Scenario, BuildOptions)> {
    let path = paths::find_scenario(&common.scenario)?;
    let scenario = Scenario::from_file(&path)?;
    let build =
        BuildOptions { fmu_dir: paths::fmu_dir(common.fmu_dir.as_deref()), monolithic: common.monolithic, metrics: true };
    Ok((scenario, build))
}

fn real_main(cli: Cli) -> orchestrator::Result<()> {
    match cli.command {
        Command::Run { common, out, quiet, no_figures } => {
            let (scenario, build) = load(&common)?;
            let out_dir = out.unwrap_or_else(|| default_out_dir(&scenario.path));
            let stop = Arc::new(AtomicBool::new(false));
            {
                let stop = stop.clone();
                // A second Ctrl-C while stopping ends the process at once.
                let _ = ctrlc::set_handler(move || {
                    if stop.swap(true, Ordering::SeqCst) {
                        std::process::exit(130);
                    }
                });
            }
            let mut system = System::build(&scenario, &build)?;
            let opts = RunOptions { out_dir, build, quiet };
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
            let r = run_system_with_figures(&mut system, &opts, Some(&stop), !no_figures);
            match &r {
                Ok(out) => {
                    if !quiet {
                        let s = &out.summary;
                        eprintln!(
                            "done: {} steps in {:.3} s wall ({:.0}x real time), {} rows",
                            s.steps, s.wall_time_s, s.real_time_factor, s.rows
                        );
                        if s.warning_count > 0 {
                            eprintln!("{} warnings from the instances, e.g.:", s.warning_count);
                            for w in s.warnings.iter().take(5) {
                                eprintln!("  {w}");
                            }
                        }
                    }
                    println!("{}", out.csv.display());
                    println!("{}", out.summary_file.display());
                    for f in &out.figures {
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
        Command::Validate { common } => {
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
                    orchestrator::scenario::Algorithm::GaussSeidel => "Gauss-Seidel",
                    orchestrator::scenario::Algorithm::Jacobi => "Jacobi",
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
        Command::Bench(a) => orchestrator::bench::main(a),
        Command::Plot(a) => orchestrator::plots::main(a),
        Command::Reference(a) => orchestrator::reference::main(a),
        Command::Sweep(a) => orchestrator::sweep::main(a),
        Command::Optimize(a) => orchestrator::optimize::main(a),
        Command::Inertia(a) => orchestrator::inertia::main(a),
        Command::Fit(a) => orchestrator::force_drop_fit::main(a),
        Command::List => {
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
    }
}
