//! `fescycle batch`: one row per set with its status and metrics (a bad set is a row, not a
//! stop); the same metrics as a single run with those values; resumable after a kill that
//! tore the last line; bad sets files refused up front with the file, line and column; a
//! non-zero exit when a set failed (unless --allow-failures); text cells guarded against
//! spreadsheet formulas; a sets file read in linear time and bounded memory.

#![allow(clippy::result_large_err)]
use crate::common;
use fescycle::TomlFile;
use std::path::Path;
use std::process::Command;

fn fescycle() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fescycle"))
}

fn rows(table: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(table).unwrap();
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    (h, r.records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect())
}

const SETS: &str = "id,bike.gear_ratio,controller.push_end\n\
a,0.6,130 deg\n\
b,0.83,140 deg\n\
c,-1.0,140 deg\n\
d,1.2,\n\
e,0.9,2.4\n";

#[test]
fn each_set_is_a_row_and_a_bad_set_does_not_stop_the_batch() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let sets = d.path().join("sets.csv");
    std::fs::write(&sets, SETS).unwrap();
    let out = d.path().join("out").join("results.csv");
    let batch = |extra: &[&str]| {
        let mut c = fescycle();
        c.args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--jobs", "2"]);
        c.args(extra).output().unwrap()
    };
    let run = || batch(&["--allow-failures"]);
    // a set failed: the table is whole, and the exit status says so
    let o = batch(&[]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("batch: 1 of the 5 sets run failed (their status in"), "{e}");
    assert_eq!(rows(&out).1.len(), 5);
    std::fs::remove_file(&out).unwrap();
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, mut r) = rows(&out);
    assert_eq!(h[..5], ["id", "bike.gear_ratio", "controller.push_end", "status", "wall_time_s"]);
    r.sort();
    let ids: Vec<&str> = r.iter().map(|x| x[0].as_str()).collect();
    assert_eq!(ids, ["a", "b", "c", "d", "e"]);
    for x in &r {
        if x[0] == "c" {
            assert!(x[3].contains("gear_ratio") && x[3].contains("outside the declared range"), "{}", x[3]);
        } else {
            assert_eq!(x[3], "ok", "{x:?}");
        }
    }
    // set b equals a single run of the scenario with those values
    let m = h.iter().position(|c| c == "mean_cadence_rpm").unwrap();
    let mut s = fescycle::scenario::Scenario::from_file(&common::example_path()).unwrap();
    let set = |name: &str, value| fescycle::values::Override::new(name.parse().unwrap(), value);
    use fescycle::values::ParamValue::Real;
    s.apply(&[set("bike.gear_ratio", Real(0.83, None)), set("controller.push_end", Real(140.0, Some("deg".into())))]);
    let build = fescycle::system::BuildOptions { metrics: true, ..common::opts(false) };
    let single = fescycle::run::run(&s, &fescycle::run::RunOptions { out_dir: d.path().join("single"), build }, None, &()).unwrap();
    let want = single.summary.metrics["mean_cadence_rpm"].as_f64().unwrap();
    let b = r.iter().find(|x| x[0] == "b").unwrap();
    assert!((b[m].parse::<f64>().unwrap() - want).abs() <= 1e-9 * want.abs(), "{} vs {want}", b[m]);

    // resume: tear the last line and drop one row; the rerun completes exactly the missing
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let kept = format!("{}\n{}", lines[..lines.len() - 2].join("\n"), &lines[lines.len() - 2][..5]);
    std::fs::write(&out, kept).unwrap();
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, r2) = rows(&out);
    let mut ids2: Vec<String> = r2.iter().map(|x| x[0].clone()).collect();
    ids2.sort();
    assert_eq!(ids2, ["a", "b", "c", "d", "e"]);
}

#[test]
fn bad_sets_files_are_refused_before_any_work() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    for (text, want) in [
        ("", "the sets file is empty"),
        ("bike.gear_ratio\n", "has a header but no set"),
        ("bik.gear_ratio\n0.8\n", "sets.csv:1: key `bik.gear_ratio`: no instance 'bik' in the scenario"),
        ("gear_ratio\n0.8\n", "is not instance.variable"),
        ("bike.gear_ration\n0.8\n", "unknown variable 'gear_ration'"),
        ("controller.push_end\n130 kg\n", "push_end"),
        ("bike.gear_ratio,bike.crank_x\n0.8\n", "sets.csv:2: 1 cells, the header has 2"),
        ("id,bike.gear_ratio\nx,0.8\nx,0.9\n", "sets.csv:3: id \"x\" appears twice"),
    ] {
        let sets = d.path().join("sets.csv");
        std::fs::write(&sets, text).unwrap();
        let out = d.path().join("never.csv");
        let o = fescycle().args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]).output().unwrap();
        assert!(!o.status.success(), "{text:?} was accepted");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(want), "{text:?}: {e}");
        assert!(e.lines().filter(|l| !l.trim().is_empty()).count() <= 3, "one clear message: {e}");
        assert!(!out.exists(), "{text:?}: work started");
    }
}

