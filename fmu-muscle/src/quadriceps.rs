//! The Riener quadriceps of one leg: rectus femoris (RF) and vasti (VS), thesis chapter 4.4,
//! Figure 4.4, Table 4.3, with the Umberger energy model of chapter 4.3.
//!
//! Signal chain per muscle (Figure 4.1, 4.3):
//! pulse width `d` -> recruitment `a_r(d)` (eq. 4.1) x frequency factor `a_f(f)` (eq. 4.2)
//! = `a_rf` -> delay `T_del` -> calcium dynamics (eq. 4.3) `a_cal` -> fatigued activation
//! `a_fat = a_cal fit` (eq. 4.6), with `fit` from eqs. 4.4-4.5 driven by `a_cal` ->
//! `F = F_max a_fat f_fl(l) f_fv(v)` (eqs. 4.7, 4.9) -> joint moments through the moment
//! arms (eqs. 4.11-4.13).
//!
//! The posture (joint angles and speeds, and the muscle paths at them: [`QuadricepsGeometry`],
//! which the FMU computes for every model) and the pulse width are held over a
//! communication step (zero-order hold). Time advances in pieces that never cross the cells
//! of the internal grid `dt <= max_internal_step` (chosen so that `T_del` is a whole number
//! of cells; see [`crate::delay`]), so any step `h > 0` is handled exactly. Over each piece the
//! calcium lags are solved exactly (constant input), fitness by classical RK4 using the exact
//! calcium activation at the piece's start, middle and end, and the metabolic energy by the
//! trapezoidal rule.

use crate::activation::{fatigue_lambda, fitness_rate, frequency_factor, ActivationParams, Calcium, Recruitment};
use crate::contraction::{force_length, force_velocity, MuscleParams};
use crate::delay::DelayLine;
use crate::energy::{EnergyCoefficients, EnergyParams, MuscleWork};
use crate::fmu::MuscleParameters;
use crate::geometry::{HipMomentArm, Joints, KneeMomentArm, MusclePath, Posture, QuadricepsGeometry};
use crate::model::{MuscleModel, MuscleOutputs, PerMuscle};
use serde::{Deserialize, Serialize};

/// All parameters of the Riener quadriceps and its energy model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RienerParams {
    pub activation: ActivationParams,
    /// Stimulation frequency `f` (Hz), Table 4.3: 33.
    pub frequency: f64,
    pub rf: MuscleParams,
    pub vs: MuscleParams,
    pub rf_knee: KneeMomentArm,
    pub vs_knee: KneeMomentArm,
    pub rf_hip: HipMomentArm,
    pub rf_energy: EnergyParams,
    pub vs_energy: EnergyParams,
    /// Aerobic factor `S` of eq. 4.30: 1.5 (aerobic).
    pub aerobic_factor: f64,
    /// Upper bound of the internal step (s), default 1 ms.
    pub max_internal_step: f64,
}

impl Default for RienerParams {
    /// The declared start values ([`crate::fmu`]) with the hip moment arm they select.
    fn default() -> Self {
        crate::fmu::MuscleParameters::default().riener_params()
    }
}

impl RienerParams {
    /// The rules across parameters ([`ActivationParams::check_into`]); each parameter's own
    /// range is declared in [`crate::fmu`] and checked by the FMI glue.
    pub fn check_into(&self, e: &mut Vec<String>) {
        self.activation.check_into(e);
    }

    pub fn validate(&self) -> Result<(), String> {
        let mut e = Vec::new();
        self.check_into(&mut e);
        crate::activation::all_valid(e)
    }

    /// The muscle paths these parameters describe (eqs. 4.8, 4.10-4.13), at the straight leg.
    pub fn geometry(&self) -> QuadricepsGeometry {
        QuadricepsGeometry::new(self.rf.c, self.vs.c, self.rf_knee, self.vs_knee, self.rf_hip)
    }
}

/// `exp(-s / tau)` and `s / tau` for the half and full internal step (cached).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct LagCache {
    e_half: f64,
    r_half: f64,
    e_full: f64,
    r_full: f64,
}

