//! Bad inputs and parameters give fmi2Error with a clear log line; fmi2Reset recovers.

mod common;
use common::*;
use fmi2_export::{Instance, Status};
use fmu_bike::fmu::{vr, BikeFmu};

fn last_error(inst: &Instance<BikeFmu>) -> String {
    inst.log_messages()
        .iter()
        .rev()
        .find(|m| m.0 == Status::Error)
        .map(|m| m.2.clone())
        .unwrap_or_default()
}

fn usable_after_reset(inst: &mut Instance<BikeFmu>) {
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(init(inst, &[]), Status::Ok, "{:?}", inst.log_messages());
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(inst.do_step(t, 0.005), Status::Ok);
        t += 0.005;
    }
    assert!(real(inst, vr::CRANK_SPEED).is_finite());
}

#[test]
fn invalid_parameters_fail_initialisation_naming_the_parameter() {
    let cases: Vec<(P, &str)> = vec![
        (P::R(vr::BODY_MASS, -70.0), "body_mass"),
        (P::R(vr::BODY_HEIGHT, 0.0), "body_height"),
        (P::R(vr::FLYWHEEL_MASS, -5.0), "flywheel_mass"),
        (P::R(vr::FLYWHEEL_RADIUS, -0.2), "flywheel_radius"),
        (P::R(vr::FLYWHEEL_RADIUS, 0.0), "flywheel_radius"),
        (P::R(vr::GEAR_RATIO, 0.0), "gear_ratio"),
        (P::R(vr::GEAR_RATIO, -0.83), "gear_ratio"),
        (P::R(vr::CRANK_LENGTH, 0.0), "crank_length"),
        (P::R(vr::CRANK_LENGTH, -0.14), "crank_length"),
        (P::R(vr::MAX_INTERNAL_STEP, 0.0), "max_internal_step"),
        (P::R(vr::KNEE_DAMPING, -1.0), "knee_damping"),
        (P::I(vr::PASSIVE_MODEL, 7), "passive_model"),
        (P::I(vr::CLUTCH_MODEL, 2), "clutch_model"),
        (P::I(vr::DRIVE_MODE, -1), "drive_mode"),
        (P::R(vr::CLUTCH_TIME_CONSTANT, 0.0), "clutch_time_constant"),
    ];
    let mut inst = Instance::<BikeFmu>::new("bike");
    for (p, name) in cases {
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(init(&mut inst, &[p]), Status::Error, "{name} accepted");
        let msg = last_error(&inst);
        assert!(msg.contains(name) && msg.contains("invalid"), "{name}: {msg}");
        usable_after_reset(&mut inst);
    }
}

#[test]
fn unreachable_crank_fails_with_parameters_and_angles() {
    let mut inst = Instance::<BikeFmu>::new("bike");
    assert_eq!(init(&mut inst, &[P::R(vr::CRANK_X, 0.80)]), Status::Error);
    let msg = last_error(&inst);
    println!("{msg}");
    for needle in ["unreachable", "crank_x = 0.8", "crank_length = 0.14", "crank angles", "158.3..201.7 deg"] {
        assert!(msg.contains(needle), "missing '{needle}' in: {msg}");
    }
    usable_after_reset(&mut inst);
    // a crank circle through the hip
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(init(&mut inst, &[P::R(vr::CRANK_X, 0.05)]), Status::Error);
    assert!(last_error(&inst).contains("closer to the hip"), "{}", last_error(&inst));
    usable_after_reset(&mut inst);
}

#[test]
fn nan_and_absurd_inputs_give_error_and_reset_recovers() {
    let mut inst = new_init(&[]);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Ok);
    assert_eq!(inst.set_real(&[vr::RIGHT_KNEE_EXTENSION_TORQUE], &[f64::NAN]), Status::Error);
    let msg = last_error(&inst);
    assert!(msg.contains("right_knee_extension_torque") && msg.contains("not a finite"), "{msg}");
    usable_after_reset(&mut inst);

    // finite but absurd: rejected by the model's own check at doStep
    let mut inst = new_init(&[]);
    assert_eq!(inst.set_real(&[vr::LOAD_TORQUE], &[1e9]), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Error);
    let msg = last_error(&inst);
    assert!(msg.contains("load_torque"), "{msg}");
    usable_after_reset(&mut inst);

    // NaN parameter
    let mut inst = Instance::<BikeFmu>::new("bike");
    assert_eq!(inst.set_real(&[vr::FLYWHEEL_MASS], &[f64::INFINITY]), Status::Error);
    usable_after_reset(&mut inst);
}

#[test]
fn outputs_readable_after_initialisation_and_state_roundtrip() {
    let mut inst = new_init(&[P::R(vr::INITIAL_CRANK_SPEED, 2.0)]);
    assert!((real(&mut inst, vr::CRANK_ANGLE).to_degrees() - 110.0).abs() < 1e-9);
    assert!(real(&mut inst, vr::CRANK_INERTIA) > 0.05);
    assert_eq!(real(&mut inst, vr::CRANK_SPEED), 2.0);
    let snap = inst.get_fmu_state().ok().unwrap();
    let bytes = Instance::<BikeFmu>::serialize_fmu_state(&snap).unwrap();
    let mut t = 0.0;
    for _ in 0..20 {
        assert_eq!(inst.do_step(t, 0.005), Status::Ok);
        t += 0.005;
    }
    let a = real(&mut inst, vr::CRANK_ANGLE_UNWRAPPED);
    let snap2 = inst.deserialize_fmu_state(&bytes).ok().unwrap();
    assert_eq!(inst.set_fmu_state(&snap2), Status::Ok);
    let mut t = 0.0;
    for _ in 0..20 {
        assert_eq!(inst.do_step(t, 0.005), Status::Ok);
        t += 0.005;
    }
    assert_eq!(real(&mut inst, vr::CRANK_ANGLE_UNWRAPPED), a);
}
