//! 1000 instantiate/free cycles per FMU without growth in resident memory. A test binary of
//! its own, with one test, so no other test allocates in the process while it measures.

use conformance::{case, initialise, load, rss_kb};
use fmi::fmi2::instance::{CoSimulation, Common};

const H: f64 = 0.005;

fn instantiate_free_cycles_do_not_grow(id: &str) {
    let c = case(id);
    let import = load(id);
    let cycle = || {
        let mut inst = import.instantiate_cs("cycle", false, false).expect("instantiate");
        initialise(&mut inst, &import, &c, c.parameter.1);
        inst.do_step(0.0, H, true).unwrap();
        let s = inst.get_fmu_state().unwrap();
        let _ = inst.serialize_fmu_state(&s).unwrap();
        drop(inst); // fmi2FreeFMUstate + fmi2FreeInstance
    };
    for _ in 0..50 {
        cycle();
    }
    let before = rss_kb();
    for _ in 0..1000 {
        cycle();
    }
    let grown = rss_kb().saturating_sub(before);
    assert!(grown < 2048, "{id}: resident memory grew by {grown} kB over 1000 instantiate/free cycles");
}


#[test]
fn instantiate_free_1000_cycles_without_memory_growth() {
    for id in ["fes_bike", "fes_muscle", "fes_controller"] {
        instantiate_free_cycles_do_not_grow(id);
    }
}