impl LagCache {
    fn new(dt: f64, tau: f64) -> Self {
        LagCache { e_half: libm::exp(-0.5 * dt / tau), r_half: 0.5 * dt / tau, e_full: libm::exp(-dt / tau), r_full: dt / tau }
    }
}

/// Dynamic state of one muscle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleState {
    pub calcium: Calcium,
    /// Fitness `fit` of eq. 4.4 (1 = rested).
    pub fitness: f64,
    /// Metabolic energy so far (J).
    pub energy: f64,
}

impl Default for MuscleState {
    fn default() -> Self {
        MuscleState { calcium: Calcium::default(), fitness: 1.0, energy: 0.0 }
    }
}

impl MuscleState {
    /// Fatigued activation `a_fat = a_cal fit`, eq. 4.6.
    #[inline]
    pub fn activation(&self) -> f64 {
        self.calcium.activation() * self.fitness
    }
}

/// Posture-dependent factors of one muscle (held over a communication step).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MuscleKinematics {
    pub path: MusclePath,
    pub f_fl: f64,
    pub f_fv: f64,
}

/// The Riener quadriceps of one leg with its internal state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quadriceps {
    pub params: RienerParams,
    pub recruitment: Recruitment,
    /// `a_f(f)`, eq. 4.2.
    pub a_f: f64,
    /// `lambda(f)`, eq. 4.5.
    pub lambda: f64,
    /// Internal step (s): `T_del / ceil(T_del / max_internal_step)`.
    pub dt: f64,
    rf_cache: LagCache,
    vs_cache: LagCache,
    /// The lags of the last piece shorter than `dt`, and its length (0: none yet).
    partial_length: f64,
    rf_partial: LagCache,
    vs_partial: LagCache,
    delay: DelayLine,
    cell_elapsed: f64,
    pub rf: MuscleState,
    pub vs: MuscleState,
    pub rf_kin: MuscleKinematics,
    pub vs_kin: MuscleKinematics,
    /// [`Quadriceps::metabolic_powers`] at the end of the last advance (none after a change of
    /// posture): the outputs reuse them.
    powers: Option<(f64, f64)>,
    /// The energy model's constants of RF and VS.
    rf_energy: EnergyCoefficients,
    vs_energy: EnergyCoefficients,
    /// The last pulse width given and its stimulus `a_r(d) a_f`: the width is held over the
    /// controller's ticks (and is 0 between the stimulation windows).
    last_stimulus: (f64, f64),
}

impl Quadriceps {
    /// Validate the parameters and build the model at rest, at the straight leg (allocates the
    /// delay line).
    pub fn new(params: RienerParams) -> Result<Self, String> {
        params.validate()?;
        let t_del = params.activation.t_del;
        let (dt, cells) = if t_del > 0.0 {
            let n = (t_del / params.max_internal_step - 1e-9).ceil().max(1.0);
            (t_del / n, n as usize)
        } else {
            (params.max_internal_step, 0)
        };
        let mut q = Quadriceps {
            recruitment: Recruitment::new(&params.activation),
            a_f: frequency_factor(params.frequency, params.activation.alpha),
            lambda: fatigue_lambda(params.frequency, params.activation.beta),
            dt,
            rf_cache: LagCache::new(dt, params.rf.tau_ca),
            vs_cache: LagCache::new(dt, params.vs.tau_ca),
            partial_length: 0.0,
            rf_partial: LagCache::default(),
            vs_partial: LagCache::default(),
            delay: DelayLine::new(cells, 0.0),
            cell_elapsed: 0.0,
            rf: MuscleState::default(),
            vs: MuscleState::default(),
            rf_kin: MuscleKinematics::default(),
            vs_kin: MuscleKinematics::default(),
            powers: None,
            rf_energy: EnergyCoefficients::new(&params.rf_energy),
            vs_energy: EnergyCoefficients::new(&params.vs_energy),
            last_stimulus: (f64::NAN, 0.0),
            params,
        };
        q.set_posture(params.geometry().set_joints(&Joints::default()));
        Ok(q)
    }

    /// Number of internal cells of delay.
    pub fn delay_cells(&self) -> usize {
        self.delay.cells()
    }

