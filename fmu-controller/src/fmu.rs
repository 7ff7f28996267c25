//! FMI 2.0 Co-Simulation adapter of `fes_controller` (variable names and units of
//! INTERFACES.md; additions at the end of each group).

use crate::clutch::{ClutchLogic, ClutchSets};
use crate::controller::{Controller, ControllerParams, Inputs, Law, ReferenceMode};
use crate::phases::Window;
use crate::stimulation::{FuzzyGains, PidGains};
use fmi2_export::{Context, Model, Start, Values, VarType, Variable};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Value references: parameters from 0, inputs from 200, outputs from 300.
pub mod vr {
    pub const SAMPLE_PERIOD: u32 = 0;
    pub const REFERENCE_MODE: u32 = 1;
    pub const LAW: u32 = 2;
    pub const CADENCE_REFERENCE: u32 = 3;
    pub const PULSE_WIDTH_MAX: u32 = 4;
    pub const PUSH_START: u32 = 5;
    pub const PUSH_END: u32 = 6;
    pub const RESIST_ENABLED: u32 = 7;
    pub const RESIST_START: u32 = 8;
    pub const RESIST_END: u32 = 9;
    pub const K1_ERROR_GAIN: u32 = 10;
    pub const K2_CHANGE_GAIN: u32 = 11;
    pub const K3_OUTPUT_GAIN: u32 = 12;
    pub const K4_REFERENCE_PULSE_WIDTH: u32 = 13;
    pub const K6_OUTPUT_MIN: u32 = 14;
    pub const K7_OUTPUT_MAX: u32 = 15;
    pub const RESIST_K1_ERROR_GAIN: u32 = 16;
    pub const RESIST_K2_CHANGE_GAIN: u32 = 17;
    pub const RESIST_K3_OUTPUT_GAIN: u32 = 18;
    pub const RESIST_K4_REFERENCE_PULSE_WIDTH: u32 = 19;
    pub const RESIST_K6_OUTPUT_MIN: u32 = 20;
    pub const RESIST_K7_OUTPUT_MAX: u32 = 21;
    pub const PUSH_KP: u32 = 22;
    pub const PUSH_KI: u32 = 23;
    pub const PUSH_KD: u32 = 24;
    pub const RESIST_KP: u32 = 25;
    pub const RESIST_KI: u32 = 26;
    pub const RESIST_KD: u32 = 27;
    pub const DERIVATIVE_FILTER_TIME: u32 = 28;
    pub const CLUTCH_LOGIC: u32 = 29;
    pub const FAVSF: u32 = 30;
    pub const CLUTCH_ACTIVATION_TIME: u32 = 31;
    pub const CLUTCH_THRESHOLD: u32 = 32;
    pub const CLUTCH_MIN_DWELL: u32 = 33;
    pub const CLUTCH_HYSTERESIS: u32 = 34;
    pub const CLUTCH_MF_SPACING: u32 = 35;
    pub const KNEE_LOGIC_SPEED_MAX: u32 = 36;
    pub const KNEE_LOGIC_ERROR_WIDTH: u32 = 37;
    pub const KNEE_LOGIC_RIGHT_CENTRE: u32 = 38;
    pub const CADENCE_REFERENCE_FROM_INPUT: u32 = 39;

    pub const CRANK_ANGLE: u32 = 200;
    pub const CRANK_SPEED: u32 = 201;
    pub const FLYWHEEL_SPEED: u32 = 202;
    pub const RIGHT_KNEE_ANGLE: u32 = 203;
    pub const LEFT_KNEE_ANGLE: u32 = 204;
    pub const RIGHT_KNEE_SPEED: u32 = 205;
    pub const LEFT_KNEE_SPEED: u32 = 206;
    pub const RIGHT_KNEE_REFERENCE: u32 = 207;
    pub const LEFT_KNEE_REFERENCE: u32 = 208;
    pub const CADENCE_REFERENCE_SIGNAL: u32 = 209;

