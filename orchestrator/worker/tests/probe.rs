//! Issue 23, finding 4: a corrupted (not truncated) shared library used to kill the master
//! when loaded. Now a child process probes it first: the crash is an error naming the FMU
//! and the signal, and the master goes on. One test function, as the checks set the process's
//! environment (the worker program, the time limit).

mod common;

use common::*;
use fmi2_import::Fmu;
use std::os::unix::fs::PermissionsExt;

/// An executable shell script standing in for the worker program.
fn script(dir: &std::path::Path, name: &str, body: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    p
}

#[test]
fn corrupted_libraries_crash_the_probe_not_the_master() {
    use_this_worker();
    let tmp = tempfile::tempdir().unwrap();

    // The reproducer: one bit of the first program header's p_vaddr.
    let evil = tmp.path().join("evil.fmu");
    patched(&fmu("fes_bike.fmu"), &evil, |b| b[87] ^= 0x40);
    let msg = Fmu::open(&evil).unwrap_err().to_string();
    assert!(msg.starts_with(&format!("{}: its library `binaries/linux64/fes_bike.so` crashed (SIG", evil.display())), "{msg}");
    assert!(msg.contains("when probed in a child process, so it was not loaded into this one"), "{msg}");
    assert!(msg.contains("FESCYCLE_NO_PROBE=1"), "{msg}");

    // A sound FMU opens and instantiates; opened again, it is not probed again (the worker
    // is gone by then, and the cached result is used).
    let bike = Fmu::open(&fmu("fes_bike.fmu")).unwrap();
    drop(bike.instantiate("bike").unwrap());
    std::env::set_var("FESCYCLE_FMU_WORKER", tmp.path().join("no-such-worker"));
    Fmu::open(&fmu("fes_bike.fmu")).expect("probed once per process");

    // Without a worker, a library not probed yet is an error saying what to do...
    let msg = Fmu::open(&fmu("fes_muscle.fmu")).unwrap_err().to_string();
    assert!(msg.contains("fes_muscle.fmu: cannot probe its library `binaries/linux64/fes_muscle.so`"), "{msg}");
    assert!(msg.contains("FESCYCLE_FMU_WORKER") && msg.contains("FESCYCLE_NO_PROBE=1"), "{msg}");
    // ...unless probing is off.
    std::env::set_var("FESCYCLE_NO_PROBE", "1");
    Fmu::open(&fmu("fes_muscle.fmu")).expect("not probed");
    std::env::remove_var("FESCYCLE_NO_PROBE");

    // A probe that hangs is stopped after the time limit; one killed by a signal is named.
    std::env::set_var("FESCYCLE_PROBE_TIMEOUT", "0.3");
    std::env::set_var("FESCYCLE_FMU_WORKER", script(tmp.path(), "hang", "exec sleep 30"));
    let start = std::time::Instant::now();
    let msg = Fmu::open(&fmu("fes_controller.fmu")).unwrap_err().to_string();
    assert!(msg.contains("fes_controller.fmu: its library `binaries/linux64/fes_controller.so` did not finish loading and instantiating within 0.3 s"), "{msg}");
    assert!(start.elapsed().as_secs_f64() < 10.0, "the hung probe was killed");
    std::env::set_var("FESCYCLE_FMU_WORKER", script(tmp.path(), "bus", "kill -BUS $$"));
    let msg = Fmu::open(&fmu("fes_controller.fmu")).unwrap_err().to_string();
    assert!(msg.contains("fes_controller.so` crashed (SIGBUS) when probed"), "{msg}");
    std::env::set_var("FESCYCLE_FMU_WORKER", script(tmp.path(), "exits", "exit 7"));
    let msg = Fmu::open(&fmu("fes_controller.fmu")).unwrap_err().to_string();
    assert!(msg.contains("fes_controller.so` exited with code 7 before finishing when probed"), "{msg}");
    std::env::remove_var("FESCYCLE_PROBE_TIMEOUT");
}
