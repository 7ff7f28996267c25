//! `fescycle`: run FES-cycling co-simulation scenarios and the thesis's experiments.
//!
//! The command tree; each command is a module of [`fescycle_cli::commands`].
#![allow(clippy::result_large_err)]
// The doc comments are clap help texts, where <out> means a placeholder, not HTML.
#![allow(rustdoc::invalid_html_tags)]

use clap::{Parser, Subcommand};
use fescycle_cli::commands::{batch, bench, fit, inertia, optimize, reference, results, run, ssp, sweep};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "fescycle",
    version,
    about = "FES-cycling co-simulation: runs scenarios of the fes_bike, fes_muscle and fes_controller FMUs",
    long_about = "FES-cycling co-simulation master.\n\n\
A scenario file (TOML) names FMU instances, their parameters, the connections between them, \
input tables, the communication step, the stop time, the master algorithm and what to record. \
`fescycle run` loads the FMUs (FMI 2.0 or FMI 3.0 Co-Simulation), steps them at a fixed communication step \
and streams the recorded variables to a CSV file, with a JSON summary (status, timing, final values and the metrics of the thesis: cadence and knee tracking errors, pulse width, clutch engagement frequency, powers, efficiency, fitness) at the end.\n\n\
FMUs are looked up next to the scenario file, then in --fmu-dir, $FES_FMU_DIR, or \
<workspace>/target/fmu (built by `cargo xtask package`; the FMI 3.0 archives of the same FMUs are in \
<workspace>/target/fmu3: `--fmu-dir target/fmu3`).\n\n\
See orchestrator/scenarios/example.toml for a commented scenario file. `run` and `validate` \
also take an SSP 1.0 system (an .ssp archive, its unpacked directory or its .ssd file), such as \
`fescycle export-ssp` writes."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario: write <out>/results.csv (streamed as the run goes) and <out>/summary.json.
    ///
    /// The CSV is written out about every 0.5 s of simulated time, so a run that is killed
    /// keeps a readable prefix; Ctrl-C stops the run cleanly, keeping every row, and the
    /// summary says "interrupted". A progress bar appears on runs longer than 2 s.
    Run(run::RunArgs),
    /// Check a scenario without running it: loads the FMUs, resolves every variable, unit,
    /// connection, input table and recorded variable, and initialises the instances (which
    /// checks the parameter values), without taking a step.
    Validate(run::Common),
    /// List the shipped scenarios (orchestrator/scenarios): each runs by its name.
    List,
    /// Redraw the figures of a run (crank speed, cadence error, knee angles, pulse widths,
    /// muscle torques, flywheel speed, clutch engagement, fitness, force drop) from its
    /// output directory into <dir>/figures/, e.g. after an interrupted run.
    Plot(run::PlotArgs),
    /// Time 10 s of a scenario through the FMUs and through the monolithic path.
    Bench(bench::Args),
    /// Record reference knee trajectories: fes_bike in drive mode at the reference cadence.
    Reference(reference::Args),
    /// Sweep FMU parameters over lists, ranges or grids; each point a full scenario run.
    Sweep(sweep::Args),
    /// Optimise FMU parameters with the thesis's GA, its MOGA, or NSGA-II.
    Optimize(optimize::Args),
    /// Crank-referred inertia against crank angle (thesis eq. 5.3), measured through fes_bike.
    Inertia(inertia::Args),
    /// Fit models to data: `fescycle fit force-drop DATA.csv` (thesis eq. 2.6).
    Fit(fit::Args),
    /// Write a scenario as an SSP 1.0 archive (SystemStructure.ssd and the FMUs) for libcosim,
    /// FMPy, OMSimulator; `fescycle run|validate` read it back (also unpacked, or the .ssd).
    ExportSsp(ssp::Args),
    /// Rerun the README's results (orchestrator/results.toml: every shipped scenario and
    /// experiment it compares with the thesis) and print the tables, or `--write README.md`
    /// to replace them between the README's `<!-- results:NAME -->` markers.
    Results(results::Args),
    /// Run a scenario once per set of parameter values (a CSV file, one row per set), in
    /// parallel: one results row per set with its status and every metric; resumable.
    Batch(batch::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => run::run(a),
        Command::Validate(a) => run::validate(a),
        Command::List => run::list(),
        Command::Plot(a) => run::plot(a),
        Command::Bench(a) => bench::main(a),
        Command::Reference(a) => reference::main(a),
        Command::Sweep(a) => sweep::main(a),
        Command::Optimize(a) => optimize::main(a),
        Command::Inertia(a) => inertia::main(a),
        Command::Fit(a) => fit::main(a),
        Command::Results(a) => results::main(a),
        Command::Batch(a) => batch::main(a),
        Command::ExportSsp(a) => ssp::main(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ fescycle::Error::Interrupted { .. }) => {
            eprintln!("{e}");
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
