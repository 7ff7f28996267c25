//! The FMI 2.0 Co-Simulation adapter of `fes_muscle` (one instance per leg).
//!
//! Variable names and units follow INTERFACES.md; added variables: `max_internal_step`
//! (parameter), `rf_velocity`, `vs_velocity`, `rf_metabolic_power`, `vs_metabolic_power`,
//! `rf_metabolic_energy`, `vs_metabolic_energy` (outputs).
//!
//! Inputs are held over each communication step (zero-order hold). The pulse width is
//! saturated to [0, `pulse_width_max`] (each kind of clamp warns once per instance, the call
//! returning fmi2Warning that time); `applied_pulse_width` is the saturated value. In
//! `model = 1` (Ferrarin) the Riener outputs (activations, forces, metabolic power and energy)
//! are 0 and fitness is 1: that model has no activation or fatigue; lengths and velocities are
//! still computed from the posture. The force-drop indicator runs with both models.

use crate::activation::ActivationParams;
use crate::contraction::MuscleParams;
use crate::energy::EnergyParams;
use crate::ferrarin::{Ferrarin, FerrarinParams};
use crate::force_drop::{ForceDrop, ForceDropCoefficients};
use crate::geometry::{HipMomentArm, Joints};
use crate::quadriceps::{Quadriceps, RienerParams};
use fmi2_export::{Context, Model, Start, Values, VarType, Variable};
use serde::{Deserialize, Serialize};

/// Value references: parameters from 0, inputs from 200, outputs from 300.
pub mod vr {
    pub const MODEL: u32 = 0;
    pub const FREQUENCY: u32 = 1;
    pub const PULSE_WIDTH_MAX: u32 = 2;
    pub const FERRARIN_GAIN: u32 = 3;
    pub const FERRARIN_TIME_CONSTANT: u32 = 4;
    pub const D_THR: u32 = 5;
    pub const D_SAT: u32 = 6;
    pub const K_THR: u32 = 7;
    pub const K_SAT: u32 = 8;
    pub const ALPHA: u32 = 9;
    pub const FIT_MIN: u32 = 10;
    pub const T_FAT: u32 = 11;
    pub const T_REC: u32 = 12;
    pub const BETA: u32 = 13;
    pub const T_DEL: u32 = 14;
    pub const RF_TAU_CA: u32 = 15;
    pub const RF_L_OPT: u32 = 16;
    pub const RF_EPSILON: u32 = 17;
    pub const RF_C: u32 = 18;
    pub const RF_V_MAX: u32 = 19;
    pub const RF_F_MAX: u32 = 20;
    pub const VS_TAU_CA: u32 = 21;
    pub const VS_L_OPT: u32 = 22;
    pub const VS_EPSILON: u32 = 23;
    pub const VS_C: u32 = 24;
    pub const VS_V_MAX: u32 = 25;
    pub const VS_F_MAX: u32 = 26;
    pub const RF_HIP_MOMENT_ARM_MODEL: u32 = 27;
    pub const RF_HIP_MOMENT_ARM: u32 = 28;
    pub const RF_FAST_TWITCH_PERCENT: u32 = 29;
    pub const RF_A_REL: u32 = 30;
    pub const RF_B_REL: u32 = 31;
    pub const RF_WIDTH: u32 = 32;
    pub const RF_L_CE_OPT: u32 = 33;
    pub const RF_MASS: u32 = 34;
    pub const VS_FAST_TWITCH_PERCENT: u32 = 35;
    pub const VS_A_REL: u32 = 36;
    pub const VS_B_REL: u32 = 37;
    pub const VS_WIDTH: u32 = 38;
    pub const VS_L_CE_OPT: u32 = 39;
    pub const VS_MASS: u32 = 40;
    pub const AEROBIC_FACTOR: u32 = 41;
    pub const FD_P00: u32 = 42;
    pub const FD_P10: u32 = 43;
    pub const FD_P01: u32 = 44;
    pub const FD_P20: u32 = 45;
    pub const FD_P11: u32 = 46;
    pub const FD_P02: u32 = 47;
    pub const FD_P30: u32 = 48;
    pub const FD_P21: u32 = 49;
    pub const FD_P12: u32 = 50;
    pub const MAX_INTERNAL_STEP: u32 = 51;

