//! FMU-level checks of `fes_muscle` through the safe FMI state machine: bad inputs,
//! saturation warnings, invalid parameters, independence of instances, FMU state.

use fmi2_export::{Instance, Modes, Status};
use fmu_muscle::fmu::{vr, MuscleFmu, MuscleModelKind, VARIABLES};

fn ready(name: &str, reals: &[(u32, f64)], ints: &[(u32, i32)]) -> (Instance<MuscleFmu>, Status) {
    let mut inst = Instance::<MuscleFmu>::new(name);
    for &(r, x) in reals {
        assert_eq!(inst.set_real(&[r], &[x]), Status::Ok);
    }
    for &(r, x) in ints {
        assert_eq!(inst.set_integer(&[r], &[x]), Status::Ok);
    }
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let s = inst.exit_initialization_mode();
    (inst, s)
}

fn get(inst: &mut Instance<MuscleFmu>, r: u32) -> f64 {
    let mut o = [0.0];
    assert_eq!(inst.get_real(&[r], &mut o), Status::Ok);
    o[0]
}

fn warnings(inst: &Instance<MuscleFmu>) -> Vec<String> {
    inst.log_messages().iter().filter(|m| m.0 == Status::Warning).map(|m| m.2.clone()).collect()
}

#[test]
fn value_references_follow_the_layout() {
    let mut seen = std::collections::HashSet::new();
    for v in VARIABLES {
        assert!(seen.insert(v.vr), "duplicate vr {}", v.vr);
        let range = match v.causality {
            fmi2_export::Causality::Parameter => 0..200,
            fmi2_export::Causality::Input => 200..300,
            fmi2_export::Causality::Output => 300..400,
            _ => panic!("unexpected causality"),
        };
        assert!(range.contains(&v.vr), "{} vr {}", v.name, v.vr);
    }
    for name in [
        "model", "frequency", "pulse_width_max", "ferrarin_gain", "ferrarin_time_constant", "d_thr", "d_sat", "k_thr",
        "k_sat", "alpha", "fit_min", "t_fat", "t_rec", "beta", "t_del", "rf_tau_ca", "rf_l_opt", "rf_epsilon", "rf_c",
        "rf_v_max", "rf_f_max", "vs_tau_ca", "vs_l_opt", "vs_epsilon", "vs_c", "vs_v_max", "vs_f_max",
        "rf_hip_moment_arm_model", "rf_hip_moment_arm", "rf_fast_twitch_percent", "rf_a_rel", "rf_b_rel", "rf_width",
        "rf_l_ce_opt", "rf_mass", "vs_fast_twitch_percent", "vs_mass", "aerobic_factor", "fd_p00", "fd_p10", "fd_p01",
        "fd_p20", "fd_p11", "fd_p02", "fd_p30", "fd_p21", "fd_p12", "pulse_width", "knee_angle", "hip_angle",
        "knee_speed", "hip_speed", "knee_extension_torque", "hip_flexion_torque", "applied_pulse_width",
        "rf_activation", "vs_activation", "rf_fitness", "vs_fitness", "rf_force", "vs_force", "rf_length",
        "vs_length", "metabolic_power", "metabolic_energy", "stimulus_count", "mean_burst_pulse_width", "force_drop",
        "force_drop_in_range",
    ] {
        assert!(fmi2_export::by_name(VARIABLES, name).is_some(), "missing {name}");
    }
}

#[test]
fn outputs_readable_after_initialisation() {
    let (mut inst, s) = ready("m", &[(vr::knee_angle, 1.0), (vr::hip_angle, 1.5)], &[]);
    assert_eq!(s, Status::Ok);
    assert_eq!(get(&mut inst, vr::knee_extension_torque), 0.0);
    assert_eq!(get(&mut inst, vr::rf_fitness), 1.0);
    assert!(get(&mut inst, vr::vs_length) > 0.05);
    // resting metabolic rate: 1 W/kg per muscle
    assert!((get(&mut inst, vr::metabolic_power) - (0.0995 + 0.1688)).abs() < 1e-12);
}

