//! Every list the master reads is read in linear time, and the first error returns at once
//! (issue 23, finding 6): a `[record]` list of 1e5 unknown names, 1e5 instances, 2e5
//! overrides, an SSD with 200k empty siblings or 50k nested systems. Each case is at a size
//! the old code took over 20 s on (quadratic: 70 s, 42 s, minutes, 61 s, 7.7 s at the sizes
//! the issue measured); each must answer within 5 s here (under 1 s on a 2-core machine in
//! release), a bound that still tells O(n) from O(n^2). Also: values in messages are clipped,
//! and a number beyond a 64-bit float is named as written.

#![allow(clippy::result_large_err)]
mod common;

use fescycle::TomlFile;
use common::fmu_dir;
use fescycle::scenario::Scenario;
use fescycle::system::{BuildOptions, System};
use fescycle::values::{Override, ParamValue, VarRef};
use fescycle::Location;
use std::path::Path;
use std::time::{Duration, Instant};

/// The bound of every case (generous: the linear code takes well under 1 s).
const BOUND: Duration = Duration::from_secs(5);

const SIM: &str = "[simulation]\nstop_time = 0.05\nstep = 0.005\n";

fn opts() -> BuildOptions {
    BuildOptions { fmu_dir: fmu_dir(), monolithic: false, metrics: false }
}

/// `f`'s error message, and that it came within [`BOUND`].
fn timed_err<T>(what: &str, f: impl FnOnce() -> fescycle::Result<T>) -> String {
    let t0 = Instant::now();
    let r = f();
    let dt = t0.elapsed();
    let e = match r {
        Ok(_) => panic!("{what}: accepted"),
        Err(e) => e.to_string(),
    };
    assert!(dt < BOUND, "{what}: {dt:?} (the bound is {BOUND:?}): {}", &e[..e.len().min(200)]);
    eprintln!("{what}: {dt:?}");
    e
}

fn build(path: &Path) -> fescycle::Result<System> {
    let s = fescycle::ssp::load(path)?;
    System::build(&s, &opts())
}

#[test]
fn a_record_list_of_1e5_unknown_names_names_the_first_at_once() {
    let d = tempfile::tempdir().unwrap();
    let names: Vec<String> = (0..100_000).map(|k| format!("\"bike.nope{k}\"")).collect();
    let text = format!("{SIM}[instances]\nbike = \"fes_bike.fmu\"\n[record]\nvariables = [{}]\n", names.join(", "));
    let p = d.path().join("sc.toml");
    std::fs::write(&p, text).unwrap();
    let e = timed_err("record list", || build(&p));
    assert!(e.contains(":7: key `record.variables[0]`: unknown variable 'nope0' of instance 'bike'"), "{e}");
    // one per line: the line of each entry is found without rescanning the file
    let names: Vec<String> = (0..100_000).map(|k| format!("  \"bike.nope{k}\",\n")).collect();
    std::fs::write(&p, format!("{SIM}[instances]\nbike = \"fes_bike.fmu\"\n[record]\nvariables = [\n{}]\n", names.concat())).unwrap();
    let e = timed_err("record list, one name a line", || build(&p));
    assert!(e.contains(":8: key `record.variables[0]`"), "{e}");
    // a name listed twice is found by a hash, not by comparing every pair
    let mut names: Vec<String> = (0..100_000).map(|k| format!("\"bike.nope{k}\"")).collect();
    names.push("\"bike.nope99999\"".into());
    std::fs::write(&p, format!("{SIM}[instances]\nbike = \"fes_bike.fmu\"\n[record]\nvariables = [{}]\n", names.join(", "))).unwrap();
    let e = timed_err("record list with a repeat", || Scenario::from_file(&p));
    assert!(e.contains("key `record.variables[100000]`: bike.nope99999 is recorded twice"), "{e}");
}