    /// `a_rf = a_r(d) a_f(f)`: the input of the calcium dynamics for pulse width `d` (us).
    #[inline]
    pub fn stimulus(&self, d: f64) -> f64 {
        self.recruitment.level(d) * self.a_f
    }

    /// Set the posture (held until the next call): the muscle paths (lengths, velocities,
    /// moment arms) and the force-length and force-velocity factors at them.
    pub fn set_posture(&mut self, posture: &Posture) {
        self.powers = None;
        let p = &self.params;
        let (rf, vs) = (posture.rf, posture.vs);
        self.rf_kin = MuscleKinematics {
            path: rf,
            f_fl: force_length(rf.length, p.rf.l_opt, p.rf.epsilon),
            f_fv: force_velocity(rf.velocity, p.rf.v_max),
        };
        self.vs_kin = MuscleKinematics {
            path: vs,
            f_fl: force_length(vs.length, p.vs.l_opt, p.vs.epsilon),
            f_fv: force_velocity(vs.velocity, p.vs.v_max),
        };
    }

    /// Muscle forces (N): `F = F_max a_fat f_fl f_fv`.
    #[inline]
    pub fn forces(&self) -> (f64, f64) {
        (
            self.params.rf.f_max * self.rf.activation() * self.rf_kin.f_fl * self.rf_kin.f_fv,
            self.params.vs.f_max * self.vs.activation() * self.vs_kin.f_fl * self.vs_kin.f_fv,
        )
    }

    /// Knee extension torque (N m, positive extends): `-(F_rf ma_rfK + F_vs ma_vsK)`.
    #[inline]
    pub fn knee_extension_torque(&self) -> f64 {
        let (frf, fvs) = self.forces();
        -(frf * self.rf_kin.path.knee_moment_arm + fvs * self.vs_kin.path.knee_moment_arm)
    }

    /// Hip flexion torque of the rectus femoris (N m, positive flexes): `F_rf ma_rfH`.
    #[inline]
    pub fn hip_flexion_torque(&self) -> f64 {
        self.forces().0 * self.rf_kin.path.hip_moment_arm
    }

    /// Metabolic power of RF and VS (W) at the current state.
    #[inline]
    pub fn metabolic_powers(&self) -> (f64, f64) {
        let (frf, fvs) = self.forces();
        let s = self.params.aerobic_factor;
        let rf = MuscleWork {
            activation: self.rf.activation(),
            length: self.rf_kin.path.length,
            velocity: self.rf_kin.path.velocity,
            force: frf,
        };
        let vs = MuscleWork {
            activation: self.vs.activation(),
            length: self.vs_kin.path.length,
            velocity: self.vs_kin.path.velocity,
            force: fvs,
        };
        (self.rf_energy.power(s, &rf), self.vs_energy.power(s, &vs))
    }

    /// Advance by `h > 0` with the pulse width `d` (us, already saturated) and the posture of
    /// the last [`Self::set_posture`] held.
    pub fn advance(&mut self, d: f64, h: f64) {
        if d != self.last_stimulus.0 {
            self.last_stimulus = (d, self.stimulus(d));
        }
        let input = self.last_stimulus.1;
        let mut remaining = h;
        let mut p_prev = self.metabolic_powers();
        let tiny = 1e-12 * self.dt;
        while remaining > tiny {
            let to_boundary = self.dt - self.cell_elapsed;
            let s = if remaining < to_boundary { remaining } else { to_boundary };
            let u = self.delay.output(input);
            // A piece shorter than the internal step (at a communication point) takes its own
            // exponentials, kept for the next piece of the same length: communication steps
            // repeat, so their pieces do too.
            if s != self.dt && s != self.partial_length {
                self.partial_length = s;
                self.rf_partial = LagCache::new(s, self.params.rf.tau_ca);
                self.vs_partial = LagCache::new(s, self.params.vs.tau_ca);
            }
            let (rf_lag, vs_lag) = if s == self.dt { (&self.rf_cache, &self.vs_cache) } else { (&self.rf_partial, &self.vs_partial) };
            step_muscle(&mut self.rf, u, s, rf_lag, self.lambda, &self.params.activation);
            step_muscle(&mut self.vs, u, s, vs_lag, self.lambda, &self.params.activation);
            self.delay.accumulate(input, s);
            self.cell_elapsed += s;
            remaining -= s;
            if self.cell_elapsed >= self.dt - tiny {
                self.delay.complete_cell(self.cell_elapsed);
                self.cell_elapsed = 0.0;
            }
            let p = self.metabolic_powers();
            self.rf.energy += 0.5 * (p_prev.0 + p.0) * s;
            self.vs.energy += 0.5 * (p_prev.1 + p.1) * s;
            p_prev = p;
        }
        self.powers = Some(p_prev);
    }