    pub const PULSE_WIDTH: u32 = 200;
    pub const KNEE_ANGLE: u32 = 201;
    pub const HIP_ANGLE: u32 = 202;
    pub const KNEE_SPEED: u32 = 203;
    pub const HIP_SPEED: u32 = 204;

    pub const KNEE_EXTENSION_TORQUE: u32 = 300;
    pub const HIP_FLEXION_TORQUE: u32 = 301;
    pub const APPLIED_PULSE_WIDTH: u32 = 302;
    pub const RF_ACTIVATION: u32 = 303;
    pub const VS_ACTIVATION: u32 = 304;
    pub const RF_FITNESS: u32 = 305;
    pub const VS_FITNESS: u32 = 306;
    pub const RF_FORCE: u32 = 307;
    pub const VS_FORCE: u32 = 308;
    pub const RF_LENGTH: u32 = 309;
    pub const VS_LENGTH: u32 = 310;
    pub const METABOLIC_POWER: u32 = 311;
    pub const METABOLIC_ENERGY: u32 = 312;
    pub const STIMULUS_COUNT: u32 = 313;
    pub const MEAN_BURST_PULSE_WIDTH: u32 = 314;
    pub const FORCE_DROP: u32 = 315;
    pub const FORCE_DROP_IN_RANGE: u32 = 316;
    pub const RF_VELOCITY: u32 = 317;
    pub const VS_VELOCITY: u32 = 318;
    pub const RF_METABOLIC_POWER: u32 = 319;
    pub const VS_METABOLIC_POWER: u32 = 320;
    pub const RF_METABOLIC_ENERGY: u32 = 321;
    pub const VS_METABOLIC_ENERGY: u32 = 322;
}

const fn p(vr: u32, name: &'static str, start: f64, unit: &'static str, description: &'static str) -> Variable {
    Variable::parameter(vr, name, Start::Real(start), unit, description)
}
const fn out(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable::output(vr, name, VarType::Real, unit, description)
}

