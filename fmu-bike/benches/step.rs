//! Cost of one 5 ms fmi2DoStep of fes_bike through the safe FMI state machine (with the
//! set/get a master does each step), and of the bare physics step.

use fmi2_export::{Instance, Status};
use fmu_bike::crank_terms::{CrankTable, Kinematics};
use fmu_bike::dynamics::{Inputs, Plant, PlantParams};
use fmu_bike::fmu::{vr, BikeFmu};
use std::hint::black_box;

/// A crude cadence loop so the crank keeps pedalling at about 35 rpm however long it runs.
fn knee_torque(angle: f64, speed: f64) -> f64 {
    let err = 35.0 * std::f64::consts::PI / 30.0 - speed;
    if (0.2..2.2).contains(&angle) { (20.0 + 30.0 * err).clamp(0.0, 40.0) } else { 0.0 }
}

fn instance(clutch_model: i32) -> Instance<BikeFmu> {
    let mut inst = Instance::<BikeFmu>::new("bench");
    assert_eq!(inst.set_integer(&[vr::clutch_model], &[clutch_model]), Status::Ok);
    assert_eq!(inst.set_real(&[vr::initial_crank_speed], &[3.7]), Status::Ok);
    inst.setup_experiment(0.0, None);
    inst.enter_initialization_mode();
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

fn bench_fmu(b: divan::Bencher, clutch_model: i32) {
    let mut inst = instance(clutch_model);
    let mut t = 0.0;
    let mut k = 0u64;
    let mut out = [0.0; 3];
    let outs = [vr::crank_angle, vr::crank_speed, vr::flywheel_speed_referred];
    let ins = [vr::right_knee_extension_torque, vr::left_knee_extension_torque];
    b.bench_local(|| {
            inst.get_real(&outs, &mut out);
            let left = (out[0] + std::f64::consts::PI) % (2.0 * std::f64::consts::PI);
            inst.set_real(&ins, &[knee_torque(out[0], out[1]), knee_torque(left, out[1])]);
            // engage when the crank is faster than the referred flywheel, every other tick
            inst.set_boolean(&[vr::clutch_command], &[k % 2 == 0 && out[1] > out[2]]);
            let s = inst.do_step(t, 0.005);
            debug_assert_eq!(s, Status::Ok);
            t += 0.005;
            k += 1;
            black_box(s)
    });
}

fn main() {
    divan::main();
}

#[divan::bench(name = "fes_bike doStep 5 ms (rigid clutch, set+get)")]
fn do_step_rigid(b: divan::Bencher) {
    bench_fmu(b, 0);
}

#[divan::bench(name = "fes_bike doStep 5 ms (friction clutch, set+get)")]
fn do_step_friction(b: divan::Bencher) {
    bench_fmu(b, 1);
}

fn plant(kinematics: Kinematics) -> Plant {
    Plant::new(PlantParams { initial_crank_speed: 3.7, kinematics, ..Default::default() }).unwrap()
}

fn plant_step(b: divan::Bencher, kinematics: Kinematics) {
    let plant = plant(kinematics);
    let u = Inputs { right_knee_extension_torque: 10.0, ..Default::default() };
    b.with_inputs(|| plant.clone()).bench_local_refs(|p| p.step(black_box(0.005), &u));
}

#[divan::bench(name = "plant step 5 ms (physics only, kinematics tabulated)")]
fn plant_step_tabulated(b: divan::Bencher) {
    plant_step(b, Kinematics::Tabulated);
}

#[divan::bench(name = "plant step 5 ms (physics only, kinematics exact)")]
fn plant_step_exact(b: divan::Bencher) {
    plant_step(b, Kinematics::Exact);
}

fn plant_eval(b: divan::Bencher, kinematics: Kinematics) {
    let plant = plant(kinematics);
    let u = Inputs { right_knee_extension_torque: 10.0, ..Default::default() };
    let x = plant.x;
    b.bench_local(|| black_box(plant.eval(black_box(&x), plant.clutch.coupling, 0.0, &u)));
}

#[divan::bench(name = "plant derivatives, one evaluation (kinematics tabulated)")]
fn plant_eval_tabulated(b: divan::Bencher) {
    plant_eval(b, Kinematics::Tabulated);
}

#[divan::bench(name = "plant derivatives, one evaluation (kinematics exact)")]
fn plant_eval_exact(b: divan::Bencher) {
    plant_eval(b, Kinematics::Exact);
}

#[divan::bench(name = "crank table built at initialisation (1024 exact poses)")]
fn table_build(b: divan::Bencher) {
    let g = fmu_bike::kinematics::Geometry::default();
    let passive = fmu_bike::passive::PassiveParams::default();
    b.bench_local(|| black_box(CrankTable::new(&g, &passive, 9.81)));
}