    /// Metabolic power of RF and VS (W) now: those of the end of the last advance when the
    /// posture has not changed since.
    #[inline]
    pub fn current_metabolic_powers(&self) -> (f64, f64) {
        self.powers.unwrap_or_else(|| self.metabolic_powers())
    }
}

/// `model = 2`: the rectus femoris and vasti with their activation, fatigue and metabolic
/// energy.
impl MuscleModel for Quadriceps {
    fn check(p: &MuscleParameters, errors: &mut Vec<String>) {
        p.riener_params().check_into(errors);
    }

    fn build(p: &MuscleParameters) -> Result<Self, String> {
        Quadriceps::new(p.riener_params())
    }

    #[inline]
    fn internal_step(&self) -> Option<f64> {
        Some(self.dt)
    }

    fn start(&mut self, posture: &Posture) {
        self.set_posture(posture);
    }

    #[inline]
    fn advance(&mut self, d: f64, h: f64, posture: &Posture) {
        self.set_posture(posture);
        Quadriceps::advance(self, d, h);
    }

    #[inline]
    fn outputs(&self) -> MuscleOutputs {
        let (frf, fvs) = self.forces();
        let (prf, pvs) = self.current_metabolic_powers();
        MuscleOutputs {
            knee_extension_torque: self.knee_extension_torque(),
            hip_flexion_torque: self.hip_flexion_torque(),
            rf: PerMuscle {
                activation: self.rf.activation(),
                fitness: self.rf.fitness,
                force: frf,
                metabolic_power: prf,
                metabolic_energy: self.rf.energy,
            },
            vs: PerMuscle {
                activation: self.vs.activation(),
                fitness: self.vs.fitness,
                force: fvs,
                metabolic_power: pvs,
                metabolic_energy: self.vs.energy,
            },
        }
    }
}

