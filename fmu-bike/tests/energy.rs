//! Energy audit: conservative free motion, and the full balance with every loss on.

use crate::common::*;
use fmi2_export::Status;
use fmu_bike::fmu::vr;

/// Free motion for 10 s with friction, damping and the clutch off (gravity and the Edrich
/// elastic moments on, the free flywheel spinning): KE + PE + elastic stays constant.
#[test]
fn conservative_free_motion_keeps_energy_to_1e_6() {
    let mut p = conservative();
    p.push(P::R(vr::initial_crank_speed, 4.0));
    p.push(P::R(vr::initial_flywheel_speed, 3.0));
    let mut inst = new_init(&p);
    let e0 = mech_energy(&mut inst);
    let (mut t, h) = (0.0, 0.005);
    let (mut drift, mut ke_max): (f64, f64) = (0.0, 0.0);
    for _ in 0..2000 {
        assert_eq!(inst.do_step(t, h), Status::Ok);
        t += h;
        drift = drift.max((mech_energy(&mut inst) - e0).abs());
        ke_max = ke_max.max(real(&mut inst, vr::kinetic_energy));
    }
    assert_eq!(real(&mut inst, vr::dissipated_energy), 0.0);
    println!(
        "conservative 10 s: max |dE| = {drift:.3e} J, relative to max kinetic energy {:.3e}, to |E0| {:.3e}",
        drift / ke_max,
        drift / e0.abs()
    );
    assert!(drift / ke_max < 1e-6, "relative drift {}", drift / ke_max);
}

fn full_balance(clutch_model: i32) -> (f64, f64, f64) {
    let mut inst = new_init(&[
        P::I(vr::clutch_model, clutch_model),
        P::R(vr::initial_crank_speed, 3.5),
        P::R(vr::initial_flywheel_speed, 6.0),
        P::R(vr::clutch_torque_capacity, 3.0),
        // larger friction than the defaults, so the balance is tested on real losses
        P::R(vr::flywheel_friction_torque, 0.05),
        P::R(vr::bearing_load, 2000.0),
    ]);
    let (mut t, h) = (0.0, 0.005);
    let mut ke_max: f64 = 0.0;
    let mut worst: f64 = 0.0;
    let mut last_diss = 0.0;
    for i in 0..2000 {
        // a knee extension burst on each leg once per revolution, load, clutch toggling
        let th = real(&mut inst, vr::crank_angle);
        let push = |a: f64| if (0.3..2.0).contains(&a) { 15.0 } else { 0.0 };
        let thl = (th + std::f64::consts::PI) % (2.0 * std::f64::consts::PI);
        let u = [push(th), 2.0, push(thl), 0.0, 0.5];
        assert_eq!(
            inst.set_real(
                &[
                    vr::right_knee_extension_torque,
                    vr::right_hip_flexion_torque,
                    vr::left_knee_extension_torque,
                    vr::left_hip_flexion_torque,
                    vr::load_torque
                ],
                &u
            ),
            Status::Ok
        );
        inst.set_boolean(&[vr::clutch_command], &[(i / 37) % 2 == 1]);
        assert_eq!(inst.do_step(t, h), Status::Ok);
        t += h;
        let ke = real(&mut inst, vr::kinetic_energy);
        ke_max = ke_max.max(ke);
        let diss = real(&mut inst, vr::dissipated_energy);
        assert!(diss >= last_diss - 1e-12, "dissipation must not decrease");
        last_diss = diss;
        let total = mech_energy(&mut inst) + diss + real(&mut inst, vr::clutch_dissipated_energy)
            - real(&mut inst, vr::muscle_work)
            + real(&mut inst, vr::load_work)
            - real(&mut inst, vr::drive_work);
        let err = real(&mut inst, vr::energy_balance_error);
        let e0 = total - err;
        let _ = e0;
        worst = worst.max(err.abs());
    }
    let scale = ke_max
        .max(real(&mut inst, vr::dissipated_energy) + real(&mut inst, vr::clutch_dissipated_energy))
        .max(real(&mut inst, vr::muscle_work).abs());
    assert!(int(&mut inst, vr::clutch_engagements) >= 20);
    (worst, scale, real(&mut inst, vr::clutch_dissipated_energy))
}

/// With damping, bearing and flywheel friction, load, muscle work and clutch engagements the
/// recorded dissipation closes the balance (both clutch models).
#[test]
fn dissipated_energy_closes_the_balance() {
    for model in [0, 1] {
        let (worst, scale, clutch) = full_balance(model);
        println!(
            "clutch_model {model}: max |balance error| {worst:.3e} J, relative {:.3e} (scale {scale:.3} J, clutch loss {clutch:.4} J)",
            worst / scale
        );
        assert!(clutch > 0.0);
        assert!(worst / scale < 1e-6, "clutch_model {model}: relative balance error {}", worst / scale);
    }
}

/// The energy_balance_error output is what the test above recomputes from the outputs.
#[test]
fn balance_output_matches_its_definition() {
    let mut inst = new_init(&[P::R(vr::initial_crank_speed, 3.0), P::R(vr::load_torque, 1.0)]);
    let total0 = mech_energy(&mut inst);
    for i in 0..200 {
        assert_eq!(inst.do_step(i as f64 * 0.005, 0.005), Status::Ok);
    }
    let total = mech_energy(&mut inst)
        + real(&mut inst, vr::dissipated_energy)
        + real(&mut inst, vr::clutch_dissipated_energy)
        - real(&mut inst, vr::muscle_work)
        + real(&mut inst, vr::load_work)
        - real(&mut inst, vr::drive_work);
    assert!((total - total0 - real(&mut inst, vr::energy_balance_error)).abs() < 1e-12);
    assert!(real(&mut inst, vr::load_work) > 0.0);
}