#[test]
fn nan_and_infinite_inputs_are_errors_and_reset_recovers() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for input in [vr::pulse_width, vr::knee_angle, vr::hip_angle, vr::knee_speed, vr::hip_speed] {
            let (mut inst, _) = ready("m", &[], &[]);
            assert_eq!(inst.do_step(0.0, 0.005), Status::Ok);
            assert_eq!(inst.set_real(&[input], &[bad]), Status::Error);
            assert!(inst.log_messages().iter().any(|m| m.0 == Status::Error && m.2.contains("not a finite number")));
            // the instance is unusable until reset, then works again
            assert_eq!(inst.do_step(0.005, 0.005), Status::Error);
            assert_eq!(inst.reset(), Status::Ok);
            assert_eq!(inst.set_real(&[vr::pulse_width], &[300.0]), Status::Ok);
            assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
            assert_eq!(inst.enter_initialization_mode(), Status::Ok);
            assert_eq!(inst.exit_initialization_mode(), Status::Ok);
            assert_eq!(inst.do_step(0.0, 0.1), Status::Ok);
            assert!(get(&mut inst, vr::knee_extension_torque) > 0.0);
        }
    }
}

#[test]
fn negative_pulse_width_clamped_to_zero_with_one_warning() {
    let (mut inst, _) = ready("m", &[], &[]);
    assert_eq!(inst.set_real(&[vr::pulse_width], &[-20.0]), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Warning);
    assert_eq!(get(&mut inst, vr::applied_pulse_width), 0.0);
    assert_eq!(get(&mut inst, vr::rf_activation), 0.0);
    for k in 1..10 {
        assert_eq!(inst.do_step(k as f64 * 0.005, 0.005), Status::Ok);
        assert_eq!(get(&mut inst, vr::applied_pulse_width), 0.0);
    }
    let w = warnings(&inst);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("pulse_width") && w[0].contains("negative"), "{}", w[0]);
}

#[test]
fn pulse_width_above_limit_clamped_with_one_warning() {
    let (mut inst, _) = ready("m", &[(vr::pulse_width_max, 400.0)], &[]);
    assert_eq!(inst.set_real(&[vr::pulse_width], &[650.0]), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.005), Status::Warning);
    assert_eq!(get(&mut inst, vr::applied_pulse_width), 400.0);
    assert_eq!(inst.do_step(0.005, 0.005), Status::Ok);
    assert_eq!(get(&mut inst, vr::applied_pulse_width), 400.0);
    // a later negative input warns once for its own kind
    assert_eq!(inst.set_real(&[vr::pulse_width], &[-1.0]), Status::Ok);
    assert_eq!(inst.do_step(0.010, 0.005), Status::Warning);
    assert_eq!(inst.set_real(&[vr::pulse_width], &[9999.0]), Status::Ok);
    assert_eq!(inst.do_step(0.015, 0.005), Status::Ok);
    let w = warnings(&inst);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].contains("exceeds pulse_width_max = 400"), "{}", w[0]);
    // the clamped value drives the model: same as an input of exactly 400
    let (mut a, _) = ready("a", &[(vr::pulse_width_max, 400.0), (vr::pulse_width, 650.0)], &[]);
    let (mut b, _) = ready("b", &[(vr::pulse_width_max, 400.0), (vr::pulse_width, 400.0)], &[]);
    a.do_step(0.0, 0.5);
    b.do_step(0.0, 0.5);
    assert_eq!(get(&mut a, vr::vs_force), get(&mut b, vr::vs_force));
}

fn errors(inst: &Instance<MuscleFmu>) -> String {
    inst.log_messages().iter().filter(|m| m.0 == Status::Error).map(|m| m.2.clone()).collect::<Vec<_>>().join("\n")
}

/// The errors that refuse `reals` and `ints`: each value outside its declared range or items
/// is refused by its own set call (on an instance of its own, so that every one is named);
/// when none is, initialising with them all must fail (a rule across parameters).
fn init_error(reals: &[(u32, f64)], ints: &[(u32, i32)]) -> String {
    let declared = |r: u32| VARIABLES.iter().find(|v| v.vr == r).unwrap();
    let mut refused = Vec::new();
    for &(r, x) in reals.iter().filter(|&&(r, x)| !declared(r).in_range(x)) {
        let mut inst = Instance::<MuscleFmu>::new("m");
        assert_eq!(inst.set_real(&[r], &[x]), Status::Error, "{} = {x}", declared(r).name);
        refused.push(errors(&inst));
    }
    for &(r, k) in ints.iter().filter(|&&(r, k)| !declared(r).is_item(k) || !declared(r).in_range(k as f64)) {
        let mut inst = Instance::<MuscleFmu>::new("m");
        assert_eq!(inst.set_integer(&[r], &[k]), Status::Error, "{} = {k}", declared(r).name);
        refused.push(errors(&inst));
    }
    if !refused.is_empty() {
        return refused.join("\n");
    }
    let (inst, s) = ready("m", reals, ints);
    assert_eq!(s, Status::Error);
    errors(&inst)
}

