//! Bad inputs and parameters give fmi2Error with a clear log line (a value outside its
//! declared range or items at the call that sets it, a rule across parameters at
//! initialisation); fmi2Reset recovers.

use crate::common::*;
use fmi2_export::{Instance, Status};
use fmu_bike::fmu::{vr, BikeFmu, VARIABLES};

/// Whether `p` lies outside its variable's declared range or items, so that the call that
/// sets it refuses it (else only a rule of the model can refuse it, at initialisation).
fn outside_its_declaration(p: P) -> bool {
    let var = |r: u32| VARIABLES.iter().find(|v| v.vr == r).unwrap();
    match p {
        P::R(r, x) => !var(r).in_range(x),
        P::I(r, k) => !var(r).is_item(k) || !var(r).in_range(k as f64),
        P::B(..) => false,
    }
}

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
    assert!(real(inst, vr::crank_speed).is_finite());
}

#[test]
fn invalid_parameters_are_refused_naming_the_parameter() {
    let cases: Vec<(P, &str)> = vec![
        (P::R(vr::body_mass, -70.0), "body_mass"),
        (P::R(vr::body_mass, -1.0), "body_mass = -1"),
        (P::R(vr::body_height, 0.0), "body_height"),
        (P::R(vr::flywheel_mass, -5.0), "flywheel_mass"),
        (P::R(vr::flywheel_radius, -0.2), "flywheel_radius"),
        (P::R(vr::flywheel_radius, 0.0), "flywheel_radius"),
        (P::R(vr::gear_ratio, 0.0), "gear_ratio"),
        (P::R(vr::gear_ratio, -0.83), "gear_ratio"),
        (P::R(vr::crank_length, 0.0), "crank_length"),
        (P::R(vr::crank_length, -0.14), "crank_length"),
        (P::R(vr::max_internal_step, 0.0), "max_internal_step"),
        (P::R(vr::knee_damping, -1.0), "knee_damping"),
        (P::I(vr::passive_model, 7), "passive_model"),
        (P::I(vr::clutch_model, 3), "clutch_model"),
        (P::R(vr::clutch_drop_out_current, 0.6), "clutch_drop_out_current"),
        (P::I(vr::drive_mode, -1), "drive_mode"),
        (P::R(vr::clutch_time_constant, 0.0), "clutch_time_constant"),
    ];
    let mut inst = Instance::<BikeFmu>::new("bike");
    let mut refused_when_set = 0;
    for (p, name) in cases {
        assert_eq!(inst.reset(), Status::Ok);
        let status = if outside_its_declaration(p) {
            refused_when_set += 1;
            set(&mut inst, &[p])
        } else {
            init(&mut inst, &[p])
        };
        assert_eq!(status, Status::Error, "{name} accepted");
        let msg = last_error(&inst);
        assert!(msg.contains(name) && msg.contains("invalid"), "{name}: {msg}");
        usable_after_reset(&mut inst);
    }
    assert_eq!(refused_when_set, 16, "all but the clutch currents' rule are declared ranges or items");
}

#[test]
fn drive_mode_is_named_by_its_items() {
    let mut inst = Instance::<BikeFmu>::new("bike");
    assert_eq!(inst.set_integer(&[vr::drive_mode], &[2]), Status::Error);
    assert_eq!(last_error(&inst), "fmi2SetInteger: drive_mode = 2 is invalid: allowed 0 (free), 1 (driven)");
    let v = VARIABLES.iter().find(|v| v.name == "drive_mode").unwrap();
    assert_eq!(v.items.iter().map(|i| (i.name, i.value)).collect::<Vec<_>>(), [("free", 0), ("driven", 1)]);
    assert_eq!((v.min, v.max), (0.0, 1.0));
}

#[test]
fn unreachable_crank_fails_with_parameters_and_angles() {
    let mut inst = Instance::<BikeFmu>::new("bike");
    assert_eq!(init(&mut inst, &[P::R(vr::crank_x, 0.80)]), Status::Error);
    let msg = last_error(&inst);
    println!("{msg}");
    for needle in ["unreachable", "crank_x = 0.8", "crank_length = 0.14", "crank angles", "158.3..201.7 deg"] {
        assert!(msg.contains(needle), "missing '{needle}' in: {msg}");
    }
    usable_after_reset(&mut inst);
    // a crank circle through the hip
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(init(&mut inst, &[P::R(vr::crank_x, 0.05)]), Status::Error);
    assert!(last_error(&inst).contains("closer to the hip"), "{}", last_error(&inst));
    usable_after_reset(&mut inst);
}

#[test]
fn nan_and_absurd_inputs_give_error_and_reset_recovers() {
    let mut inst = new_init(&[]);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Ok);
    assert_eq!(inst.set_real(&[vr::right_knee_extension_torque], &[f64::NAN]), Status::Error);
    let msg = last_error(&inst);
    assert!(msg.contains("right_knee_extension_torque") && msg.contains("not a finite"), "{msg}");
    usable_after_reset(&mut inst);

    // finite but absurd: rejected by the model's own check at doStep
    let mut inst = new_init(&[]);
    assert_eq!(inst.set_real(&[vr::load_torque], &[1e9]), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Error);
    let msg = last_error(&inst);
    assert!(msg.contains("load_torque"), "{msg}");
    usable_after_reset(&mut inst);

    // NaN parameter
    let mut inst = Instance::<BikeFmu>::new("bike");
    assert_eq!(inst.set_real(&[vr::flywheel_mass], &[f64::INFINITY]), Status::Error);
    usable_after_reset(&mut inst);
}

#[test]
fn outputs_readable_after_initialisation_and_state_roundtrip() {
    let mut inst = new_init(&[P::R(vr::initial_crank_speed, 2.0)]);
    assert!((real(&mut inst, vr::crank_angle).to_degrees() - 110.0).abs() < 1e-9);
    assert!(real(&mut inst, vr::crank_inertia) > 0.05);
    assert_eq!(real(&mut inst, vr::crank_speed), 2.0);
    let snap = inst.get_fmu_state().ok().unwrap();
    let bytes = Instance::<BikeFmu>::serialize_fmu_state(&snap).unwrap();
    let mut t = 0.0;
    for _ in 0..20 {
        assert_eq!(inst.do_step(t, 0.005), Status::Ok);
        t += 0.005;
    }
    let a = real(&mut inst, vr::crank_angle_unwrapped);
    let snap2 = inst.deserialize_fmu_state(&bytes).ok().unwrap();
    assert_eq!(inst.set_fmu_state(&snap2), Status::Ok);
    let mut t = 0.0;
    for _ in 0..20 {
        assert_eq!(inst.do_step(t, 0.005), Status::Ok);
        t += 0.005;
    }
    assert_eq!(real(&mut inst, vr::crank_angle_unwrapped), a);
}