#[test]
fn a_scenario_of_1e5_instances_is_refused_at_once() {
    let d = tempfile::tempdir().unwrap();
    let lines: String = (0..100_000).map(|k| format!("b{k} = \"fes_bike.fmu\"\n")).collect();
    let p = d.path().join("sc.toml");
    std::fs::write(&p, format!("{SIM}[instances]\n{lines}")).unwrap();
    let e = timed_err("1e5 instances", || Scenario::from_file(&p));
    assert!(e.contains("key `instances`: 100000 instances, more than the 1000 one system may have"), "{e}");
    // the most instances allowed build (one unzip and dlopen, 1000 instances)
    let lines: String = (0..1000).map(|k| format!("b{k} = \"fes_bike.fmu\"\n")).collect();
    std::fs::write(&p, format!("{SIM}[instances]\n{lines}")).unwrap();
    let t0 = Instant::now();
    let s = Scenario::from_file(&p).unwrap();
    System::build(&s, &opts()).unwrap_or_else(|e| panic!("{e}"));
    assert!(t0.elapsed() < BOUND, "1000 instances: {:?}", t0.elapsed());
}

#[test]
fn overrides_by_the_100k_are_applied_in_linear_time_and_the_first_unknown_is_named() {
    // 2e5: the old code (one pass over the list per override) took 0.83 s for 16k, so about
    // 2 minutes for these
    let mut s = Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    let at = |k: usize| Location { file: "<overrides>".into(), line: 0, key: format!("bike.nope{k}") };
    let overrides: Vec<Override> = (0..200_000)
        .map(|k| Override::new(VarRef { instance: "bike".into(), variable: format!("nope{k}"), at: at(k) }, ParamValue::Real(1.0, None)))
        .collect();
    let e = timed_err("2e5 overrides", || {
        s.apply(&overrides);
        System::build(&s, &opts())
    });
    assert!(e.starts_with("<overrides>: key `bike.nope0`: unknown variable 'nope0' of instance 'bike'"), "{e}");
    // the last value of a variable wins, each variable once, in the order last written
    let mut p = vec![];
    let o = |v: &str, x: f64| Override::new(VarRef { instance: "bike".into(), variable: v.into(), at: Location::default() }, ParamValue::Real(x, None));
    fescycle::values::apply(&mut p, [o("a", 1.0), o("b", 2.0), o("a", 3.0)]);
    fescycle::values::apply(&mut p, [o("b", 4.0)]);
    let got: Vec<(String, ParamValue)> = p.iter().map(|p| (p.target.variable.clone(), p.value.clone())).collect();
    assert_eq!(got, [("a".to_string(), ParamValue::Real(3.0, None)), ("b".to_string(), ParamValue::Real(4.0, None))]);
}

/// ch4.5.2 exported and unpacked into `dir`; its SSD's text.
fn unpacked(dir: &Path) -> String {
    let mut s = Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    s.set_stop_time(0.05).unwrap();
    let ssp = dir.join("system.ssp");
    fescycle::ssp::export(&s, &fmu_dir(), &ssp).unwrap_or_else(|e| panic!("{e}"));
    zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap().extract(dir.join("un")).unwrap();
    std::fs::read_to_string(dir.join("un/SystemStructure.ssd")).unwrap()
}