    pub const RIGHT_PULSE_WIDTH: u32 = 300;
    pub const LEFT_PULSE_WIDTH: u32 = 301;
    pub const CLUTCH_COMMAND: u32 = 302;
    pub const RIGHT_PHASE: u32 = 303;
    pub const LEFT_PHASE: u32 = 304;
    pub const CLUTCH_DECISION: u32 = 305;
    pub const CADENCE_ERROR: u32 = 306;
    pub const RIGHT_TRACKING_ERROR: u32 = 307;
    pub const LEFT_TRACKING_ERROR: u32 = 308;
    pub const FLYWHEEL_SPEED_SCALED: u32 = 309;
    pub const CLUTCH_ACTIVE: u32 = 310;
    pub const CONTROLLER_TICKS: u32 = 311;
    pub const RIGHT_UNSATURATED_PULSE_WIDTH: u32 = 312;
    pub const LEFT_UNSATURATED_PULSE_WIDTH: u32 = 313;
}

const DEG: f64 = PI / 180.0;
const RPM: f64 = PI / 30.0;

use Variable as V;

pub const VARIABLES: &[Variable] = &[
    V::parameter(vr::SAMPLE_PERIOD, "sample_period", Start::Real(0.005), "s",
        "Controller sample period; a communication step runs every tick in it (thesis: 200 Hz)"),
    V::parameter(vr::REFERENCE_MODE, "reference_mode", Start::Integer(2), "",
        "1 knee trajectory (chapter 3, inputs right/left_knee_reference), 2 cadence (chapters 4-6)"),
    V::parameter(vr::LAW, "law", Start::Integer(2), "",
        "1 PID (eq. 3.1, derivative filter, anti-windup), 2 Mamdani PD-like fuzzy (Tables 3.1/4.4)"),
    V::parameter(vr::CADENCE_REFERENCE, "cadence_reference", Start::Real(35.0 * RPM), "rad/s",
        "Cadence reference (35 rpm); also the reference of the crank clutch logics").tunable().display("rpm"),
    V::parameter(vr::PULSE_WIDTH_MAX, "pulse_width_max", Start::Real(500.0), "us",
        "Pulse widths are saturated to [0, pulse_width_max]"),
    V::parameter(vr::PUSH_START, "push_start", Start::Real(9.8227 * DEG), "rad",
        "K8: start of the push window on each leg's own crank angle, in [0, 360) deg (Table 6.1)").display("deg"),
    V::parameter(vr::PUSH_END, "push_end", Start::Real(122.2180 * DEG), "rad",
        "K9: end of the push window (half-open; start > end wraps through 360 deg) (Table 6.1)").display("deg"),
    V::parameter(vr::RESIST_ENABLED, "resist_enabled", Start::Boolean(false), "",
        "Stimulate in the resist window to brake (chapters 3.3-3.4, 4.5.1)"),
    V::parameter(vr::RESIST_START, "resist_start", Start::Real(300.0 * DEG), "rad",
        "Start of the resist window on the leg's own crank angle (not printed in the thesis; chosen)").display("deg"),
    V::parameter(vr::RESIST_END, "resist_end", Start::Real(350.0 * DEG), "rad",
        "End of the resist window (half-open, may wrap)").display("deg"),
    V::parameter(vr::K1_ERROR_GAIN, "k1_error_gain", Start::Real(0.0139), "",
        "K1 push fuzzy error gain, per degree of knee error (mode 1) or per deg/s of cadence error (mode 2), so the thesis's values apply (Table 6.1 0.0139; ch. 3 G1 0.008)"),
    V::parameter(vr::K2_CHANGE_GAIN, "k2_change_gain", Start::Real(0.0166), "",
        "K2 push fuzzy change-of-error gain, per deg/s (mode 1) or per deg/s2 (mode 2), rate per second (Table 6.1 0.0166; ch. 3 G2 0.0032)"),
    V::parameter(vr::K3_OUTPUT_GAIN, "k3_output_gain", Start::Real(246.2690), "us",
        "K3 push fuzzy output gain (Table 6.1 246.269; ch. 3 G3 900)"),
    V::parameter(vr::K4_REFERENCE_PULSE_WIDTH, "k4_reference_pulse_width", Start::Real(212.0339), "us",
        "K4 reference pulse width added to the push fuzzy output (Table 6.1 212.03; ch. 3: 0)"),
    V::parameter(vr::K6_OUTPUT_MIN, "k6_output_min", Start::Real(-0.6684), "",
        "K6 lower saturation of the push FLC output before K3, in [-1, 1], <= K7 (Table 6.1 -0.6684)"),
    V::parameter(vr::K7_OUTPUT_MAX, "k7_output_max", Start::Real(0.6917), "",
        "K7 upper saturation of the push FLC output before K3, in [-1, 1] (Table 6.1 0.6917)"),
    V::parameter(vr::RESIST_K1_ERROR_GAIN, "resist_k1_error_gain", Start::Real(0.0139), "",
        "Resist fuzzy error gain, per degree (mode 1) or per deg/s (mode 2) of the braking error (ch. 3 G4 0.016)"),
    V::parameter(vr::RESIST_K2_CHANGE_GAIN, "resist_k2_change_gain", Start::Real(0.0166), "",
        "Resist fuzzy change-of-error gain, per deg/s (mode 1) or per deg/s2 (mode 2) (ch. 3 G5 0.0034)"),
    V::parameter(vr::RESIST_K3_OUTPUT_GAIN, "resist_k3_output_gain", Start::Real(246.2690), "us",
        "Resist fuzzy output gain (ch. 3 G6 900)"),
    V::parameter(vr::RESIST_K4_REFERENCE_PULSE_WIDTH, "resist_k4_reference_pulse_width", Start::Real(0.0), "us",
        "Resist reference pulse width"),
    V::parameter(vr::RESIST_K6_OUTPUT_MIN, "resist_k6_output_min", Start::Real(0.0), "",
        "Resist FLC output lower saturation, in [-1, 1], <= resist_k7_output_max"),
    V::parameter(vr::RESIST_K7_OUTPUT_MAX, "resist_k7_output_max", Start::Real(1.0), "",
        "Resist FLC output upper saturation, in [-1, 1]"),
    V::parameter(vr::PUSH_KP, "push_kp", Start::Real(3.6), "",
        "Push PID proportional gain, us per degree of knee error (mode 1) or per deg/s of cadence error (mode 2) (PID1/PID4: 3.6)"),
    V::parameter(vr::PUSH_KI, "push_ki", Start::Real(0.0), "",
        "Push PID integral gain, us per degree-second (mode 1) or per degree (mode 2) (thesis: 0)"),
    V::parameter(vr::PUSH_KD, "push_kd", Start::Real(2.1), "",
        "Push PID derivative gain, us per deg/s (mode 1) or per deg/s2 (mode 2) (PID1/PID4: 2.1)"),
    V::parameter(vr::RESIST_KP, "resist_kp", Start::Real(4.0), "",
        "Resist PID proportional gain, us per degree (mode 1) or per deg/s (mode 2) (PID2/PID3: 4)"),
    V::parameter(vr::RESIST_KI, "resist_ki", Start::Real(0.0), "",
        "Resist PID integral gain, us per degree-second (mode 1) or per degree (mode 2) (thesis: 0)"),
    V::parameter(vr::RESIST_KD, "resist_kd", Start::Real(1.8), "",
        "Resist PID derivative gain, us per deg/s (mode 1) or per deg/s2 (mode 2) (PID2/PID3: 1.8)"),
    V::parameter(vr::DERIVATIVE_FILTER_TIME, "derivative_filter_time", Start::Real(0.01), "s",
        "First-order filter time constant of the error rate (PID derivative and fuzzy change of error); 0 = backward difference"),
    V::parameter(vr::CLUTCH_LOGIC, "clutch_logic", Start::Integer(2), "",
        "0 off, 1 boolean_crank (ch. 3 scenario II, ch. 5), 2 fuzzy_crank (Table 4.5), 3 fuzzy_knee (Table 3.2)"),
    V::parameter(vr::FAVSF, "favsf", Start::Real(0.3201), "",
        "K5 flywheel angular velocity scaling factor applied before comparison (Table 6.1 0.3201; ch. 5 uses the gear ratio)"),
    V::parameter(vr::CLUTCH_ACTIVATION_TIME, "clutch_activation_time", Start::Real(1.6429), "s",
        "K11: the clutch logic acts only from this time after the start (Table 6.1 1.6429)"),
    V::parameter(vr::CLUTCH_THRESHOLD, "clutch_threshold", Start::Real(0.5), "",
        "The clutch engages while clutch_decision > threshold, in [0, 1) (not printed in the thesis)"),
    V::parameter(vr::CLUTCH_MIN_DWELL, "clutch_min_dwell", Start::Real(0.0), "s",
        "Hold each clutch decision at least this long (rounded up to whole ticks); 0 = the thesis"),
    V::parameter(vr::CLUTCH_HYSTERESIS, "clutch_hysteresis", Start::Real(0.0), "rad/s",
        "While engaged, the crank logics see the crank speed moved h away from the reference and the flywheel h the other way; 0 = the thesis"),
    V::parameter(vr::CLUTCH_MF_SPACING, "clutch_mf_spacing", Start::Real(5.0 * RPM), "rad/s",
        "fuzzy_crank: spacing of the modified-Gaussian sets VerySlow..VeryFast, centred at reference + (-1.5, -0.5, 0.5, 1.5) spacing, 50 % overlap").display("rpm"),
    V::parameter(vr::KNEE_LOGIC_SPEED_MAX, "knee_logic_speed_max", Start::Real(6.0), "rad/s",
        "fuzzy_knee: Gaussian sets Low..V.Fast equally spaced on [0, this] for |knee speed| and scaled flywheel speed"),
    V::parameter(vr::KNEE_LOGIC_ERROR_WIDTH, "knee_logic_error_width", Start::Real(2.0 * DEG), "rad",
        "fuzzy_knee: PI-shaped Neg/Pos tracking-error sets cross at 0 and are full beyond -/+ this").display("deg"),
    V::parameter(vr::KNEE_LOGIC_RIGHT_CENTRE, "knee_logic_right_centre", Start::Real(90.0 * DEG), "rad",
        "fuzzy_knee: centre of the PI-shaped Right crank-angle set (Left is 180 deg later)").display("deg"),
    V::parameter(vr::CADENCE_REFERENCE_FROM_INPUT, "cadence_reference_from_input", Start::Boolean(false), "",
        "Take the cadence reference from the input cadence_reference_signal instead of the parameter"),
    V::input(vr::CRANK_ANGLE, "crank_angle", Start::Real(110.0 * DEG), "rad",
        "Crank angle (any value; wrapped internally). Right leg's own angle; left = +180 deg").display("deg"),
    V::input(vr::CRANK_SPEED, "crank_speed", Start::Real(0.0), "rad/s", "Crank speed").display("rpm"),
    V::input(vr::FLYWHEEL_SPEED, "flywheel_speed", Start::Real(0.0), "rad/s",
        "Flywheel speed (its own, not referred); multiplied by favsf before comparison").display("rpm"),
    V::input(vr::RIGHT_KNEE_ANGLE, "right_knee_angle", Start::Real(0.0), "rad", "Right knee flexion angle").display("deg"),
    V::input(vr::LEFT_KNEE_ANGLE, "left_knee_angle", Start::Real(0.0), "rad", "Left knee flexion angle").display("deg"),
    V::input(vr::RIGHT_KNEE_SPEED, "right_knee_speed", Start::Real(0.0), "rad/s", "Right knee flexion speed"),
    V::input(vr::LEFT_KNEE_SPEED, "left_knee_speed", Start::Real(0.0), "rad/s", "Left knee flexion speed"),
    V::input(vr::RIGHT_KNEE_REFERENCE, "right_knee_reference", Start::Real(0.0), "rad",
        "Right knee reference angle (reference_mode 1)").display("deg"),
    V::input(vr::LEFT_KNEE_REFERENCE, "left_knee_reference", Start::Real(0.0), "rad",
        "Left knee reference angle (reference_mode 1)").display("deg"),
    V::input(vr::CADENCE_REFERENCE_SIGNAL, "cadence_reference_signal", Start::Real(35.0 * RPM), "rad/s",
        "Cadence reference used when cadence_reference_from_input").display("rpm"),
    V::output(vr::RIGHT_PULSE_WIDTH, "right_pulse_width", VarType::Real, "us",
        "Right quadriceps pulse width, saturated to [0, pulse_width_max]"),
    V::output(vr::LEFT_PULSE_WIDTH, "left_pulse_width", VarType::Real, "us",
        "Left quadriceps pulse width, saturated to [0, pulse_width_max]"),
    V::output(vr::CLUTCH_COMMAND, "clutch_command", VarType::Boolean, "",
        "Clutch engage command (after threshold, activation time, hysteresis, dwell)"),
    V::output(vr::RIGHT_PHASE, "right_phase", VarType::Integer, "", "Right leg phase: 0 rest, 1 push, 2 resist"),
    V::output(vr::LEFT_PHASE, "left_phase", VarType::Integer, "", "Left leg phase: 0 rest, 1 push, 2 resist"),
    V::output(vr::CLUTCH_DECISION, "clutch_decision", VarType::Real, "",
        "Clutch logic decision value before the threshold (0..1; Boolean logic 0 or 1)"),
    V::output(vr::CADENCE_ERROR, "cadence_error", VarType::Real, "rad/s",
        "Cadence reference - crank speed (positive = too slow)").display("rpm"),
    V::output(vr::RIGHT_TRACKING_ERROR, "right_tracking_error", VarType::Real, "rad",
        "Right knee angle - reference (positive = more flexed than the reference)").display("deg"),
    V::output(vr::LEFT_TRACKING_ERROR, "left_tracking_error", VarType::Real, "rad",
        "Left knee angle - reference (positive = more flexed than the reference)").display("deg"),
    V::output(vr::FLYWHEEL_SPEED_SCALED, "flywheel_speed_scaled", VarType::Real, "rad/s",
        "favsf * flywheel_speed, as the clutch logic compares it").display("rpm"),
    V::output(vr::CLUTCH_ACTIVE, "clutch_active", VarType::Boolean, "",
        "The clutch logic is past clutch_activation_time"),
    V::output(vr::CONTROLLER_TICKS, "controller_ticks", VarType::Integer, "",
        "Controller ticks run since the start (tick 0 at the start time)"),
    V::output(vr::RIGHT_UNSATURATED_PULSE_WIDTH, "right_unsaturated_pulse_width", VarType::Real, "us",
        "Right law output before saturation (0 at rest)"),
    V::output(vr::LEFT_UNSATURATED_PULSE_WIDTH, "left_unsaturated_pulse_width", VarType::Real, "us",
        "Left law output before saturation (0 at rest)"),
];