#[test]
fn invalid_parameters_fail_initialisation_naming_them() {
    let e = init_error(&[(vr::rf_f_max, 0.0)], &[]);
    assert!(e.contains("rf_f_max = 0"), "{e}");
    let e = init_error(&[(vr::vs_f_max, -5.0)], &[]);
    assert!(e.contains("vs_f_max = -5"), "{e}");
    // Moved from the physics modules' checks (now the declared ranges the glue checks).
    let e = init_error(&[(vr::vs_f_max, 0.0)], &[]);
    assert!(e.contains("vs_f_max = 0"), "{e}");
    let e = init_error(&[(vr::vs_f_max, -1.0), (vr::t_fat, 0.0), (vr::d_sat, 100.0)], &[]);
    assert!(e.contains("vs_f_max = -1") && e.contains("t_fat = 0"), "{e}");
    let e = init_error(&[(vr::t_del, 1e-4)], &[]);
    assert!(e.contains("t_del = 0.0001"), "{e}");
    let e = init_error(&[], &[(vr::stimulus_count_mode, 2)]);
    assert!(e.contains("stimulus_count_mode = 2"), "{e}");
    let e = init_error(&[(vr::d_sat, 100.0)], &[]);
    assert!(e.contains("d_sat = 100") && e.contains("d_thr = 122"), "{e}");
    let e = init_error(&[(vr::d_sat, 122.0)], &[]);
    assert!(e.contains("d_sat = 122"), "{e}");
    let e = init_error(&[(vr::t_fat, 0.0)], &[]);
    assert!(e.contains("t_fat = 0"), "{e}");
    let e = init_error(&[(vr::t_fat, -1.0), (vr::rf_tau_ca, 0.0)], &[]);
    assert!(e.contains("t_fat = -1") && e.contains("rf_tau_ca = 0"), "{e}");
    // a value after the last muscle model
    let bad = MuscleModelKind::ITEMS.iter().map(|i| i.value).max().unwrap() + 1;
    let e = init_error(&[], &[(vr::model, bad)]);
    assert!(e.contains(&format!("model = {bad}")), "{e}");
    let e = init_error(&[], &[(vr::rf_hip_moment_arm_model, 7)]);
    assert!(e.contains("rf_hip_moment_arm_model = 7"), "{e}");
    for (r, name) in [
        (vr::pulse_width_max, "pulse_width_max"),
        (vr::frequency, "frequency"),
        (vr::t_rec, "t_rec"),
        (vr::ferrarin_time_constant, "ferrarin_time_constant"),
        (vr::vs_mass, "vs_mass"),
        (vr::max_internal_step, "max_internal_step"),
    ] {
        let e = init_error(&[(r, 0.0)], &[]);
        assert!(e.contains(&format!("{name} = 0")), "{e}");
    }
    // and in the ferrarin model too (all parameters are validated)
    let e = init_error(&[(vr::rf_f_max, 0.0)], &[(vr::model, 1)]);
    assert!(e.contains("rf_f_max"), "{e}");
    // the rules across the Riener parameters too, whichever model is selected
    let e = init_error(&[(vr::d_sat, 100.0)], &[(vr::model, 1)]);
    assert!(e.contains("d_sat = 100") && e.contains("d_thr = 122"), "{e}");
}

#[test]
fn ferrarin_step_response_through_the_fmu() {
    let (mut inst, _) = ready("m", &[(vr::pulse_width, 220.0)], &[(vr::model, 1)]);
    let h = 0.005;
    for k in 0..400 {
        assert_eq!(inst.do_step(k as f64 * h, h), Status::Ok);
        let t = (k + 1) as f64 * h;
        let expect = 8.8 * (1.0 - (-t / 0.45f64).exp());
        assert!((get(&mut inst, vr::knee_extension_torque) - expect).abs() < 1e-9);
        assert_eq!(get(&mut inst, vr::hip_flexion_torque), 0.0);
    }
}

#[test]
fn bursts_counted_through_the_fmu() {
    let (mut inst, _) = ready("m", &[], &[]);
    let pattern = [0.0, 250.0, 250.0, 0.0, 0.0, 300.0, 350.0, 0.0, 400.0];
    for (k, &pw) in pattern.iter().enumerate() {
        inst.set_real(&[vr::pulse_width], &[pw]);
        assert_eq!(inst.do_step(k as f64 * 0.005, 0.005), Status::Ok);
    }
    let mut n = [0];
    inst.get_integer(&[vr::stimulus_count], &mut n);
    assert_eq!(n[0], 3);
    let y = (250.0 + 325.0 + 400.0) / 3.0;
    assert!((get(&mut inst, vr::mean_burst_pulse_width) - y).abs() < 1e-12);
    let c = fmu_muscle::force_drop::ForceDropCoefficients::default();
    assert!((get(&mut inst, vr::force_drop) - c.eval(3.0, y)).abs() < 1e-12);
    let mut b = [false];
    inst.get_boolean(&[vr::force_drop_in_range], &mut b);
    assert!(b[0]);
}

