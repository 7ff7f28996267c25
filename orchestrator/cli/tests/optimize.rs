//! `fescycle optimize`: a run stopped after a generation and resumed from its checkpoint gives
//! the same files as an uninterrupted run; failed evaluations keep their message; the
//! shipped optimisation experiments carry the thesis's variables and ranges.

#![allow(clippy::result_large_err)]
// The core's test helpers (one copy for the three crates).
use crate::common;
use fescycle::TomlFile;
use fescycle_experiments::experiment::{shipped, Experiment, Kind};
use std::path::Path;
use std::process::Command;

fn fescycle(args: &[&str]) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_fescycle")).args(args).output().unwrap();
    assert!(o.status.success(), "fescycle {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

const TINY: &str = r#"base = "example"
stop_time = 1.0
metrics_from_time = 0.5
[optimize]
algorithm = "ALG"
generations = 3
population = 4
seed = 11
objectives = OBJ
reference_point = REF
[optimize.variables]
"controller.k3_output_gain" = { from = 100, to = 250, label = "K3" }
"controller.k4_reference_pulse_width" = { from = 100, to = 300, label = "K4" }
"#;

fn tiny(dir: &Path, alg: &str) -> std::path::PathBuf {
    let (obj, rf) = if alg == "ga" {
        ("[\"cadence_mse\"]", "[10.0]")
    } else {
        ("[\"thesis_percentage_error\", \"thesis_mean_pulse_width_us\"]", "[200.0, 400.0]")
    };
    let p = dir.join(format!("tiny-{alg}.toml"));
    std::fs::write(&p, TINY.replace("ALG", alg).replace("OBJ", obj).replace("REF", rf)).unwrap();
    p
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn stopped_and_resumed_equals_uninterrupted() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    for alg in ["ga", "nsga2", "moga"] {
        let exp = tiny(d.path(), alg);
        let e = exp.to_str().unwrap();
        let a = d.path().join(format!("{alg}-a"));
        let b = d.path().join(format!("{alg}-b"));
        fescycle(&["optimize", e, "--out", a.to_str().unwrap(), "--quiet", "--jobs", "2"]);
        fescycle(&["optimize", e, "--out", b.to_str().unwrap(), "--quiet", "--jobs", "2", "--stop-after", "1"]);
        assert!(!b.join("result.json").exists());
        let ev = String::from_utf8(read(&b.join("evaluations.csv"))).unwrap();
        assert_eq!(ev.lines().count(), 1 + 4, "{alg}: one generation of 4 before the stop");
        // a killed generation's rows are dropped on resume: fake one
        std::fs::write(b.join("evaluations.csv"), format!("{ev}1,0,1,2,3,completed,,\n")).unwrap();
        fescycle(&["optimize", e, "--out", b.to_str().unwrap(), "--quiet", "--jobs", "1", "--resume"]);
        for f in ["evaluations.csv", "history.csv", "checkpoint.bin", "result.json"] {
            assert!(read(&a.join(f)) == read(&b.join(f)), "{alg}: {f} differs between the uninterrupted and the resumed run");
        }
        let ev = String::from_utf8(read(&a.join("evaluations.csv"))).unwrap();
        assert_eq!(ev.lines().count(), 1 + 12);
        let r: serde_json::Value = serde_json::from_slice(&read(&a.join("result.json"))).unwrap();
        assert!(r["chosen"].is_object(), "{alg}: {r}");
        assert!(r["chosen_metrics"]["cadence_mse"].is_number());
        assert!(a.join("figures").join("convergence_cadence_mse.svg").is_file() || alg != "ga");
        assert!(a.join("figures").join("pareto.svg").is_file() || alg == "ga");
        // without --resume an existing checkpoint is never overwritten
        let o = Command::new(env!("CARGO_BIN_EXE_fescycle")).args(["optimize", e, "--out", a.to_str().unwrap()]).output().unwrap();
        assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--resume"));
    }
}

#[test]
fn failed_evaluations_keep_their_message() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("reach.toml");
    std::fs::write(
        &p,
        "base = \"example\"\nstop_time = 1.0\nmetrics_from_time = 0.5\n[optimize]\nalgorithm = \"ga\"\ngenerations = 2\npopulation = 6\nseed = 3\nobjectives = [\"thesis_mean_pulse_width_us\"]\n[optimize.variables]\n\"bike.crank_x\" = { from = 0.6, to = 0.95 }\n",
    )
    .unwrap();
    let out = d.path().join("out");
    fescycle(&["optimize", p.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    let mut r = csv::Reader::from_path(out.join("evaluations.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 12);
    let failed: Vec<&csv::StringRecord> = rows.iter().filter(|r| &r[4] == "failed").collect();
    let ok = rows.iter().filter(|r| &r[4] == "completed").count();
    assert!(!failed.is_empty() && ok > 0, "{rows:?}");
    for f in &failed {
        assert_eq!(&f[3], "inf");
        assert!(f[5].contains("unreachable crank geometry"), "{}", &f[5]);
        let x: f64 = f[2].parse().unwrap();
        assert!(x > 0.75, "crank_x {x} failed");
    }
    let res: serde_json::Value = serde_json::from_slice(&read(&out.join("result.json"))).unwrap();
    assert_eq!(res["failed_evaluations"].as_u64().unwrap() as usize, failed.len());
}

#[test]
fn shipped_optimisations_have_the_thesis_variables_and_ranges() {
    let k11: [(&str, f64, f64); 11] = [
        ("controller.k1_error_gain", 0.0005, 0.05),
        ("controller.k2_change_gain", 0.0005, 0.05),
        ("controller.k3_output_gain", 100.0, 250.0),
        ("controller.k4_reference_pulse_width", 100.0, 300.0),
        ("controller.favsf", 0.1, 0.99),
        ("controller.k6_output_min", -1.0, 0.0),
        ("controller.k7_output_max", 0.0, 1.0),
        ("controller.push_start", 0.0, 60.0),
        ("controller.push_end", 70.0, 150.0),
        ("bike.flywheel_mass", 3.0, 6.0),
        ("controller.clutch_activation_time", 1.0, 3.0),
    ];
    for (name, nvars, gens, alg) in [
        ("ch6.2-ga5", 5, 60, "ga"),
        ("ch6.2-ga11", 11, 100, "ga"),
        ("ch6.3-moga", 11, 100, "moga"),
        ("ch6.3-nsga2", 11, 100, "nsga2"),
    ] {
        let e = Experiment::from_file(&shipped().dir.join(format!("{name}.toml"))).unwrap();
        let Kind::Optimize(o) = &e.kind else { panic!("{name}") };
        assert_eq!(o.variables.len(), nvars, "{name}");
        for (v, (n, lo, hi)) in o.variables.iter().zip(&k11) {
            assert_eq!((v.name().as_str(), v.lower, v.upper), (*n, *lo, *hi), "{name}");
        }
        for v in &o.variables {
            let deg = v.variable == "push_start" || v.variable == "push_end";
            assert_eq!(v.unit.as_deref(), if deg { Some("deg") } else { None }, "{name} {}", v.name());
        }
        assert_eq!(o.config.generations, gens, "{name}");
        let pop = match (&o.config.algorithm, alg) {
            (fes_optim::Algorithm::Ga(g), "ga") | (fes_optim::Algorithm::Moga(g), "moga") => {
                assert_eq!((g.bits_per_variable, g.crossover_probability, g.mutation_probability), (20, 0.8, 0.01));
                g.population
            }
            (fes_optim::Algorithm::Nsga2(n), "nsga2") => n.population,
            (a, _) => panic!("{name}: {a:?}"),
        };
        assert_eq!(pop, 40, "{name}");
        let metrics: Vec<&str> = o.objectives.iter().map(|x| x.metric.as_str()).collect();
        if alg == "ga" {
            assert_eq!(metrics, ["cadence_mse"]);
        } else {
            assert_eq!(metrics, ["thesis_percentage_error", "thesis_efficiency_percent"]);
            assert_eq!(o.objectives[1].apply(Some(8.17)).unwrap(), 100.0 / 8.17);
            // a stalled crank is infeasible, not "efficient"
            assert_eq!(o.constraints.len(), 1, "{name}");
            let c = &o.constraints[0];
            assert!(c.check(Some(35.0)).is_ok() && c.check(Some(40.0)).is_ok());
            let e = c.check(Some(2.5)).unwrap_err();
            assert!(e.contains("infeasible: mean_cadence_rpm = 2.5 must be in [30, 40]"), "{e}");
            assert!(c.check(Some(41.0)).is_err() && c.check(None).is_err() && c.check(Some(f64::NAN)).is_err());
        }
        assert_eq!(e.base.stop_time, 10.0);
    }
}

#[test]
fn constraints_with_unknown_metrics_or_no_bounds_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let head = "base = \"example\"\n[optimize]\nalgorithm = \"ga\"\ngenerations = 1\nobjectives = [\"cadence_mse\"]\n";
    for (c, want) in [
        ("[{ metric = \"mean_cadense_rpm\", min = 30.0 }]", "unknown metric \"mean_cadense_rpm\""),
        ("[{ metric = \"mean_cadence_rpm\" }]", "a constraint needs a finite min, max or both"),
        ("[{ metric = \"mean_cadence_rpm\", min = 40.0, max = 30.0 }]", "with min <= max"),
    ] {
        let f = d.path().join("c.toml");
        std::fs::write(&f, format!("{head}constraints = {c}\n[optimize.variables]\n\"bike.gear_ratio\" = {{ from = 0.5, to = 1.0 }}\n")).unwrap();
        let e = Experiment::from_file(&f).unwrap_err().to_string();
        assert!(e.contains("c.toml:6") && e.contains("optimize.constraints[0]") && e.contains(want), "{e}");
    }
}