/// The `fes_controller` FMU.
#[derive(Clone, Serialize, Deserialize)]
pub struct ControllerFmu {
    controller: Option<Controller>,
}

fn read_params(v: &Values) -> Result<ControllerParams, String> {
    let reference_mode = match v.integer(vr::REFERENCE_MODE) {
        1 => ReferenceMode::KneeTrajectory,
        2 => ReferenceMode::Cadence,
        x => return Err(format!("reference_mode = {x} is invalid: must be 1 (knee trajectory) or 2 (cadence)")),
    };
    let law = match v.integer(vr::LAW) {
        1 => Law::Pid,
        2 => Law::Fuzzy,
        x => return Err(format!("law = {x} is invalid: must be 1 (pid) or 2 (fuzzy)")),
    };
    let clutch_logic = ClutchLogic::from_int(v.integer(vr::CLUTCH_LOGIC)).ok_or_else(|| {
        format!(
            "clutch_logic = {} is invalid: must be 0 (off), 1 (boolean_crank), 2 (fuzzy_crank) or 3 (fuzzy_knee)",
            v.integer(vr::CLUTCH_LOGIC)
        )
    })?;
    let resist_window = Window { start: v.real(vr::RESIST_START), end: v.real(vr::RESIST_END) };
    let fuzzy = |k1, k2, k3, k4, k6, k7| FuzzyGains {
        k1: v.real(k1),
        k2: v.real(k2),
        k3: v.real(k3),
        k4: v.real(k4),
        k6: v.real(k6),
        k7: v.real(k7),
    };
    let pid = |kp, ki, kd| PidGains { kp: v.real(kp), ki: v.real(ki), kd: v.real(kd) };
    let p = ControllerParams {
        sample_period: v.real(vr::SAMPLE_PERIOD),
        reference_mode,
        law,
        cadence_reference: v.real(vr::CADENCE_REFERENCE),
        cadence_reference_from_input: v.boolean(vr::CADENCE_REFERENCE_FROM_INPUT),
        pulse_width_max: v.real(vr::PULSE_WIDTH_MAX),
        push: Window { start: v.real(vr::PUSH_START), end: v.real(vr::PUSH_END) },
        resist: if v.boolean(vr::RESIST_ENABLED) { Some(resist_window) } else { None },
        resist_window,
        push_fuzzy: fuzzy(
            vr::K1_ERROR_GAIN,
            vr::K2_CHANGE_GAIN,
            vr::K3_OUTPUT_GAIN,
            vr::K4_REFERENCE_PULSE_WIDTH,
            vr::K6_OUTPUT_MIN,
            vr::K7_OUTPUT_MAX,
        ),
        resist_fuzzy: fuzzy(
            vr::RESIST_K1_ERROR_GAIN,
            vr::RESIST_K2_CHANGE_GAIN,
            vr::RESIST_K3_OUTPUT_GAIN,
            vr::RESIST_K4_REFERENCE_PULSE_WIDTH,
            vr::RESIST_K6_OUTPUT_MIN,
            vr::RESIST_K7_OUTPUT_MAX,
        ),
        push_pid: pid(vr::PUSH_KP, vr::PUSH_KI, vr::PUSH_KD),
        resist_pid: pid(vr::RESIST_KP, vr::RESIST_KI, vr::RESIST_KD),
        derivative_filter_time: v.real(vr::DERIVATIVE_FILTER_TIME),
        clutch_logic,
        favsf: v.real(vr::FAVSF),
        clutch_activation_time: v.real(vr::CLUTCH_ACTIVATION_TIME),
        clutch_threshold: v.real(vr::CLUTCH_THRESHOLD),
        clutch_min_dwell: v.real(vr::CLUTCH_MIN_DWELL),
        clutch_hysteresis: v.real(vr::CLUTCH_HYSTERESIS),
        clutch_sets: ClutchSets {
            spacing: v.real(vr::CLUTCH_MF_SPACING),
            knee_speed_max: v.real(vr::KNEE_LOGIC_SPEED_MAX),
            knee_error_width: v.real(vr::KNEE_LOGIC_ERROR_WIDTH),
            knee_right_centre: v.real(vr::KNEE_LOGIC_RIGHT_CENTRE),
        },
    };
    p.validate()?;
    Ok(p)
}