#[test]
fn two_instances_are_independent() {
    let (mut right, _) = ready("right", &[(vr::knee_angle, 1.2), (vr::hip_angle, 1.4)], &[]);
    let (mut left, _) = ready("left", &[(vr::knee_angle, 0.4), (vr::hip_angle, 1.0)], &[]);
    let (mut alone, _) = ready("alone", &[(vr::knee_angle, 1.2), (vr::hip_angle, 1.4)], &[]);
    let h = 0.005;
    for k in 0..600 {
        let t = k as f64 * h;
        let pw = if (k / 100) % 2 == 0 { 300.0 } else { 0.0 };
        right.set_real(&[vr::pulse_width], &[pw]);
        alone.set_real(&[vr::pulse_width], &[pw]);
        left.set_real(&[vr::pulse_width], &[-5.0]); // left warns, right must not
        right.do_step(t, h);
        left.do_step(t, h);
        alone.do_step(t, h);
    }
    for r in [vr::knee_extension_torque, vr::rf_fitness, vr::vs_force, vr::metabolic_energy, vr::force_drop] {
        assert_eq!(get(&mut right, r), get(&mut alone, r));
    }
    assert!(get(&mut right, vr::knee_extension_torque) != 0.0 || get(&mut right, vr::vs_fitness) < 1.0);
    assert_eq!(get(&mut left, vr::knee_extension_torque), 0.0);
    assert_eq!(get(&mut left, vr::vs_fitness), 1.0);
    assert!(warnings(&right).is_empty());
    assert_eq!(warnings(&left).len(), 1);
}

#[test]
fn fmu_state_save_restore_and_serialise() {
    let (mut inst, _) = ready("m", &[(vr::pulse_width, 300.0), (vr::knee_angle, 1.0), (vr::hip_angle, 1.3)], &[]);
    let h = 0.005;
    for k in 0..100 {
        inst.do_step(k as f64 * h, h);
    }
    let snap = inst.get_fmu_state().ok().unwrap();
    let bytes = Instance::<MuscleFmu>::serialize_fmu_state(&snap).unwrap();
    let run = |inst: &mut Instance<MuscleFmu>| {
        for k in 100..200 {
            let pw = if k % 30 < 15 { 300.0 } else { 0.0 };
            inst.set_real(&[vr::pulse_width], &[pw]);
            inst.do_step(k as f64 * h, h);
        }
        [get(inst, vr::knee_extension_torque), get(inst, vr::vs_fitness), get(inst, vr::metabolic_energy), get(inst, vr::force_drop)]
    };
    let first = run(&mut inst);
    assert_eq!(inst.set_fmu_state(&snap), Status::Ok);
    assert_eq!(run(&mut inst), first);
    let de = inst.deserialize_fmu_state(&bytes).ok().unwrap();
    assert_eq!(inst.set_fmu_state(&de), Status::Ok);
    assert_eq!(run(&mut inst), first);
}

#[test]
fn riener_outputs_are_consistent() {
    let knee = 0.9;
    let (mut inst, _) = ready("m", &[(vr::pulse_width, 300.0), (vr::knee_angle, knee), (vr::hip_angle, 1.4)], &[]);
    for k in 0..200 {
        inst.do_step(k as f64 * 0.005, 0.005);
    }
    let frf = get(&mut inst, vr::rf_force);
    let fvs = get(&mut inst, vr::vs_force);
    let ma_rf = -fmu_muscle::geometry::KneeMomentArm::RECTUS_FEMORIS.value(knee);
    let ma_vs = -fmu_muscle::geometry::KneeMomentArm::VASTI.value(knee);
    assert!((get(&mut inst, vr::knee_extension_torque) - (frf * ma_rf + fvs * ma_vs)).abs() < 1e-9);
    assert!((get(&mut inst, vr::hip_flexion_torque) - frf * 0.045).abs() < 1e-12);
    let p = get(&mut inst, vr::metabolic_power);
    assert!((p - get(&mut inst, vr::rf_metabolic_power) - get(&mut inst, vr::vs_metabolic_power)).abs() < 1e-12);
    assert!(p > 0.0995 + 0.1688);
}
