//! `isolation = "process"` changes where the FMUs run, not what they compute: ch4.5.2 (four
//! instances, Real and Boolean connections) gives the same results.csv, byte for byte, with
//! every instance in a worker process (set calls pipelined, reads carried by the step).

mod common;

use fescycle::TomlFile;
use fescycle::run::{run, RunOptions};
use fescycle::scenario::{Isolation, Scenario};
use fescycle::system::BuildOptions;

#[test]
fn ch4_5_2_gives_the_same_bytes_in_worker_processes() {
    common::use_this_worker();
    let fmu_dir = common::fmu("fes_bike.fmu").parent().unwrap().to_path_buf();
    let mut s = Scenario::from_file(&fescycle::paths::find_scenario("ch4.5.2").unwrap()).unwrap();
    s.set_stop_time(3.0).unwrap();
    let d = tempfile::tempdir().unwrap();
    let opts = |name: &str| RunOptions {
        out_dir: d.path().join(name),
        build: BuildOptions { fmu_dir: fmu_dir.clone(), metrics: true, ..Default::default() },
    };
    let here = run(&s, &opts("here"), None, &()).unwrap();
    s.isolation = Isolation::Process;
    let there = run(&s, &opts("there"), None, &()).unwrap();
    assert_eq!(there.summary.status, "completed");
    assert_eq!(here.summary.rows, 601);
    let (a, b) = (std::fs::read(&here.csv).unwrap(), std::fs::read(&there.csv).unwrap());
    assert!(a == b, "results.csv differs with isolation = \"process\"");
    assert_eq!(here.summary.metrics, there.summary.metrics);
}