/// Read the inputs, rejecting non-finite values (the glue already refuses to set them).
fn read_inputs(v: &Values) -> Result<Inputs, String> {
    const NAMES: [(u32, &str); 10] = [
        (vr::CRANK_ANGLE, "crank_angle"),
        (vr::CRANK_SPEED, "crank_speed"),
        (vr::FLYWHEEL_SPEED, "flywheel_speed"),
        (vr::RIGHT_KNEE_ANGLE, "right_knee_angle"),
        (vr::LEFT_KNEE_ANGLE, "left_knee_angle"),
        (vr::RIGHT_KNEE_SPEED, "right_knee_speed"),
        (vr::LEFT_KNEE_SPEED, "left_knee_speed"),
        (vr::RIGHT_KNEE_REFERENCE, "right_knee_reference"),
        (vr::LEFT_KNEE_REFERENCE, "left_knee_reference"),
        (vr::CADENCE_REFERENCE_SIGNAL, "cadence_reference_signal"),
    ];
    for (r, name) in NAMES {
        let x = v.real(r);
        if !x.is_finite() {
            return Err(format!("input {name} = {x} is not a finite number"));
        }
    }
    Ok(Inputs {
        crank_angle: v.real(vr::CRANK_ANGLE),
        crank_speed: v.real(vr::CRANK_SPEED),
        flywheel_speed: v.real(vr::FLYWHEEL_SPEED),
        knee_angle: [v.real(vr::RIGHT_KNEE_ANGLE), v.real(vr::LEFT_KNEE_ANGLE)],
        knee_speed: [v.real(vr::RIGHT_KNEE_SPEED), v.real(vr::LEFT_KNEE_SPEED)],
        knee_reference: [v.real(vr::RIGHT_KNEE_REFERENCE), v.real(vr::LEFT_KNEE_REFERENCE)],
        cadence_reference_signal: v.real(vr::CADENCE_REFERENCE_SIGNAL),
    })
}