/// Every variable of `fes_muscle`.
pub const VARIABLES: &[Variable] = &[
    Variable::parameter(vr::MODEL, "model", Start::Integer(2), "", "Muscle model: 1 ferrarin (first-order lag, thesis ch. 2.6.1), 2 riener (rectus femoris + vasti, thesis ch. 4.2-4.4)"),
    p(vr::FREQUENCY, "frequency", 33.0, "Hz", "Stimulation frequency f (eqs. 4.2, 4.5; (0, 100] Hz)"),
    p(vr::PULSE_WIDTH_MAX, "pulse_width_max", 500.0, "us", "Largest pulse width the stimulator delivers; larger inputs are clamped (one-time warning)"),
    p(vr::FERRARIN_GAIN, "ferrarin_gain", 0.04, "N.m/us", "Ferrarin static gain G (thesis ch. 2.6.1, identified at 33 Hz)"),
    p(vr::FERRARIN_TIME_CONSTANT, "ferrarin_time_constant", 0.45, "s", "Ferrarin time constant tau (eq. 2.5)"),
    p(vr::D_THR, "d_thr", 122.0, "us", "Recruitment threshold pulse width d_thr (eq. 4.1, Table 4.3)"),
    p(vr::D_SAT, "d_sat", 487.0, "us", "Recruitment saturation pulse width d_sat (eq. 4.1, Table 4.3); must exceed d_thr"),
    p(vr::K_THR, "k_thr", 0.1, "1/us", "Recruitment smoothing slope at threshold (eq. 4.1). Corrected: Table 4.3 prints 122, which repeats d_thr; 0.1/us used (SPEC 5). c1, c2 are derived so that a_r(0) = 0 and a_r -> 1"),
    p(vr::K_SAT, "k_sat", 0.1, "1/us", "Recruitment smoothing slope at saturation (eq. 4.1). Corrected: Table 4.3 prints 487, which repeats d_sat; 0.1/us used (SPEC 5)"),
    p(vr::ALPHA, "alpha", 0.1, "s", "Frequency-characteristic shape factor alpha (eq. 4.2, Table 4.3)"),
    p(vr::FIT_MIN, "fit_min", 0.0, "", "Minimum fitness (eq. 4.4, Table 4.3), in [0, 1)"),
    p(vr::T_FAT, "t_fat", 18.0, "s", "Fatigue time constant T_fat (eq. 4.4, Table 4.3)"),
    p(vr::T_REC, "t_rec", 30.0, "s", "Recovery time constant T_rec (eq. 4.4, Table 4.3)"),
    p(vr::BETA, "beta", 0.6, "", "Fatigue frequency shape factor beta (eq. 4.5, Table 4.3), in [0, 1]"),
    p(vr::T_DEL, "t_del", 0.025, "s", "Activation delay T_del (ch. 4.2.1, Table 4.3), in [0, 1] s"),
    p(vr::RF_TAU_CA, "rf_tau_ca", 0.03, "s", "Rectus femoris calcium time constant (eq. 4.3, Table 4.3)"),
    p(vr::RF_L_OPT, "rf_l_opt", 0.086, "m", "Rectus femoris optimal length (eq. 4.7, Table 4.3)"),
    p(vr::RF_EPSILON, "rf_epsilon", 0.4, "", "Rectus femoris force-length shape factor (eq. 4.7, Table 4.3)"),
    p(vr::RF_C, "rf_c", 0.11, "m", "Rectus femoris length constant C (eq. 4.8, Table 4.3 c_i): length at knee and hip angle 0"),
    p(vr::RF_V_MAX, "rf_v_max", 0.51, "m/s", "Rectus femoris maximum shortening velocity v_m (eq. 4.9, Table 4.3)"),
    p(vr::RF_F_MAX, "rf_f_max", 450.0, "N", "Rectus femoris maximum isometric force (Table 4.3)"),
    p(vr::VS_TAU_CA, "vs_tau_ca", 0.04, "s", "Vasti calcium time constant (eq. 4.3, Table 4.3)"),
    p(vr::VS_L_OPT, "vs_l_opt", 0.086, "m", "Vasti optimal length (eq. 4.7, Table 4.3)"),
    p(vr::VS_EPSILON, "vs_epsilon", 0.45, "", "Vasti force-length shape factor (eq. 4.7, Table 4.3)"),
    p(vr::VS_C, "vs_c", 0.04, "m", "Vasti length constant C (eq. 4.8, Table 4.3 c_i): length at knee angle 0"),
    p(vr::VS_V_MAX, "vs_v_max", 0.48, "m/s", "Vasti maximum shortening velocity v_m (eq. 4.9, Table 4.3)"),
    p(vr::VS_F_MAX, "vs_f_max", 2340.0, "N", "Vasti maximum isometric force (Table 4.3)"),
    Variable::parameter(vr::RF_HIP_MOMENT_ARM_MODEL, "rf_hip_moment_arm_model", Start::Integer(0), "", "Rectus femoris hip moment arm: 0 constant rf_hip_moment_arm (default; the printed eq. 4.11 gives > 0.3 m at 1 rad), 1 printed polynomial of eq. 4.11"),
    p(vr::RF_HIP_MOMENT_ARM, "rf_hip_moment_arm", 0.045, "m", "Constant rectus femoris hip flexion moment arm (replaces the unusable printed eq. 4.11, SPEC 5)"),
    p(vr::RF_FAST_TWITCH_PERCENT, "rf_fast_twitch_percent", 65.0, "", "Rectus femoris fast-twitch fibre percentage (Umberger, Table 4.2)"),
    p(vr::RF_A_REL, "rf_a_rel", 0.36, "", "Rectus femoris Hill coefficient A_REL (Table 4.2)"),
    p(vr::RF_B_REL, "rf_b_rel", 4.32, "1/s", "Rectus femoris Hill coefficient B_REL in optimal lengths per second (Table 4.2)"),
    p(vr::RF_WIDTH, "rf_width", 1.443, "", "Rectus femoris force-length width (eq. 4.27, Table 4.2)"),
    p(vr::RF_L_CE_OPT, "rf_l_ce_opt", 0.084, "m", "Rectus femoris optimal fibre length for the energy model (Table 4.2)"),
    p(vr::RF_MASS, "rf_mass", 0.0995, "kg", "Rectus femoris mass (Table 4.2)"),
    p(vr::VS_FAST_TWITCH_PERCENT, "vs_fast_twitch_percent", 50.0, "", "Vasti fast-twitch fibre percentage (Umberger, Table 4.2)"),
    p(vr::VS_A_REL, "vs_a_rel", 0.3, "", "Vasti Hill coefficient A_REL (Table 4.2)"),
    p(vr::VS_B_REL, "vs_b_rel", 3.6, "1/s", "Vasti Hill coefficient B_REL in optimal lengths per second (Table 4.2)"),
    p(vr::VS_WIDTH, "vs_width", 0.627, "", "Vasti force-length width (eq. 4.27, Table 4.2)"),
    p(vr::VS_L_CE_OPT, "vs_l_ce_opt", 0.087, "m", "Vasti optimal fibre length for the energy model (Table 4.2)"),
    p(vr::VS_MASS, "vs_mass", 0.1688, "kg", "Vasti mass (Table 4.2)"),
    p(vr::AEROBIC_FACTOR, "aerobic_factor", 1.5, "", "Umberger metabolic scaling S: 1.5 aerobic, 1 anaerobic (eq. 4.30)"),
    p(vr::FD_P00, "fd_p00", 0.01435, "", "Force-drop coefficient p00 (eq. 2.6, Table 2.5; pij multiplies X^i Y^j, X stimuli, Y pulse width in us)"),
    p(vr::FD_P10, "fd_p10", -0.02739, "", "Force-drop coefficient p10 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P01, "fd_p01", -0.0004771, "", "Force-drop coefficient p01 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P20, "fd_p20", 0.0004631, "", "Force-drop coefficient p20 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P11, "fd_p11", 2.976e-6, "", "Force-drop coefficient p11 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P02, "fd_p02", 1.176e-6, "", "Force-drop coefficient p02 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P30, "fd_p30", -3.052e-6, "", "Force-drop coefficient p30 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P21, "fd_p21", -2.456e-8, "", "Force-drop coefficient p21 (eq. 2.6, Table 2.5)"),
    p(vr::FD_P12, "fd_p12", 1.291e-8, "", "Force-drop coefficient p12 (eq. 2.6, Table 2.5)"),
    p(vr::MAX_INTERNAL_STEP, "max_internal_step", 0.001, "s", "Upper bound of the internal integration step (the step is t_del / ceil(t_del / max_internal_step))"),
    Variable::input(vr::PULSE_WIDTH, "pulse_width", Start::Real(0.0), "us", "Stimulation pulse width (clamped to [0, pulse_width_max])"),
    Variable::input(vr::KNEE_ANGLE, "knee_angle", Start::Real(0.0), "rad", "Knee angle, flexion positive, 0 = straight leg").display("deg"),
    Variable::input(vr::HIP_ANGLE, "hip_angle", Start::Real(0.0), "rad", "Hip angle, flexion positive").display("deg"),
    Variable::input(vr::KNEE_SPEED, "knee_speed", Start::Real(0.0), "rad/s", "Knee flexion speed").display("deg/s"),
    Variable::input(vr::HIP_SPEED, "hip_speed", Start::Real(0.0), "rad/s", "Hip flexion speed").display("deg/s"),
    out(vr::KNEE_EXTENSION_TORQUE, "knee_extension_torque", "N.m", "Active knee torque, positive extends the knee"),
    out(vr::HIP_FLEXION_TORQUE, "hip_flexion_torque", "N.m", "Rectus femoris hip torque, positive flexes the hip (0 for ferrarin)"),
    out(vr::APPLIED_PULSE_WIDTH, "applied_pulse_width", "us", "Pulse width after saturation to [0, pulse_width_max]"),
    out(vr::RF_ACTIVATION, "rf_activation", "", "Rectus femoris activation a_fat = a_cal * fitness (eq. 4.6)"),
    out(vr::VS_ACTIVATION, "vs_activation", "", "Vasti activation a_fat = a_cal * fitness (eq. 4.6)"),
    out(vr::RF_FITNESS, "rf_fitness", "", "Rectus femoris fitness (eq. 4.4)"),
    out(vr::VS_FITNESS, "vs_fitness", "", "Vasti fitness (eq. 4.4)"),
    out(vr::RF_FORCE, "rf_force", "N", "Rectus femoris force F_max a_fat f_fl f_fv"),
    out(vr::VS_FORCE, "vs_force", "N", "Vasti force F_max a_fat f_fl f_fv"),
    out(vr::RF_LENGTH, "rf_length", "m", "Rectus femoris length (eq. 4.8, lengthens with knee flexion, shortens with hip flexion)"),
    out(vr::VS_LENGTH, "vs_length", "m", "Vasti length (eq. 4.8, lengthens with knee flexion)"),
    out(vr::METABOLIC_POWER, "metabolic_power", "W", "Umberger metabolic power of RF + VS (ch. 4.3, >= 1 W/kg per muscle; 0 for ferrarin)"),
    out(vr::METABOLIC_ENERGY, "metabolic_energy", "J", "Integrated metabolic energy of RF + VS"),
    Variable::output(vr::STIMULUS_COUNT, "stimulus_count", VarType::Integer, "", "Number of stimuli (bursts of consecutive steps with pulse width > 0), X of eq. 2.6"),
    out(vr::MEAN_BURST_PULSE_WIDTH, "mean_burst_pulse_width", "us", "Mean over bursts of each burst's mean pulse width, Y of eq. 2.6"),
    out(vr::FORCE_DROP, "force_drop", "", "Force-drop indicator F(X, Y) of eq. 2.6: normalised change of peak force (negative = drop); 0 before the first stimulus"),
    Variable::output(vr::FORCE_DROP_IN_RANGE, "force_drop_in_range", VarType::Boolean, "", "True when X in [1, 75] and Y in [200, 400] us (the fitted range of eq. 2.6)"),
    out(vr::RF_VELOCITY, "rf_velocity", "m/s", "Rectus femoris velocity dl/dt (eq. 4.10, negative shortening)"),
    out(vr::VS_VELOCITY, "vs_velocity", "m/s", "Vasti velocity dl/dt (eq. 4.10, negative shortening)"),
    out(vr::RF_METABOLIC_POWER, "rf_metabolic_power", "W", "Rectus femoris metabolic power (Umberger)"),
    out(vr::VS_METABOLIC_POWER, "vs_metabolic_power", "W", "Vasti metabolic power (Umberger)"),
    out(vr::RF_METABOLIC_ENERGY, "rf_metabolic_energy", "J", "Rectus femoris metabolic energy"),
    out(vr::VS_METABOLIC_ENERGY, "vs_metabolic_energy", "J", "Vasti metabolic energy"),
];

