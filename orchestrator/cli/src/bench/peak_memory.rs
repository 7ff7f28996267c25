//! The peak memory of a long run: a child `fescycle run --quiet --no-figures` of the scenario
//! with a later stop time, its peak resident set size read with `wait4` (Unix only; elsewhere
//! `--long` is refused with a message saying so).

use super::tool;
use fescycle::{Error, Result};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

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
#[cfg(unix)]
fn run_child_peak_rss(cmd: &mut Command) -> Result<(bool, u64, f64)> {
    let t = std::time::Instant::now();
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
    // Linux reports ru_maxrss in kilobytes (macOS in bytes).
    let scale = if cfg!(target_os = "macos") { 1 } else { 1024 };
    Ok((ok, usage.ru_maxrss as u64 * scale, wall))
}

/// The peak RSS of a child needs `wait4`, which only Unix has.
#[cfg(not(unix))]
fn run_child_peak_rss(_cmd: &mut Command) -> Result<(bool, u64, f64)> {
    Err(tool("--long reads the child's peak memory with wait4, which only Unix systems have; run without --long here"))
}

/// Peak memory of a child `fescycle run` of a `seconds` long version of `scenario_file`
/// (written to `<out>/long_run/`, its results to `<out>/long_run/out/`).
pub fn long_run(out: &Path, scenario_file: &Path, seconds: f64, fmu_dir: &Path) -> Result<Value> {
    let dir = out.join("long_run");
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, "create the output directory", e))?;
    let stem = scenario_file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scenario".into());
    let long_file = dir.join(format!("{stem}_{seconds}s.toml"));
    long_scenario(scenario_file, seconds, &long_file)?;
    let exe = fescycle_exe()?;
    let out = dir.join("out");
    let mut cmd = Command::new(&exe);
    cmd.arg("run")
        .arg(&long_file)
        .arg("--quiet")
        .arg("--no-figures")
        .arg("--out")
        .arg(&out)
        .arg("--fmu-dir")
        .arg(fmu_dir)
        .stdout(Stdio::null());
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
        "seconds": seconds,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_long_scenario_has_the_new_stop_time_and_absolute_paths() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("here.fmu"), b"").unwrap();
        let original = d.path().join("s.toml");
        std::fs::write(
            &original,
            "name = \"s\"\n[simulation]\nstop_time = 10.0\nstep = 0.005\n[instances]\na = \"here.fmu\"\nb = \"fes_bike.fmu\"\n[[inputs]]\nfile = \"t.csv\"\n",
        )
        .unwrap();
        let dest = d.path().join("long.toml");
        long_scenario(&original, 1200.0, &dest).unwrap();
        let doc: toml::Table = std::fs::read_to_string(&dest).unwrap().parse().unwrap();
        assert_eq!(doc["simulation"]["stop_time"].as_float(), Some(1200.0));
        assert_eq!(doc["simulation"]["step"].as_float(), Some(0.005));
        // an FMU next to the scenario becomes absolute; one found in the FMU directory stays a name
        assert_eq!(doc["instances"]["a"].as_str(), Some(d.path().join("here.fmu").to_str().unwrap()));
        assert_eq!(doc["instances"]["b"].as_str(), Some("fes_bike.fmu"));
        assert_eq!(doc["inputs"][0]["file"].as_str(), Some(d.path().join("t.csv").to_str().unwrap()));
        let bad = d.path().join("bad.toml");
        std::fs::write(&bad, "simulation = 3\n").unwrap();
        let e = long_scenario(&bad, 1.0, &dest).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("`simulation` is not a table"), "{e}");
    }
}