#[test]
fn an_ssd_with_200k_empty_siblings_or_50k_nested_systems_reads_at_once() {
    let d = tempfile::tempdir().unwrap();
    let text = unpacked(d.path());
    let ssd = d.path().join("un/SystemStructure.ssd");
    // 200k empty elements fescycle does not read, one per line (2 MB): read past, located
    std::fs::write(&ssd, text.replacen("<ssd:Elements>", &format!("<ssd:Elements>\n{}", "<ssd:X/>\n".repeat(200_000)), 1)).unwrap();
    let t0 = Instant::now();
    build(&ssd).unwrap_or_else(|e| panic!("{e}"));
    assert!(t0.elapsed() < BOUND, "200k siblings: {:?}", t0.elapsed());
    // ... and an error after them names its line
    let bad = text.replacen("<ssd:Elements>", &format!("<ssd:Elements>\n{}", "<ssd:X/>\n".repeat(200_000)), 1).replacen(
        "name=\"bike\" type",
        "name=\"bi ke\" type",
        1,
    );
    std::fs::write(&ssd, bad).unwrap();
    let e = timed_err("200k siblings, then a bad name", || build(&ssd));
    assert!(e.contains("element <ssd:Component name=\"bi ke\""), "{e}");
    let line: usize = e.split(':').nth(1).unwrap().trim().parse().unwrap_or_else(|_| panic!("{e}"));
    assert!(line > 200_000, "{e}");
    // 50k nested systems: refused, naming the first nested one
    let nested = format!("{}{}", "<ssd:System name=\"s\"><ssd:Elements>\n".repeat(50_000), "</ssd:Elements></ssd:System>\n".repeat(50_000));
    std::fs::write(&ssd, text.replacen("<ssd:Elements>", &format!("<ssd:Elements>\n{nested}"), 1)).unwrap();
    let e = timed_err("50k nested systems", || build(&ssd));
    assert!(e.contains(":5: element <ssd:System name=\"s\">: nested systems are not supported"), "{e}");
}

#[test]
fn values_in_messages_are_clipped_and_an_overflow_is_named_as_written() {
    let huge = "x".repeat(10 << 20);
    let base = || Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    let with = |name: &str, v: ParamValue| -> String {
        let mut s = base();
        let at = Location { file: "<overrides>".into(), line: 0, key: name.into() };
        s.apply(&[Override::new(VarRef::parse(name, at).unwrap(), v)]);
        match System::build(&s, &opts()) {
            Ok(_) => panic!("{name} accepted"),
            Err(e) => e.to_string(),
        }
    };
    // a 10 MB text value for a Real, an enumeration and a unit: ~60 characters and "..."
    for (name, v) in [
        ("bike.gear_ratio", ParamValue::Text(huge.clone())),
        ("controller.law", ParamValue::Text(huge.clone())),
        ("bike.gear_ratio", ParamValue::Text(format!("1 {huge}"))),
        ("bike.drive_mode", ParamValue::Text(huge.clone())),
    ] {
        let e = with(name, v);
        assert!(e.len() < 600 && e.contains(&format!("{}...", &huge[..60])), "{name}: {} chars: {}", e.len(), &e[..e.len().min(300)]);
    }
    // a 10 MB variable name, written as a key (a sets file's column, a program's override)
    // (and at once: no "did you mean" by edit distance against a 10 MB name, 30 s before)
    let name = format!("bike.{huge}");
    let t0 = Instant::now();
    let e = with(&name, ParamValue::Real(1.0, None));
    assert!(t0.elapsed() < BOUND, "a 10 MB name: {:?}", t0.elapsed());
    assert!(e.len() < 1000 && e.contains("unknown variable"), "{} chars: {}", e.len(), &e[..e.len().min(300)]);
    // a 10 MB name
    let e = Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml"))
        .unwrap()
        .var_ref(&format!("{huge}.x"), Location::default())
        .unwrap_err()
        .to_string();
    assert!(e.len() < 600, "{} chars", e.len());
    // 1e309 (a sets file's cell, a Python string) is named as written
    let v = ParamValue::from_text("1e309");
    assert_eq!(v, ParamValue::Text("1e309".into()));
    let e = with("bike.gear_ratio", v);
    assert!(e.ends_with("bad value for bike.gear_ratio: 1e309 is out of range of a 64-bit float"), "{e}");
    let e = with("bike.gear_ratio", ParamValue::Text("-2e400 deg".into()));
    assert!(e.ends_with("-2e400 is out of range of a 64-bit float"), "{e}");
    // inf written as such stays "not a finite number"
    let e = with("bike.gear_ratio", ParamValue::from_text("inf"));
    assert!(e.ends_with("inf is not a finite number"), "{e}");
}
