//! `fescycle bench`: FMU path vs monolithic path timing, FMPy comparison, peak memory. The
//! in-process measurements are [`fescycle_experiments::bench`]; FMPy's run, the child run's
//! peak memory and the table are [`crate::bench`].

use crate::bench::{fmpy, peak_memory, table};
use fescycle::{Error, Result};
use fescycle_experiments::bench::{self, Options};
use serde_json::Value;
use std::path::PathBuf;

/// Command-line arguments of `fescycle bench`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// A scenario file or shipped scenario name [default: ch4.5.2 when shipped, else example].
    pub scenario: Option<String>,
    /// Simulated seconds per timed run.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Timed runs per path (median and minimum are reported).
    #[arg(long, default_value_t = 5)]
    pub repeat: usize,
    /// Output directory for bench.json and the recorded inputs.
    #[arg(long, value_name = "DIR", default_value = "results/bench")]
    pub out: PathBuf,
    /// Directory holding the .fmu files [default: <workspace>/target/fmu].
    #[arg(long, value_name = "DIR", env = fescycle::paths::FMU_DIR_ENV)]
    pub fmu_dir: Option<PathBuf>,
    /// Also measure the peak memory of a long run (a child `fescycle run`).
    #[arg(long)]
    pub long: bool,
    /// Simulated seconds of the --long run.
    #[arg(long, default_value_t = 1200.0)]
    pub long_seconds: f64,
    /// Python with FMPy [default: $FES_PYTHON, else the workspace's .venv (made by
    /// `cargo xtask test`), else python3 on the PATH].
    #[arg(long, value_name = "PYTHON")]
    pub python: Option<PathBuf>,
    /// Skip the FMPy comparison.
    #[arg(long)]
    pub no_fmpy: bool,
    /// Also time the FMUs in DIR (another build's, say the previous release's), interleaved
    /// with this build's: a before/after in one run.
    #[arg(long, value_name = "DIR")]
    pub baseline_fmu_dir: Option<PathBuf>,
    /// Write the performance table into this markdown file, between its
    /// `<!-- results:performance -->` markers (the README's).
    #[arg(long, value_name = "FILE")]
    pub write: Option<PathBuf>,
}

/// Entry point of `fescycle bench`: measure in this process, then FMPy and the long run,
/// write `<out>/bench.json` and print the table and its path.
pub fn main(args: Args) -> Result<()> {
    let opts = Options {
        scenario: args.scenario,
        seconds: args.seconds,
        repeat: args.repeat,
        out: args.out,
        fmu_dir: args.fmu_dir,
        baseline_fmu_dir: args.baseline_fmu_dir,
    };
    let m = bench::measure(&opts)?;
    let mut report = m.report;
    let python = fmpy::python(args.python.as_deref(), args.no_fmpy);
    if let Some(bike) = &m.bike {
        fmpy::compare(bike, &python, opts.repeat, &mut report["single_fmu"])?;
    }
    fmpy::compare_each(&m.replays, &python, opts.repeat, &mut report["per_instance_alone"])?;
    report["peak_memory"] = if args.long {
        peak_memory::long_run(&opts.out, &m.scenario_file, args.long_seconds, &m.fmu_dir)?
    } else {
        Value::Null
    };
    let file = opts.out.join("bench.json");
    let text = serde_json::to_string_pretty(&report).expect("serialisable") + "\n";
    std::fs::write(&file, text).map_err(|e| Error::io(&file, "write the benchmark results", e))?;
    print!("{}", table::render(&report));
    println!("{}", file.display());
    if let Some(md) = &args.write {
        crate::readme::write_sections(md, &[("performance", table::markdown(&report))])?;
        println!("{}", md.display());
    }
    Ok(())
}
