//! `fescycle export-ssp`: a scenario as an SSP 1.0 archive for other co-simulation tools.

use fescycle::{paths, Result};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// A scenario file, or the name of a shipped scenario (see `fescycle list`).
    pub scenario: String,
    /// The .ssp file to write (an existing one is refused without --force; never written
    /// through a symbolic link).
    #[arg(long, short, value_name = "FILE")]
    pub out: PathBuf,
    /// Replace FILE if it exists (a regular file only).
    #[arg(long)]
    pub force: bool,
    /// Directory holding the .fmu files [default: <workspace>/target/fmu].
    #[arg(long, value_name = "DIR", env = fescycle::paths::FMU_DIR_ENV)]
    pub fmu_dir: Option<PathBuf>,
}

pub fn main(args: Args) -> Result<()> {
    let path = paths::find_scenario(&args.scenario)?;
    let scenario = fescycle::ssp::load(&path)?;
    let e = fescycle::ssp::export_to(&scenario, &paths::fmu_dir(args.fmu_dir.as_deref()), &args.out, args.force)?;
    eprintln!(
        "{} components, {} connectors, {} connections, {} parameter values, {} input tables",
        e.components, e.connectors, e.connections, e.parameters, e.tables
    );
    for n in &e.notes {
        eprintln!("note: {n}");
    }
    println!("{}", e.path.display());
    Ok(())
}