/// Which muscle model drives the outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MuscleModel {
    Ferrarin,
    Riener,
}

/// The `fes_muscle` model: all internal state for FMU state save/restore.
#[derive(Clone, Serialize, Deserialize)]
pub struct MuscleFmu {
    model: MuscleModel,
    pulse_width_max: f64,
    ferrarin: Ferrarin,
    quad: Quadriceps,
    force_drop: ForceDrop,
    applied_pulse_width: f64,
    warned_negative: bool,
    warned_above_max: bool,
}

fn read_riener(v: &Values) -> Result<RienerParams, String> {
    let r = |vr| v.real(vr);
    let rf_hip = match v.integer(vr::RF_HIP_MOMENT_ARM_MODEL) {
        0 => HipMomentArm::Constant(r(vr::RF_HIP_MOMENT_ARM)),
        1 => HipMomentArm::PrintedPolynomial,
        m => return Err(format!("rf_hip_moment_arm_model = {m} is invalid: must be 0 (constant) or 1 (printed polynomial)")),
    };
    Ok(RienerParams {
        activation: ActivationParams {
            d_thr: r(vr::D_THR),
            d_sat: r(vr::D_SAT),
            k_thr: r(vr::K_THR),
            k_sat: r(vr::K_SAT),
            alpha: r(vr::ALPHA),
            fit_min: r(vr::FIT_MIN),
            t_fat: r(vr::T_FAT),
            t_rec: r(vr::T_REC),
            beta: r(vr::BETA),
            t_del: r(vr::T_DEL),
        },
        frequency: r(vr::FREQUENCY),
        rf: MuscleParams {
            tau_ca: r(vr::RF_TAU_CA),
            l_opt: r(vr::RF_L_OPT),
            epsilon: r(vr::RF_EPSILON),
            c: r(vr::RF_C),
            v_max: r(vr::RF_V_MAX),
            f_max: r(vr::RF_F_MAX),
        },
        vs: MuscleParams {
            tau_ca: r(vr::VS_TAU_CA),
            l_opt: r(vr::VS_L_OPT),
            epsilon: r(vr::VS_EPSILON),
            c: r(vr::VS_C),
            v_max: r(vr::VS_V_MAX),
            f_max: r(vr::VS_F_MAX),
        },
        rf_hip,
        rf_energy: EnergyParams {
            fast_twitch_percent: r(vr::RF_FAST_TWITCH_PERCENT),
            a_rel: r(vr::RF_A_REL),
            b_rel: r(vr::RF_B_REL),
            width: r(vr::RF_WIDTH),
            l_ce_opt: r(vr::RF_L_CE_OPT),
            mass: r(vr::RF_MASS),
        },
        vs_energy: EnergyParams {
            fast_twitch_percent: r(vr::VS_FAST_TWITCH_PERCENT),
            a_rel: r(vr::VS_A_REL),
            b_rel: r(vr::VS_B_REL),
            width: r(vr::VS_WIDTH),
            l_ce_opt: r(vr::VS_L_CE_OPT),
            mass: r(vr::VS_MASS),
        },
        aerobic_factor: r(vr::AEROBIC_FACTOR),
        max_internal_step: r(vr::MAX_INTERNAL_STEP),
        ..RienerParams::default()
    })
}

