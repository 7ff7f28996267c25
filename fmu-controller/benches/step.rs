//! One 5 ms doStep through the FMI state machine, and one controller tick per configuration.

use std::hint::black_box;
use fmi2_export::{Instance, Status};
use fmu_controller::clutch::ClutchLogicKind;
use fmu_controller::controller::{Controller, ControllerParams, Inputs, Law};
use fmu_controller::fmu::{vr, ControllerFmu};

fn main() {
    divan::main();
}

#[divan::bench(name = "doStep 5 ms (fuzzy cadence law + fuzzy crank clutch)")]
fn do_step(b: divan::Bencher) {
    let mut inst = Instance::<ControllerFmu>::new("bench");
    inst.setup_experiment(0.0, None);
    inst.enter_initialization_mode();
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let mut t = 0.0;
    let mut k = 0u64;
    b.bench_local(|| {
        // Sweep the crank so both legs pass through push and rest.
        let angle = (k % 1000) as f64 * 0.00628;
        inst.set_real(&[vr::crank_angle, vr::crank_speed, vr::flywheel_speed], &[angle, 3.5, 4.0]);
        let s = inst.do_step(t, 0.005);
        t += 0.005;
        k += 1;
        let mut out = [0.0; 2];
        inst.get_real(&[vr::right_pulse_width, vr::left_pulse_width], &mut out);
        black_box((s, out))
    });
}

fn tick(b: divan::Bencher, law: Law, logic: ClutchLogicKind) {
    let p = ControllerParams { law, clutch_logic: logic, clutch_activation_time: 0.0, ..Default::default() };
    let mut ctl = Controller::new(p, 0.0).unwrap();
    let mut inp = Inputs { crank_speed: 3.5, flywheel_speed: 4.0, knee_speed: [1.0, -1.0], ..Default::default() };
    let mut k = 0u64;
    b.bench_local(|| {
        // Right leg in push (angle 10-122 deg) on most ticks here, left at rest.
        inp.crank_angle = 0.5 + (k % 100) as f64 * 0.01;
        inp.crank_speed = 3.5 + 0.3 * ((k % 37) as f64 / 37.0 - 0.5);
        k += 1;
        black_box(*ctl.tick(black_box(&inp)))
    });
}

#[divan::bench(name = "tick: fuzzy law + fuzzy_crank")]
fn fuzzy_crank(b: divan::Bencher) {
    tick(b, Law::Fuzzy, ClutchLogicKind::FuzzyCrank);
}

#[divan::bench(name = "tick: fuzzy law + fuzzy_knee")]
fn fuzzy_knee(b: divan::Bencher) {
    tick(b, Law::Fuzzy, ClutchLogicKind::FuzzyKnee);
}

#[divan::bench(name = "tick: pid law + boolean_crank")]
fn pid_boolean(b: divan::Bencher) {
    tick(b, Law::Pid, ClutchLogicKind::BooleanCrank);
}
