//! An experiment's lists are read in linear time (issue 23, finding 6): a sweep of 100k
//! parameters (one value each, ungrouped, or all in one zip group) is parsed within 5 s; the
//! old code (a scan of the parameters and groups so far for each one) took over 20 s at this
//! size.

#![allow(clippy::result_large_err)]
use fescycle::TomlFile;
use fescycle_experiments::experiment::Experiment;
use std::time::{Duration, Instant};

fn parse(text: &str) -> (fescycle::Result<Experiment>, Duration) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("exp.toml");
    std::fs::write(&p, text).unwrap();
    let t0 = Instant::now();
    let r = Experiment::from_file(&p);
    (r, t0.elapsed())
}

#[test]
fn a_sweep_of_100k_parameters_parses_at_once() {
    let n = 100_000;
    for group in ["", ", group = \"g\""] {
        let params: String = (0..n).map(|k| format!("\"bike.nope{k}\" = {{ values = [1.0]{group} }}\n")).collect();
        let (r, dt) = parse(&format!("base = \"ch4.5.2\"\n[sweep]\n[sweep.parameters]\n{params}"));
        let e = r.map(|e| e.name).map_err(|e| e.to_string());
        assert!(dt < Duration::from_secs(5), "{group:?}: {dt:?} ({e:?})");
    }
    // a parameter named twice (spaces around the name) is found by a hash
    let mut params: String = (0..n).map(|k| format!("\"bike.nope{k}\" = {{ values = [1.0] }}\n")).collect();
    params.push_str("\" bike.nope7\" = { values = [1.0] }\n");
    let (r, dt) = parse(&format!("base = \"ch4.5.2\"\n[sweep]\n[sweep.parameters]\n{params}"));
    let Err(e) = r else { panic!("a parameter swept twice was accepted") };
    let e = e.to_string();
    assert!(e.contains("this parameter is swept twice"), "{e}");
    assert!(dt < Duration::from_secs(5), "{dt:?}");
}