fn read_force_drop(v: &Values) -> ForceDropCoefficients {
    ForceDropCoefficients {
        p00: v.real(vr::FD_P00),
        p10: v.real(vr::FD_P10),
        p01: v.real(vr::FD_P01),
        p20: v.real(vr::FD_P20),
        p11: v.real(vr::FD_P11),
        p02: v.real(vr::FD_P02),
        p30: v.real(vr::FD_P30),
        p21: v.real(vr::FD_P21),
        p12: v.real(vr::FD_P12),
    }
}

impl MuscleFmu {
    /// Read the joint inputs (rejecting non-finite values).
    fn read_joints(values: &Values) -> Result<Joints, String> {
        let j = Joints {
            knee_angle: values.real(vr::KNEE_ANGLE),
            knee_speed: values.real(vr::KNEE_SPEED),
            hip_angle: values.real(vr::HIP_ANGLE),
            hip_speed: values.real(vr::HIP_SPEED),
        };
        if !(j.knee_angle.is_finite() && j.knee_speed.is_finite() && j.hip_angle.is_finite() && j.hip_speed.is_finite()) {
            return Err(format!(
                "non-finite joint input: knee_angle {}, knee_speed {}, hip_angle {}, hip_speed {}",
                j.knee_angle, j.knee_speed, j.hip_angle, j.hip_speed
            ));
        }
        Ok(j)
    }