fn write_outputs(c: &Controller, v: &mut Values) {
    let o = c.outputs();
    v.set_real(vr::RIGHT_PULSE_WIDTH, o.pulse_width[0]);
    v.set_real(vr::LEFT_PULSE_WIDTH, o.pulse_width[1]);
    v.set_boolean(vr::CLUTCH_COMMAND, o.clutch_command);
    v.set_integer(vr::RIGHT_PHASE, o.phase[0] as i32);
    v.set_integer(vr::LEFT_PHASE, o.phase[1] as i32);
    v.set_real(vr::CLUTCH_DECISION, o.clutch_decision);
    v.set_real(vr::CADENCE_ERROR, o.cadence_error);
    v.set_real(vr::RIGHT_TRACKING_ERROR, o.tracking_error[0]);
    v.set_real(vr::LEFT_TRACKING_ERROR, o.tracking_error[1]);
    v.set_real(vr::FLYWHEEL_SPEED_SCALED, o.flywheel_speed_scaled);
    v.set_boolean(vr::CLUTCH_ACTIVE, o.clutch_active);
    v.set_integer(vr::CONTROLLER_TICKS, c.ticks().min(i32::MAX as i64) as i32);
    v.set_real(vr::RIGHT_UNSATURATED_PULSE_WIDTH, o.unsaturated_pulse_width[0]);
    v.set_real(vr::LEFT_UNSATURATED_PULSE_WIDTH, o.unsaturated_pulse_width[1]);
}

