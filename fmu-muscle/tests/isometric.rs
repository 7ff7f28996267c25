//! The thesis's isometric check (chapter 4.4, Figures 4.5-4.8): a freely swinging shank,
//! starting at 85 deg knee flexion, stimulated at 220 us and 33 Hz, driven through the FMU
//! (`fmi2_export::Instance`) with 5 ms communication steps. The pendulum lives in this test:
//! thigh horizontal and fixed (hip flexion 90 deg), shank + foot (Winter anthropometrics,
//! 70 kg, 1.80 m, foot rigid at 90 deg), gravity, the paraplegic passive knee moment of Edrich
//! (thesis eq. 4.14, Table 4.1, ankle 0 deg, hip 90 deg) and knee damping 1.0 N m s/rad
//! (chapter 4.2.3), integrated with RK4 at 1 ms holding the muscle torque over each step.

use fmi2_export::{Instance, Status};
use fmu_muscle::fmu::{vr, MuscleFmu};

const G: f64 = 9.81;

struct Shank {
    /// Moment of inertia about the knee (kg m^2).
    j: f64,
    /// m g l of shank + foot about the knee (N m).
    mgl: f64,
    damping: f64,
    hip_deg: f64,
}

impl Shank {
    fn winter() -> Self {
        let (h, m): (f64, f64) = (1.80, 70.0);
        let (ls, ms) = (0.246 * h, 0.0465 * m);
        let (lf, mf, hf) = (0.152 * h, 0.0145 * m, 0.039 * h);
        let cs = 0.433 * ls;
        let is = ms * (0.302 * ls).powi(2) + ms * cs * cs;
        // foot centre of mass: below the ankle by half the foot height, ahead by 0.25 foot length
        let (ax, ay) = (ls + 0.5 * hf, 0.25 * lf);
        let rf2 = ax * ax + ay * ay;
        let i_f = mf * (0.475 * lf).powi(2) + mf * rf2;
        Shank { j: is + i_f, mgl: G * (ms * cs + mf * ax), damping: 1.0, hip_deg: 90.0 }
    }

    /// Flexion-positive knee acceleration at knee angle `phi` (rad, 0 straight, pi/2 hanging).
    fn accel(&self, phi: f64, w: f64, extension_torque: f64) -> f64 {
        let deg = phi.to_degrees();
        // Edrich et al. (thesis eq. 4.14, Table 4.1, knee column), angles in degrees, N m,
        // flexion positive; distal (ankle) 0, proximal (hip) hip_deg.
        let elastic = (2.2 - 0.017 * 0.0 - 0.05 * deg).exp() - (-6.4 + 0.067 * deg - 0.009 * self.hip_deg).exp()
            + (1.2 - 0.2 * deg).exp();
        let gravity = self.mgl * phi.cos();
        (gravity + elastic - self.damping * w - extension_torque) / self.j
    }