    /// Saturate the pulse width to [0, pulse_width_max], warning once per kind of clamp.
    fn saturate(&mut self, d: f64, ctx: &mut Context) -> Result<f64, String> {
        if !d.is_finite() {
            return Err(format!("pulse_width = {d} is not a finite number"));
        }
        if d < 0.0 {
            if !self.warned_negative {
                self.warned_negative = true;
                ctx.warning(format!("pulse_width = {} us is negative: clamped to 0 us (warned once)", fmi2_export::Num(d)));
            }
            Ok(0.0)
        } else if d > self.pulse_width_max {
            if !self.warned_above_max {
                self.warned_above_max = true;
                ctx.warning(format!(
                    "pulse_width = {} us exceeds pulse_width_max = {} us: clamped to the limit (warned once)",
                    fmi2_export::Num(d),
                    self.pulse_width_max
                ));
            }
            Ok(self.pulse_width_max)
        } else {
            Ok(d)
        }
    }

    fn write_outputs(&self, v: &mut Values) {
        let q = &self.quad;
        v.set_real(vr::APPLIED_PULSE_WIDTH, self.applied_pulse_width);
        v.set_real(vr::RF_LENGTH, q.rf_kin.path.length);
        v.set_real(vr::VS_LENGTH, q.vs_kin.path.length);
        v.set_real(vr::RF_VELOCITY, q.rf_kin.path.velocity);
        v.set_real(vr::VS_VELOCITY, q.vs_kin.path.velocity);
        match self.model {
            MuscleModel::Ferrarin => {
                v.set_real(vr::KNEE_EXTENSION_TORQUE, self.ferrarin.torque);
                v.set_real(vr::HIP_FLEXION_TORQUE, 0.0);
                for r in [
                    vr::RF_ACTIVATION,
                    vr::VS_ACTIVATION,
                    vr::RF_FORCE,
                    vr::VS_FORCE,
                    vr::METABOLIC_POWER,
                    vr::METABOLIC_ENERGY,
                    vr::RF_METABOLIC_POWER,
                    vr::VS_METABOLIC_POWER,
                    vr::RF_METABOLIC_ENERGY,
                    vr::VS_METABOLIC_ENERGY,
                ] {
                    v.set_real(r, 0.0);
                }
                v.set_real(vr::RF_FITNESS, 1.0);
                v.set_real(vr::VS_FITNESS, 1.0);
            }
            MuscleModel::Riener => {
                let (frf, fvs) = q.forces();
                let (prf, pvs) = q.metabolic_powers();
                v.set_real(vr::KNEE_EXTENSION_TORQUE, q.knee_extension_torque());
                v.set_real(vr::HIP_FLEXION_TORQUE, q.hip_flexion_torque());
                v.set_real(vr::RF_ACTIVATION, q.rf.activation());
                v.set_real(vr::VS_ACTIVATION, q.vs.activation());
                v.set_real(vr::RF_FITNESS, q.rf.fitness);
                v.set_real(vr::VS_FITNESS, q.vs.fitness);
                v.set_real(vr::RF_FORCE, frf);
                v.set_real(vr::VS_FORCE, fvs);
                v.set_real(vr::RF_METABOLIC_POWER, prf);
                v.set_real(vr::VS_METABOLIC_POWER, pvs);
                v.set_real(vr::METABOLIC_POWER, prf + pvs);
                v.set_real(vr::RF_METABOLIC_ENERGY, q.rf.energy);
                v.set_real(vr::VS_METABOLIC_ENERGY, q.vs.energy);
                v.set_real(vr::METABOLIC_ENERGY, q.rf.energy + q.vs.energy);
            }
        }
        let fd = &self.force_drop;
        v.set_integer(vr::STIMULUS_COUNT, fd.stimulus_count().min(i32::MAX as u32) as i32);
        v.set_real(vr::MEAN_BURST_PULSE_WIDTH, fd.mean_pulse_width());
        v.set_real(vr::FORCE_DROP, fd.value());
        v.set_boolean(vr::FORCE_DROP_IN_RANGE, fd.in_range());
    }

