//! `fescycle-fmu-worker`: the child process of the fescycle master (crate `fmi2-import`).
//!
//! - `fescycle-fmu-worker probe <library> <guid> <resource-uri>`: load the library, resolve
//!   its `fmi2*` functions and instantiate it once, so that a library that crashes when
//!   loaded kills this process, not the master ([`fmi2_import::probe`]);
//! - `fescycle-fmu-worker probe3 <library> <instantiation-token> <resource-path>`: the same
//!   for an FMI 3.0 library (`fmi3*` functions);
//! - `fescycle-fmu-worker serve <fmu> <instance> <protocol>`: open the FMU, instantiate it and answer
//!   the master's calls over stdin/stdout ([`fmi2_import::remote`], `isolation = "process"`).
//!
//! The master finds it next to its own executable, through `FESCYCLE_FMU_WORKER`, or (the
//! Python package) in the package's data.

use std::path::Path;

fn main() {
    let args: Vec<std::ffi::OsString> = std::env::args_os().skip(1).collect();
    let text = |i: usize| args.get(i).map(|a| a.to_string_lossy().into_owned()).unwrap_or_default();
    let code = match (text(0).as_str(), args.len()) {
        ("probe", 4) => fmi2_import::probe::child_main(Path::new(&args[1]), &text(2), &text(3)),
        ("probe3", 4) => fmi2_import::probe::child_main3(Path::new(&args[1]), &text(2), &text(3)),
        ("serve", 4) => fmi2_import::remote::serve(Path::new(&args[1]), &text(2), &text(3)),
        _ => {
            eprintln!(
                "fescycle-fmu-worker {}: the fescycle master's worker process, not meant to be run by hand\n\
                 usage: fescycle-fmu-worker probe <library> <guid> <resource-uri>\n       fescycle-fmu-worker probe3 <library> <instantiation-token> <resource-path>\n       fescycle-fmu-worker serve <fmu> <instance> <protocol>",
                env!("CARGO_PKG_VERSION")
            );
            2
        }
    };
    std::process::exit(code);
}