    /// RK4 over `h` holding the muscle torque.
    fn step(&self, phi: &mut f64, w: &mut f64, torque: f64, h: f64) {
        let f = |p: f64, v: f64| (v, self.accel(p, v, torque));
        let (k1p, k1v) = f(*phi, *w);
        let (k2p, k2v) = f(*phi + 0.5 * h * k1p, *w + 0.5 * h * k1v);
        let (k3p, k3v) = f(*phi + 0.5 * h * k2p, *w + 0.5 * h * k2v);
        let (k4p, k4v) = f(*phi + h * k3p, *w + h * k3v);
        *phi += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        *w += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
}

struct Trace {
    t: Vec<f64>,
    torque: Vec<f64>,
    knee_deg: Vec<f64>,
    fitness: Vec<f64>,
}

fn run(model: i32, seconds: f64) -> Trace {
    let shank = Shank::winter();
    let mut inst = Instance::<MuscleFmu>::new("leg");
    assert_eq!(inst.set_integer(&[vr::model], &[model]), Status::Ok);
    let (mut phi, mut w) = (85f64.to_radians(), 0.0);
    let hip = shank.hip_deg.to_radians();
    assert_eq!(
        inst.set_real(&[vr::pulse_width, vr::knee_angle, vr::hip_angle, vr::knee_speed, vr::hip_speed], &[220.0, phi, hip, w, 0.0]),
        Status::Ok
    );
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let h = 0.005;
    let n = (seconds / h).round() as usize;
    let mut tr = Trace { t: vec![], torque: vec![], knee_deg: vec![], fitness: vec![] };
    let mut torque = [0.0; 2];
    for k in 0..n {
        let t = k as f64 * h;
        assert_eq!(inst.set_real(&[vr::knee_angle, vr::knee_speed], &[phi, w]), Status::Ok);
        assert_eq!(inst.do_step(t, h), Status::Ok);
        // the muscle torque over [t, t+h] is the FMU's output at t + h (Gauss-Seidel, muscle first)
        inst.get_real(&[vr::knee_extension_torque, vr::vs_fitness], &mut torque);
        for _ in 0..5 {
            shank.step(&mut phi, &mut w, torque[0], h / 5.0);
        }
        tr.t.push(t + h);
        tr.torque.push(torque[0]);
        tr.knee_deg.push(phi.to_degrees());
        tr.fitness.push(torque[1]);
    }
    tr
}

fn at(tr: &Trace, t: f64) -> usize {
    tr.t.iter().position(|&x| x >= t - 1e-9).unwrap()
}

/// Time at which the torque first reaches `frac` of its value at `t_ref`.
fn rise_time(tr: &Trace, frac: f64, t_ref: f64) -> f64 {
    let target = frac * tr.torque[at(tr, t_ref)];
    tr.t[tr.torque.iter().position(|&x| x >= target).unwrap()]
}

#[test]
fn isometric_swinging_shank_ferrarin_vs_riener() {
    let fe = run(1, 20.0);
    let ri = run(2, 20.0);
    for (name, tr) in [("ferrarin", &fe), ("riener", &ri)] {
        let s: Vec<String> = [0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 15.0, 20.0]
            .iter()
            .map(|&t| {
                let i = at(tr, t);
                format!("t {t}: {:.3} N m, knee {:.1} deg, fit {:.4}", tr.torque[i], tr.knee_deg[i], tr.fitness[i])
            })
            .collect();
        println!("{name}:\n  {}", s.join("\n  "));
        println!("  63% rise {:.3} s, 90% rise {:.3} s", rise_time(tr, 0.632, 2.0), rise_time(tr, 0.9, 2.0));
    }
    // Ferrarin: 0.04 * 220 = 8.8 N m steady, 1 - exp(-t/0.45)
    let i2 = at(&fe, 2.0);
    assert!((fe.torque[i2] - 8.8 * (1.0 - (-2.0f64 / 0.45).exp())).abs() < 1e-9);
    assert!((fe.torque[at(&fe, 20.0)] - 8.8).abs() < 1e-6);
    // Riener: same magnitude as Ferrarin at 2 s (within a factor of 2)
    let r2 = ri.torque[at(&ri, 2.0)];
    let ratio = r2 / fe.torque[i2];
    println!("riener / ferrarin at 2 s: {ratio:.3}");
    assert!(ratio > 0.5 && ratio < 2.0, "ratio {ratio}");
    // Riener responds faster: 63 % of its 2 s value in well under Ferrarin's 0.45 s
    let (rf, rr) = (rise_time(&fe, 0.632, 2.0), rise_time(&ri, 0.632, 2.0));
    assert!((rf - 0.45).abs() < 0.01, "ferrarin 63 % rise {rf}");
    assert!(rr < 0.5 * rf, "rise riener {rr} ferrarin {rf}");
    assert!(ri.torque[at(&ri, 0.2)] > 2.0 * fe.torque[at(&fe, 0.2)]);
    // Riener settles within about 2 s: varies by less than 3 % over [2, 3] s
    let window: Vec<f64> = ri.torque[at(&ri, 2.0)..at(&ri, 3.0)].to_vec();
    let (lo, hi) = window.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!((hi - lo) / r2 < 0.03, "not settled: {lo}..{hi}");
    // ...then decays as fitness falls
    let r20 = ri.torque[at(&ri, 20.0)];
    let f20 = ri.fitness[at(&ri, 20.0)];
    assert!(f20 < 0.95 && ri.fitness[at(&ri, 2.0)] > f20);
    assert!(r20 < 0.99 * r2, "torque 2 s {r2}, 20 s {r20}");
    let mut prev = f64::MAX;
    for t in [3.0, 5.0, 10.0, 15.0, 20.0] {
        let x = ri.torque[at(&ri, t)];
        assert!(x < prev, "torque not decaying at {t}");
        prev = x;
    }
    // and the knee angle falls back (more flexion) as the torque decays
    assert!(ri.knee_deg[at(&ri, 20.0)] > ri.knee_deg[at(&ri, 3.0)]);
}

/// Truly isometric Riener torque at fixed knee angles (hip 90 deg) after 2 s at 220 us, with
/// its breakdown, to compare its magnitude with Ferrarin's 8.8 N m.
#[test]
fn riener_isometric_torque_magnitude_at_fixed_angles() {
    use fmu_muscle::geometry::Joints;
    use fmu_muscle::quadriceps::{Quadriceps, RienerParams};
    let mut torques = Vec::new();
    for knee_deg in [0.0f64, 20.0, 45.0, 60.0, 85.0] {
        let p = RienerParams::default();
        let mut q = Quadriceps::new(p).unwrap();
        q.set_posture(p.geometry().set_joints(&Joints { knee_angle: knee_deg.to_radians(), hip_angle: 90f64.to_radians(), ..Default::default() }));
        q.advance(220.0, 2.0);
        let (frf, fvs) = q.forces();
        let t = q.knee_extension_torque();
        println!(
            "knee {knee_deg:>4} deg: torque {t:.2} N m | a_fat {:.4} | RF l {:.4} m f_fl {:.3} F {:.0} N ma {:.4} m | VS l {:.4} m f_fl {:.3} F {:.0} N ma {:.4} m",
            q.vs.activation(),
            q.rf_kin.path.length,
            q.rf_kin.f_fl,
            frf,
            -q.rf_kin.path.knee_moment_arm,
            q.vs_kin.path.length,
            q.vs_kin.f_fl,
            fvs,
            -q.vs_kin.path.knee_moment_arm
        );
        torques.push(t);
    }
    // Same order of magnitude as Ferrarin's 8.8 N m over the working range 20-85 deg, but
    // 1.5-2.6 times larger (peak near 45 deg): the vasti (F_max 2340 N) give ~85 % of it.
    // Reported, not tuned away.
    for &t in &torques[1..] {
        assert!(t > 1.2 * 8.8 && t < 3.0 * 8.8, "{t}");
    }
    assert!(torques[0] < torques[1] && torques[2] > torques[4]);
}