    /// The Riener quadriceps (for inspection in tests and the monolithic path).
    pub fn quadriceps(&self) -> &Quadriceps {
        &self.quad
    }
}

impl Model for MuscleFmu {
    const MODEL_IDENTIFIER: &'static str = "fes_muscle";
    const GUID: &'static str = "{6f1c2a1e-5b7d-4c1a-9b1e-0fe5b1ce3a5c}";
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn new() -> Self {
        MuscleFmu {
            model: MuscleModel::Riener,
            pulse_width_max: 500.0,
            ferrarin: Ferrarin::new(FerrarinParams::default()),
            quad: Quadriceps::new(RienerParams::default()).expect("default parameters are valid"),
            force_drop: ForceDrop::new(ForceDropCoefficients::default()),
            applied_pulse_width: 0.0,
            warned_negative: false,
            warned_above_max: false,
        }
    }

    fn initialize(&mut self, values: &mut Values, _start_time: f64, ctx: &mut Context) -> Result<(), String> {
        let mut errors = Vec::new();
        let model = match values.integer(vr::MODEL) {
            1 => Some(MuscleModel::Ferrarin),
            2 => Some(MuscleModel::Riener),
            m => {
                errors.push(format!("model = {m} is invalid: must be 1 (ferrarin) or 2 (riener)"));
                None
            }
        };
        let pw_max = values.real(vr::PULSE_WIDTH_MAX);
        crate::activation::check(&mut errors, pw_max > 0.0, "pulse_width_max", pw_max, "> 0 us");
        let ferrarin = FerrarinParams {
            gain: values.real(vr::FERRARIN_GAIN),
            time_constant: values.real(vr::FERRARIN_TIME_CONSTANT),
        };
        ferrarin.check_into(&mut errors);
        let riener = match read_riener(values) {
            Ok(r) => {
                r.check_into(&mut errors);
                Some(r)
            }
            Err(e) => {
                errors.push(e);
                None
            }
        };
        if !errors.is_empty() {
            return Err(format!("invalid parameters: {}", errors.join("; ")));
        }
        self.model = model.unwrap();
        self.pulse_width_max = pw_max;
        self.ferrarin = Ferrarin::new(ferrarin);
        self.quad = Quadriceps::new(riener.unwrap())?;
        self.force_drop = ForceDrop::new(read_force_drop(values));
        self.warned_negative = false;
        self.warned_above_max = false;
        let joints = Self::read_joints(values)?;
        self.quad.set_joints(&joints);
        self.applied_pulse_width = self.saturate(values.real(vr::PULSE_WIDTH), ctx)?;
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, ctx: &mut Context) -> Result<(), String> {
        let joints = Self::read_joints(values)?;
        let d = self.saturate(values.real(vr::PULSE_WIDTH), ctx)?;
        self.applied_pulse_width = d;
        self.force_drop.sample(d);
        self.quad.set_joints(&joints);
        match self.model {
            MuscleModel::Ferrarin => self.ferrarin.advance(d, h),
            MuscleModel::Riener => self.quad.advance(d, h),
        }
        self.write_outputs(values);
        Ok(())
    }
}