impl Model for ControllerFmu {
    const MODEL_IDENTIFIER: &'static str = "fes_controller";
    const GUID: &'static str = "{6f1c2a1e-5b7d-4c1a-9b1e-0fe5b1cec0de}";
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn new() -> Self {
        ControllerFmu { controller: None }
    }

    /// Validates the parameters, builds the fuzzy systems and runs tick 0 at `start_time`
    /// with the inputs' current values.
    fn initialize(&mut self, values: &mut Values, start_time: f64, _ctx: &mut Context) -> Result<(), String> {
        let params = read_params(values)?;
        let inputs = read_inputs(values)?;
        let mut c = Controller::new(params, start_time)?;
        c.tick(&inputs);
        write_outputs(&c, values);
        self.controller = Some(c);
        Ok(())
    }

    /// Runs the ticks in (t, t + h] (see `controller` module docs for non-multiple steps).
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, _ctx: &mut Context) -> Result<(), String> {
        let inputs = read_inputs(values)?;
        let c = self.controller.as_mut().ok_or("do_step before initialisation")?;
        c.advance_to(t + h, &inputs);
        write_outputs(c, values);
        Ok(())
    }

    fn parameters_changed(&mut self, values: &mut Values, _ctx: &mut Context) -> Result<(), String> {
        if let Some(c) = self.controller.as_mut() {
            c.set_cadence_reference(values.real(vr::CADENCE_REFERENCE))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variable_table_is_consistent() {
        if let Err(e) = fmi2_export::md::check_variable_table(VARIABLES) {
            panic!("{e:#?}");
        }
        // Start values agree with ControllerParams::default().
        let v = Values::from_variables(VARIABLES);
        let p = read_params(&v).unwrap();
        let d = ControllerParams::default();
        assert_eq!(p.sample_period, d.sample_period);
        assert_eq!(p.push_fuzzy, d.push_fuzzy);
        assert_eq!(p.resist_fuzzy, d.resist_fuzzy);
        assert_eq!(p.push_pid, d.push_pid);
        assert_eq!(p.resist_pid, d.resist_pid);
        assert_eq!(p.clutch_logic, d.clutch_logic);
        assert_eq!((p.favsf, p.clutch_activation_time, p.clutch_threshold), (d.favsf, d.clutch_activation_time, d.clutch_threshold));
        assert!((p.push.start - d.push.start).abs() < 1e-15 && (p.push.end - d.push.end).abs() < 1e-15);
        assert!((p.clutch_sets.spacing - d.clutch_sets.spacing).abs() < 1e-15);
        assert!((p.cadence_reference - d.cadence_reference).abs() < 1e-15);
    }
}