#[test]
fn ids_that_look_like_formulas_are_written_as_text_and_resume_as_themselves() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let sets = d.path().join("sets.csv");
    std::fs::write(&sets, "id,bike.gear_ratio,controller.law\n\"=cmd|'/c calc'!A1\",0.8,\n+1+1,-0.5,\n@SUM(A1),0.9,=HYPERLINK(x)\nplain,0.9,\n'quoted,0.8,\n").unwrap();
    let out = d.path().join("results.csv");
    let run = || {
        fescycle()
            .args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--allow-failures"])
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, mut r) = rows(&out);
    r.sort();
    let ids: Vec<&str> = r.iter().map(|x| x[0].as_str()).collect();
    assert_eq!(ids, ["''quoted", "'+1+1", "'=cmd|'/c calc'!A1", "'@SUM(A1)", "plain"]);
    let by = |id: &str| r.iter().find(|x| x[0] == id).unwrap().clone();
    assert_eq!(by("'+1+1")[1], "-0.5", "numbers are written as they are");
    assert_eq!(by("'@SUM(A1)")[2], "'=HYPERLINK(x)", "a value as written is text too");
    assert!(by("'@SUM(A1)")[3].contains("HYPERLINK"), "the set failed: {:?}", by("'@SUM(A1)"));
    assert!(!r.iter().flatten().any(|c| c.starts_with(['=', '+', '@'])), "no cell a spreadsheet evaluates: {r:?}");
    // a rerun reads the guarded ids back as the sets' ids: nothing to run
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(rows(&out).1.len(), 5, "a rerun runs nothing");
}

#[test]
fn a_header_of_100k_unknown_columns_is_answered_at_once() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let sets = d.path().join("sets.csv");
    // 100k columns naming variables fes_bike does not have: the old code (a scan of the
    // columns per column, a scan of the overrides per override) took 99 s to name the first
    let n = 100_000;
    let header: Vec<String> = (0..n).map(|k| format!("bike.nope{k}")).collect();
    std::fs::write(&sets, format!("{}\n{}\n", header.join(","), vec!["1"; n].join(","))).unwrap();
    let out = d.path().join("never.csv");
    let t0 = std::time::Instant::now();
    let o = fescycle().args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]).output().unwrap();
    let dt = t0.elapsed();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("sets.csv:2: key `bike.nope0`: unknown variable 'nope0' of instance 'bike'"), "{e}");
    assert!(dt < std::time::Duration::from_secs(5), "{dt:?}");
    // a column named twice among them is found by a hash
    let mut header = header;
    header.push("bike.nope99999".into());
    std::fs::write(&sets, format!("{}\n{}\n", header.join(","), vec!["1"; n + 1].join(","))).unwrap();
    let t0 = std::time::Instant::now();
    let o = fescycle().args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("column \"bike.nope99999\" appears twice"), "{e}");
    assert!(t0.elapsed() < std::time::Duration::from_secs(5), "{:?}", t0.elapsed());
}

/// The exit status and peak resident memory (bytes, the child's own `VmHWM`, read as it
/// runs: a spawned child's rusage would count the test process it was forked from).
fn peak_memory(mut c: Command) -> (std::process::ExitStatus, u64) {
    let mut child = c.stdout(std::process::Stdio::null()).stderr(std::process::Stdio::null()).spawn().unwrap();
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return (s, peak);
        }
        // the high-water mark only grows: the last reading is the peak but for the last ms
        if let Ok(text) = std::fs::read_to_string(&status_file) {
            if let Some(kb) = text.lines().find_map(|l| l.strip_prefix("VmHWM:")).and_then(|v| v.split_whitespace().next()?.parse::<u64>().ok()) {
                peak = peak.max(kb * 1024);
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
}

#[test]
fn the_sets_are_streamed_not_held() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let sc = d.path().join("bike.toml");
    std::fs::write(&sc, "[simulation]\nstop_time = 0.01\nstep = 0.005\n[instances]\nbike = \"fes_bike.fmu\"\n").unwrap();
    // 8000 sets with 8 kB ids (64 MB): the old code held every set (and its id twice)
    let sets = d.path().join("sets.csv");
    {
        use std::io::Write;
        let mut f = std::io::BufWriter::new(std::fs::File::create(&sets).unwrap());
        writeln!(f, "id,bike.gear_ratio").unwrap();
        let pad = "x".repeat(8 << 10);
        for k in 0..8000 {
            writeln!(f, "{k}{pad},0.8").unwrap();
        }
    }
    let out = d.path().join("results.csv");
    let batch = || {
        let mut c = fescycle();
        c.args(["batch", sc.to_str().unwrap(), "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--jobs", "2"]);
        peak_memory(c)
    };
    let (status, peak) = batch();
    assert!(status.success());
    assert_eq!(rows(&out).1.len(), 8000);
    eprintln!("peak memory of a batch of 8000 sets with 8 kB ids: {} MB", peak >> 20);
    assert!(peak < 48 << 20, "{} MB: the sets were held", peak >> 20);
    // resuming from the whole table reads it as a stream too
    let (status, peak) = batch();
    assert!(status.success());
    assert!(peak < 48 << 20, "resume: {} MB", peak >> 20);
}
