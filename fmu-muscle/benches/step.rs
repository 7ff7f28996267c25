//! Cost of one 5 ms doStep of fes_muscle through `fmi2_export::Instance` (Riener and
//! Ferrarin), of the bare physics step (`Quadriceps::advance` over 5 ms), and of the same step
//! through the muscle-model interface by its three possible dispatches: the concrete type, the
//! FMU's enum `SelectedModel`, and a `Box<dyn>`.

use std::hint::black_box;
use fmi2_export::{Instance, Status};
use fmu_muscle::fmu::{vr, MuscleFmu};
use fmu_muscle::fmu::{MuscleParameters, SelectedModel};
use fmu_muscle::geometry::{Joints, Posture};
use fmu_muscle::model::{MuscleModel, MuscleOutputs};
use fmu_muscle::quadriceps::{Quadriceps, RienerParams};

fn instance(model: i32) -> Instance<MuscleFmu> {
    let mut inst = Instance::<MuscleFmu>::new("bench");
    assert_eq!(inst.set_integer(&[vr::model], &[model]), Status::Ok);
    inst.setup_experiment(0.0, None);
    inst.enter_initialization_mode();
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

fn main() {
    divan::main();
}

const H: f64 = 0.005;

fn do_step(b: divan::Bencher, model: i32) {
    let ins = [vr::pulse_width, vr::knee_angle, vr::hip_angle, vr::knee_speed, vr::hip_speed];
    let outs = [vr::knee_extension_torque, vr::hip_flexion_torque, vr::vs_fitness, vr::metabolic_power];
    let mut inst = instance(model);
    let mut k: u64 = 0;
    let mut out = [0.0; 4];
    b.bench_local(|| {
        let phase = (k % 343) as f64 / 343.0 * std::f64::consts::TAU;
        let pw = if phase < 2.0 { 250.0 } else { 0.0 };
        inst.set_real(&ins, &[pw, 1.0 + 0.6 * phase.sin(), 1.4 + 0.3 * phase.cos(), 2.2 * phase.cos(), -0.7 * phase.sin()]);
        let s = inst.do_step(k as f64 * H, H);
        inst.get_real(&outs, &mut out);
        k += 1;
        black_box((s, out))
    });
}

#[divan::bench(name = "doStep 5 ms riener (set 5 + step + get 4)")]
fn riener(b: divan::Bencher) {
    do_step(b, 2);
}

#[divan::bench(name = "doStep 5 ms ferrarin (set 5 + step + get 4)")]
fn ferrarin(b: divan::Bencher) {
    do_step(b, 1);
}

#[divan::bench(name = "Quadriceps::advance 5 ms (physics only)")]
fn quadriceps(b: divan::Bencher) {
    let mut q = Quadriceps::new(RienerParams::default()).unwrap();
    q.set_posture(&posture());
    b.bench_local(|| {
        q.advance(black_box(250.0), H);
        black_box(q.knee_extension_torque())
    });
}

fn posture() -> Posture {
    *RienerParams::default().geometry().set_joints(&Joints { knee_angle: 1.0, hip_angle: 1.4, knee_speed: 1.0, hip_speed: -0.3 })
}

/// What a `Box<dyn>` dispatch would need: an object-safe part of [`MuscleModel`] (the trait
/// itself is not object-safe: `build`, and serde's `DeserializeOwned` for the FMU state).
trait Step {
    fn advance(&mut self, d: f64, h: f64, posture: &Posture);
    fn outputs(&self) -> MuscleOutputs;
}

impl<M: MuscleModel> Step for M {
    fn advance(&mut self, d: f64, h: f64, posture: &Posture) {
        MuscleModel::advance(self, d, h, posture)
    }
    fn outputs(&self) -> MuscleOutputs {
        MuscleModel::outputs(self)
    }
}

/// Advance 5 ms at the posture and read every output, as the FMU's doStep does.
fn through_interface(b: divan::Bencher, m: &mut (impl Step + ?Sized)) {
    let posture = posture();
    b.bench_local(|| {
        m.advance(black_box(250.0), H, black_box(&posture));
        black_box(m.outputs())
    });
}

#[divan::bench(name = "riener 5 ms + outputs, concrete Quadriceps")]
fn concrete(b: divan::Bencher) {
    through_interface(b, &mut Quadriceps::new(RienerParams::default()).unwrap());
}

#[divan::bench(name = "riener 5 ms + outputs, enum SelectedModel")]
fn selected(b: divan::Bencher) {
    through_interface(b, &mut SelectedModel::build(&MuscleParameters::default()).unwrap());
}

#[divan::bench(name = "riener 5 ms + outputs, Box<dyn>")]
fn boxed(b: divan::Bencher) {
    let mut m: Box<dyn Step> = Box::new(Quadriceps::new(RienerParams::default()).unwrap());
    through_interface(b, m.as_mut());
}
