//! `fescycle` and an FMU whose library crashes (issue 23, finding 4 and `isolation =
//! "process"`): the command ends with an error naming the FMU and the signal, never by the
//! signal itself, and leaves no temporary folder.

use crate::common;
use crate::rezip;
use std::path::Path;
use std::process::Command;

fn leftovers(tmp: &Path) -> Vec<String> {
    std::fs::read_dir(tmp).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).filter(|n| n.starts_with("fescycle-")).collect()
}

#[test]
fn a_corrupted_library_is_an_error_naming_the_fmu_not_a_segfault() {
    let d = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    // One bit of the first program header's p_vaddr flipped: the loader maps it and crashes.
    rezip::rezip(&common::fmu_dir().join("fes_bike.fmu"), &d.path().join("evil.fmu"), |name, b| {
        if name.ends_with(".so") {
            b[87] ^= 0x40
        }
    });
    std::fs::write(d.path().join("sc.toml"), "[simulation]\nstop_time = 0.05\nstep = 0.005\n[instances]\nbike = \"evil.fmu\"\n").unwrap();
    for cmd in ["validate", "run"] {
        let o = Command::new(env!("CARGO_BIN_EXE_fescycle"))
            .current_dir(d.path())
            .args([cmd, "./sc.toml", "--out", "out"].iter().take(if cmd == "run" { 4 } else { 2 }))
            .env("TMPDIR", tmp.path())
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{cmd}: {e}");
        assert!(e.contains("evil.fmu: its library `binaries/linux64/fes_bike.so` crashed (SIG"), "{cmd}: {e}");
        assert_eq!(leftovers(tmp.path()), Vec::<String>::new(), "{cmd}");
    }
}

#[test]
fn an_isolated_fmu_that_aborts_mid_run_fails_the_run_and_keeps_its_rows() {
    let d = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let fmu = common::test_fmu_dir().join("feature_probe.fmu");
    let sc = format!(
        "[simulation]\nstop_time = 1.0\nstep = 0.1\nisolation = \"process\"\n[instances]\np = \"{}\"\n[record]\nvariables = [\"p.x\", \"p.steps\"]\n",
        fmu.display()
    );
    std::fs::write(d.path().join("sc.toml"), sc).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fescycle"))
        .current_dir(d.path())
        .args(["run", "./sc.toml", "--out", "out", "--no-figures", "--quiet"])
        .env("TMPDIR", tmp.path())
        .env("FEATURE_PROBE_ABORT_AT", "0.35")
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("instance 'p' (") && e.contains("its process crashed (SIGABRT) during fmi2DoStep at t = 0.30000000000000004 s"), "{e}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.path().join("out/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    let csv = std::fs::read_to_string(d.path().join("out/results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4, "header and t = 0, 0.1, 0.2, 0.3:\n{csv}");
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new());
}

#[test]
fn ctrl_c_to_the_process_group_interrupts_an_isolated_run_cleanly() {
    use std::os::unix::process::CommandExt;
    let d = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    let sc = d.path().join("long.toml");
    std::fs::write(&sc, text.replacen("[simulation]\n", "[simulation]\nisolation = \"process\"\n", 1).replace("stop_time = 20.0", "stop_time = 600.0")).unwrap();
    let out = d.path().join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_fescycle"))
        .args(["run", sc.to_str().unwrap(), "--quiet", "--no-figures", "--out", out.to_str().unwrap()])
        .env("FES_FMU_DIR", common::fmu_dir())
        .env("TMPDIR", tmp.path())
        .process_group(0)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("results.csv");
    let start = std::time::Instant::now();
    while std::fs::read_to_string(&csv).map(|t| t.lines().count()).unwrap_or(0) < 200 {
        assert!(start.elapsed().as_secs() < 120, "no rows after 120 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // As a terminal's Ctrl-C: SIGINT to the master and its workers.
    let st = Command::new("kill").args(["-INT", "--", &format!("-{}", child.id())]).status().unwrap();
    assert!(st.success());
    let res = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{e}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted", "{e}");
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new());
}