/// One piece of length `s` with the delayed stimulus `u` held.
#[inline]
fn step_muscle(m: &mut MuscleState, u: f64, s: f64, lag: &LagCache, lambda: f64, p: &ActivationParams) {
    let (eh, rh, ef, rf) = (lag.e_half, lag.r_half, lag.e_full, lag.r_full);
    let a0 = m.calcium.activation();
    let mid = m.calcium.propagated(u, eh, rh);
    let end = m.calcium.propagated(u, ef, rf);
    let (am, a1) = (mid.activation(), end.activation());
    let f0 = m.fitness;
    let k1 = fitness_rate(f0, a0, lambda, p);
    let k2 = fitness_rate(f0 + 0.5 * s * k1, am, lambda, p);
    let k3 = fitness_rate(f0 + 0.5 * s * k2, am, lambda, p);
    let k4 = fitness_rate(f0 + s * k3, a1, lambda, p);
    m.fitness = f0 + s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    m.calcium = end;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::activation::{calcium_step_response, fitness_closed_form};

    fn no_delay() -> RienerParams {
        let mut p = RienerParams::default();
        p.activation.t_del = 0.0;
        p
    }

    #[test]
    fn calcium_step_matches_critically_damped_response() {
        let mut q = Quadriceps::new(no_delay()).unwrap();
        let u = q.stimulus(300.0);
        let mut t = 0.0;
        // uneven communication steps, not multiples of the internal step
        for i in 0..300 {
            let h = [0.005, 0.0013, 0.0021, 0.0007][i % 4];
            q.advance(300.0, h);
            t += h;
            for (m, tau) in [(&q.rf, 0.03), (&q.vs, 0.04)] {
                let expect = calcium_step_response(u, tau, t);
                assert!((m.calcium.activation() - expect).abs() < 1e-12, "t {t}: {} vs {expect}", m.calcium.activation());
            }
        }
    }

    #[test]
    fn fitness_follows_closed_form_under_constant_activation() {
        let mut q = Quadriceps::new(RienerParams::default()).unwrap();
        let a = 0.6;
        // hold the calcium at its steady state for input a: constant a_cal (bypass recruitment)
        for m in [&mut q.rf, &mut q.vs] {
            m.calcium = Calcium { x1: a, x2: a };
        }
        let p = q.params.activation;
        let lambda = q.lambda;
        let mut t = 0.0;
        for _ in 0..6000 {
            let h: f64 = 0.005;
            // constant calcium input a: the lags stay at a, fitness integrates eq. 4.4
            let mut rem = h;
            while rem > 1e-15 {
                let s = rem.min(q.dt);
                step_muscle(&mut q.rf, a, s, &LagCache::new(s, q.params.rf.tau_ca), lambda, &p);
                rem -= s;
            }
            t += h;
        }
        let expect = fitness_closed_form(1.0, a, lambda, &p, t);
        assert!((q.rf.fitness - expect).abs() < 1e-10, "{} vs {expect}", q.rf.fitness);
        assert!(q.rf.fitness < 0.75, "fitness {}", q.rf.fitness);
        // and at several intermediate times with the full model path (stimulus gives a_rf)
        let mut q = Quadriceps::new(no_delay()).unwrap();
        let u = q.stimulus(487.0);
        for m in [&mut q.rf, &mut q.vs] {
            m.calcium = Calcium { x1: u, x2: u };
        }
        let mut t = 0.0;
        for k in 1..=20 {
            for _ in 0..200 {
                q.advance(487.0, 0.005);
                t += 0.005;
            }
            let expect = fitness_closed_form(1.0, u, lambda, &p, t);
            assert!((q.vs.fitness - expect).abs() < 1e-10, "k {k}: {} vs {expect}", q.vs.fitness);
        }
    }

    #[test]
    fn delay_shifts_response_by_t_del() {
        let mut q0 = Quadriceps::new(no_delay()).unwrap();
        let mut qd = Quadriceps::new(RienerParams::default()).unwrap();
        assert_eq!(qd.delay_cells(), 25);
        assert!((qd.dt - 0.001).abs() < 1e-15);
        let h = 0.001;
        let mut undelayed = Vec::new();
        let mut delayed = Vec::new();
        for i in 0..600 {
            // on 0.2 s, off 0.1 s, on again at another level
            let d = if i < 200 { 250.0 } else if i < 300 { 0.0 } else { 400.0 };
            q0.advance(d, h);
            qd.advance(d, h);
            undelayed.push(q0.rf.activation());
            delayed.push(qd.rf.activation());
        }
        for i in 0..600 {
            let expect = if i >= 25 { undelayed[i - 25] } else { 0.0 };
            assert!((delayed[i] - expect).abs() < 1e-9, "i {i}: {} vs {expect}", delayed[i]);
        }
        assert!(delayed[24] == 0.0 && delayed[30] > 0.0);
        // a delay that is not a multiple of 1 ms: grid shrinks to keep T_del = n dt
        let mut p = RienerParams::default();
        p.activation.t_del = 0.0125;
        let q = Quadriceps::new(p).unwrap();
        assert_eq!(q.delay_cells(), 13);
        assert!((q.dt * 13.0 - 0.0125).abs() < 1e-15);
    }

    #[test]
    fn step_size_independence() {
        // the same input over 1 s with 5 ms steps and with ragged steps gives the same state
        let mut a = Quadriceps::new(RienerParams::default()).unwrap();
        let mut b = Quadriceps::new(RienerParams::default()).unwrap();
        let j = Joints { knee_angle: 1.0, hip_angle: 1.5, knee_speed: -0.5, hip_speed: 0.1 };
        let posture = *a.params.geometry().set_joints(&j);
        a.set_posture(&posture);
        b.set_posture(&posture);
        for _ in 0..200 {
            a.advance(300.0, 0.005);
        }
        let mut t = 0.0;
        let mut i = 0;
        while t < 1.0 - 1e-12 {
            let h: f64 = [0.0031f64, 0.0007, 0.0049, 0.0002][i % 4].min(1.0 - t);
            b.advance(300.0, h);
            t += h;
            i += 1;
        }
        assert!((a.rf.activation() - b.rf.activation()).abs() < 1e-9);
        assert!((a.vs.fitness - b.vs.fitness).abs() < 1e-9);
        assert!((a.vs.energy - b.vs.energy).abs() < 1e-6 * a.vs.energy);
    }

    #[test]
    fn metabolic_energy_isometric_closed_form() {
        // constant activation, isometric, below optimal length: power = m h_AM A^0.6 S
        let mut q = Quadriceps::new(no_delay()).unwrap();
        let j = Joints { knee_angle: 0.3, hip_angle: 1.9, knee_speed: 0.0, hip_speed: 0.0 };
        let posture = *q.params.geometry().set_joints(&j);
        q.set_posture(&posture);
        assert!(q.vs_kin.path.length < q.params.vs_energy.l_ce_opt);
        // fitness decay makes activation vary; freeze it by setting T_fat huge and T_rec huge
        let mut p = q.params;
        p.activation.t_fat = 1e12;
        p.activation.t_rec = 1e12;
        let mut q = Quadriceps::new(p).unwrap();
        q.set_posture(&posture);
        let u = q.stimulus(300.0);
        for m in [&mut q.rf, &mut q.vs] {
            m.calcium = Calcium { x1: u, x2: u };
        }
        let (prf, pvs) = q.metabolic_powers();
        let e = &q.params.vs_energy;
        let expect_vs = e.mass * (e.h_am() * libm::pow(u, 0.6) * 1.5).max(1.0);
        assert!((pvs - expect_vs).abs() < 1e-9 * expect_vs, "{pvs} vs {expect_vs}");
        for _ in 0..400 {
            q.advance(300.0, 0.005);
        }
        assert!((q.vs.energy - expect_vs * 2.0).abs() < 1e-6 * expect_vs, "{} vs {}", q.vs.energy, 2.0 * expect_vs);
        assert!((q.rf.energy - prf * 2.0).abs() < 1e-6 * prf);
    }

    #[test]
    fn the_outputs_reuse_the_powers_of_the_last_piece_exactly() {
        let mut q = Quadriceps::new(RienerParams::default()).unwrap();
        let g = q.params.geometry();
        for k in 0..40 {
            let mut geo = g;
            let posture = *geo.set_joints(&Joints { knee_angle: 0.8 + 0.02 * k as f64, hip_angle: 1.0, knee_speed: 1.5, hip_speed: -0.5 });
            MuscleModel::advance(&mut q, 300.0, 0.005, &posture);
            assert_eq!(q.current_metabolic_powers(), q.metabolic_powers());
            q.set_posture(&posture);
            assert_eq!(q.current_metabolic_powers(), q.metabolic_powers());
        }
    }

    #[test]
    fn resting_muscle_costs_one_watt_per_kg() {
        let mut q = Quadriceps::new(RienerParams::default()).unwrap();
        let (prf, pvs) = q.metabolic_powers();
        assert!((prf - 0.0995).abs() < 1e-12 && (pvs - 0.1688).abs() < 1e-12);
        q.advance(0.0, 1.0);
        assert!((q.rf.energy - 0.0995).abs() < 1e-9);
    }

    #[test]
    fn invalid_parameters_are_named() {
        // Single-parameter ranges (vs_f_max, t_fat, ...) are declared and checked by the FMI
        // glue: tests/fmu.rs.
        let mut p = RienerParams::default();
        p.activation.d_sat = 100.0;
        p.activation.t_del = 1e-4;
        let e = Quadriceps::new(p).unwrap_err();
        assert!(e.contains("d_sat = 100") && e.contains("d_thr"), "{e}");
        assert!(e.contains("t_del = 0.0001"), "{e}");
    }
}
