//! Integrator order, exact handling of non-multiple communication steps, drive mode.

use crate::common::*;
use fmi2_export::{Instance, Status};
use fmu_bike::fmu::BikeFmu;
use fmu_bike::fmu::vr;
use fmu_bike::kinematics::{Geometry, LegKinematics};

/// 10 s free swing (gravity, Edrich elastic + viscous damping), crank angle every 20 ms.
///
/// Coulomb friction is off here: its tanh regularisation (0.01 rad/s) is crossed in about
/// 4 ms at each reversal of the swing, so steps of 2-4 ms are not yet in the asymptotic
/// range with it (measured: it makes the 2->1 ms change 1e4 times smaller than 4->2 ms).
fn trajectory(max_step: f64, order: i32, comm: f64) -> Vec<f64> {
    let mut inst = new_init(&[
        P::R(vr::max_internal_step, max_step),
        P::I(vr::integrator_order, order),
        P::R(vr::initial_crank_speed, 4.0),
        P::R(vr::bearing_friction_coefficient, 0.0),
        P::R(vr::flywheel_friction_torque, 0.0),
    ]);
    let mut out = Vec::new();
    let mut t = 0.0;
    let n = (10.0 / comm).round() as usize;
    for _ in 0..n {
        assert_eq!(inst.do_step(t, comm), Status::Ok);
        t += comm;
        out.push(real(&mut inst, vr::crank_angle_unwrapped));
    }
    out
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Changes of the trajectory when halving the step from `h0` three times.
fn changes(order: i32, h0: f64) -> [f64; 3] {
    let t: Vec<Vec<f64>> = [h0, h0 / 2.0, h0 / 4.0, h0 / 8.0].iter().map(|&h| trajectory(h, order, h0)).collect();
    [max_diff(&t[0], &t[1]), max_diff(&t[1], &t[2]), max_diff(&t[2], &t[3])]
}

/// Halving the internal step changes the trajectory by less than 1/16 of the previous
/// change (the default integrator, 5th order). Its error is at round-off (1e-14 rad) below
/// 2 ms, so the halvings start at 16 ms.
#[test]
fn convergence_ratio_below_one_sixteenth() {
    let d = changes(5, 0.016);
    println!(
        "order 5: changes 16->8 ms {:.3e}, 8->4 ms {:.3e}, 4->2 ms {:.3e} rad; ratios {:.4} {:.4} (1/16 = 0.0625)",
        d[0], d[1], d[2], d[1] / d[0], d[2] / d[1]
    );
    assert!(d[1] < d[0] / 16.0, "ratio {}", d[1] / d[0]);
    assert!(d[2] < d[1] / 16.0, "ratio {}", d[2] / d[1]);
}

/// The RK4 option is really 4th order: observed order log2(change ratio) between 3.8 and 4.2.
#[test]
fn rk4_option_is_fourth_order() {
    let d = changes(4, 0.004);
    let orders = [(d[0] / d[1]).log2(), (d[1] / d[2]).log2()];
    println!("order 4: changes {:.3e} {:.3e} {:.3e} rad; observed orders {:.3} {:.3}", d[0], d[1], d[2], orders[0], orders[1]);
    for o in orders {
        assert!((3.8..4.2).contains(&o), "observed order {o}");
    }
}

/// Drive mode turns the crank at exactly drive_cadence, with a communication step that is not
/// a multiple of the internal step, and the outputs follow the kinematics: exactly with
/// `kinematics = exact`, within the table's error (2e-12 of the range, below 1e-11 rad and rad/s
/// here) with the default table.
#[test]
fn drive_mode_follows_cadence_exactly() {
    for (kinematics, tol) in [(0, 1e-12), (1, 1e-11)] {
        drive_mode_follows_cadence(kinematics, tol);
    }
}

fn drive_mode_follows_cadence(kinematics: i32, tol: f64) {
    let cadence = 35.0 * std::f64::consts::PI / 30.0;
    let th0 = 110f64.to_radians();
    let mut inst = new_init(&[P::I(vr::drive_mode, 1), P::I(vr::clutch_model, 0), P::B(vr::clutch_command, true), P::I(vr::kinematics, kinematics)]);
    let kin = LegKinematics::new(&Geometry::default());
    let h = 0.0037;
    let mut t = 0.0;
    let (mut kmin, mut kmax) = (f64::MAX, f64::MIN);
    for i in 1..=1000 {
        assert_eq!(inst.do_step(t, h), Status::Ok);
        t += h;
        let th = real(&mut inst, vr::crank_angle_unwrapped);
        let expect = th0 + cadence * (i as f64 * h);
        assert!((th - expect).abs() < 1e-10, "{th} vs {expect}");
        assert_eq!(real(&mut inst, vr::crank_speed), cadence);
        assert_eq!(real(&mut inst, vr::crank_acceleration), 0.0);
        let pose = kin.pose(th);
        let knee = real(&mut inst, vr::right_knee_angle);
        assert!((knee - pose.right.knee.v).abs() < tol);
        assert!((real(&mut inst, vr::right_knee_speed) - pose.right.knee.d * cadence).abs() < tol);
        assert!((real(&mut inst, vr::left_hip_angle) - pose.left.hip.v).abs() < tol);
        let wrapped = real(&mut inst, vr::crank_angle);
        assert!((0.0..2.0 * std::f64::consts::PI).contains(&wrapped));
        kmin = kmin.min(knee);
        kmax = kmax.max(knee);
        // coupled flywheel at crank speed / R
        assert!((real(&mut inst, vr::flywheel_speed_referred) - cadence).abs() < 1e-12);
    }
    println!("drive mode knee range {:.1}..{:.1} deg", kmin.to_degrees(), kmax.to_degrees());
    assert!(kmin.to_degrees() > 30.0 && kmax.to_degrees() < 130.0);
    // the drive's work closes the balance
    let err = real(&mut inst, vr::energy_balance_error);
    assert!(err.abs() < 1e-6 * real(&mut inst, vr::drive_work).abs().max(1.0), "{err}");
    assert!(real(&mut inst, vr::drive_work) > 0.0);
}

/// One step of h equals n steps of h/n when h/n is the internal step (no remainder lost).
#[test]
fn uneven_communication_steps_cover_time_exactly() {
    let run = |steps: &[f64]| {
        let mut inst = new_init(&[P::R(vr::initial_crank_speed, 3.0), P::B(vr::flywheel_enabled, false)]);
        let mut t = 0.0;
        for &h in steps {
            assert_eq!(inst.do_step(t, h), Status::Ok);
            t += h;
        }
        real(&mut inst, vr::crank_angle_unwrapped)
    };
    let a = run(&[0.0013, 0.0007, 0.00255, 0.00045]); // 5 ms in odd pieces
    let b = run(&[0.005]);
    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
}

/// The crank table is kept over fmi2Reset: the next initialisation with the same geometry
/// reuses it (a sweep of the controller builds it once), another geometry gets its own, and
/// either run gives what a new instance gives.
#[test]
fn the_crank_table_is_reused_after_a_reset_with_the_same_geometry() {
    let table = |inst: &Instance<BikeFmu>| std::sync::Arc::clone(inst.model().plant().unwrap().crank_table().unwrap());
    let run = |inst: &mut Instance<BikeFmu>| {
        let mut t = 0.0;
        for _ in 0..200 {
            assert_eq!(inst.do_step(t, 0.005), Status::Ok);
            t += 0.005;
        }
        real(inst, vr::crank_angle_unwrapped)
    };
    let mut inst = new_init(&[P::R(vr::initial_crank_speed, 3.0)]);
    let first = table(&inst);
    let a = run(&mut inst);
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(init(&mut inst, &[P::R(vr::initial_crank_speed, 3.0), P::R(vr::knee_damping, 0.5)]), Status::Ok);
    assert!(std::sync::Arc::ptr_eq(&first, &table(&inst)), "the damping is not in the table: reused");
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(init(&mut inst, &[P::R(vr::initial_crank_speed, 3.0)]), Status::Ok);
    assert!(std::sync::Arc::ptr_eq(&first, &table(&inst)));
    assert_eq!(run(&mut inst), a, "the reused table gives the same run");
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(init(&mut inst, &[P::R(vr::initial_crank_speed, 3.0), P::R(vr::crank_x, 0.65)]), Status::Ok);
    assert!(!std::sync::Arc::ptr_eq(&first, &table(&inst)), "another geometry, another table");
    let mut fresh = new_init(&[P::R(vr::initial_crank_speed, 3.0), P::R(vr::crank_x, 0.65)]);
    assert_eq!(run(&mut inst), run(&mut fresh));
}
