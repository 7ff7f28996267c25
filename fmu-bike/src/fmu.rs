//! FMI 2.0 adapter of `fes_bike` (variable names and units of INTERFACES.md).
//!
//! Parameters are read and validated at `initialize` into typed structs; `do_step` reads
//! inputs by value reference, advances the [`Plant`] and writes every output. No lookups by
//! name and no allocation while stepping.

use crate::drivetrain::{BearingParams, ClutchModel, FlywheelParams};
use crate::dynamics::{Coupling, Inputs, Order, Plant, PlantParams, E_CL, E_DISS, E_EL, W_DRV, W_LOAD, W_MUS};
use crate::kinematics::Geometry;
use crate::passive::{PassiveModel, PassiveParams};
use fmi2_export::{Context, Model, Start, Values, VarType, Variable};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Value references: parameters from 0, inputs from 200, outputs from 300 (table order).
pub mod vr {
    pub const BODY_HEIGHT: u32 = 0;
    pub const BODY_MASS: u32 = 1;
    pub const TRUNK_RECLINE: u32 = 2;
    pub const CRANK_X: u32 = 3;
    pub const CRANK_Y: u32 = 4;
    pub const CRANK_LENGTH: u32 = 5;
    pub const PEDAL_FORWARD_OFFSET: u32 = 6;
    pub const CRANK_ASSEMBLY_INERTIA: u32 = 7;
    pub const GRAVITY: u32 = 8;
    pub const PASSIVE_MODEL: u32 = 9;
    pub const KNEE_DAMPING: u32 = 10;
    pub const HIP_DAMPING: u32 = 11;
    pub const BEARING_FRICTION_COEFFICIENT: u32 = 12;
    pub const BEARING_RADIUS: u32 = 13;
    pub const FLYWHEEL_ENABLED: u32 = 14;
    pub const FLYWHEEL_MASS: u32 = 15;
    pub const FLYWHEEL_RADIUS: u32 = 16;
    pub const GEAR_RATIO: u32 = 17;
    pub const FLYWHEEL_FRICTION_TORQUE: u32 = 18;
    pub const CLUTCH_MODEL: u32 = 19;
    pub const CLUTCH_TORQUE_CAPACITY: u32 = 20;
    pub const CLUTCH_TIME_CONSTANT: u32 = 21;
    pub const DRIVE_MODE: u32 = 22;
    pub const DRIVE_CADENCE: u32 = 23;
    pub const INITIAL_CRANK_ANGLE: u32 = 24;
    pub const INITIAL_CRANK_SPEED: u32 = 25;
    pub const INITIAL_FLYWHEEL_SPEED: u32 = 26;
    pub const MAX_INTERNAL_STEP: u32 = 27;
    pub const BEARING_LOAD: u32 = 28;
    pub const FRICTION_SMOOTHING_SPEED: u32 = 29;
    pub const MIN_KNEE_FLEXION: u32 = 30;
    pub const INTEGRATOR_ORDER: u32 = 31;

    pub const RIGHT_KNEE_EXTENSION_TORQUE: u32 = 200;
    pub const RIGHT_HIP_FLEXION_TORQUE: u32 = 201;
    pub const LEFT_KNEE_EXTENSION_TORQUE: u32 = 202;
    pub const LEFT_HIP_FLEXION_TORQUE: u32 = 203;
    pub const LOAD_TORQUE: u32 = 204;
    pub const CLUTCH_COMMAND: u32 = 205;

    pub const CRANK_ANGLE: u32 = 300;
    pub const CRANK_ANGLE_UNWRAPPED: u32 = 301;
    pub const CRANK_SPEED: u32 = 302;
    pub const CRANK_ACCELERATION: u32 = 303;
    pub const FLYWHEEL_SPEED: u32 = 304;
    pub const FLYWHEEL_SPEED_REFERRED: u32 = 305;
    pub const RIGHT_KNEE_ANGLE: u32 = 306;
    pub const RIGHT_KNEE_SPEED: u32 = 307;
    pub const RIGHT_HIP_ANGLE: u32 = 308;
    pub const RIGHT_HIP_SPEED: u32 = 309;
    pub const LEFT_KNEE_ANGLE: u32 = 310;
    pub const LEFT_KNEE_SPEED: u32 = 311;
    pub const LEFT_HIP_ANGLE: u32 = 312;
    pub const LEFT_HIP_SPEED: u32 = 313;
    pub const CRANK_INERTIA: u32 = 314;
    pub const MUSCLE_POWER: u32 = 315;
    pub const FLYWHEEL_POWER: u32 = 316;
    pub const FLYWHEEL_ENERGY: u32 = 317;
    pub const KINETIC_ENERGY: u32 = 318;
    pub const POTENTIAL_ENERGY: u32 = 319;
    pub const ELASTIC_ENERGY: u32 = 320;
    pub const DISSIPATED_ENERGY: u32 = 321;
    pub const CLUTCH_ENGAGED: u32 = 322;
    pub const CLUTCH_ENGAGEMENTS: u32 = 323;
    pub const CLUTCH_DISSIPATED_ENERGY: u32 = 324;
    pub const EFFECTIVE_INERTIA: u32 = 325;
    pub const CLUTCH_TORQUE: u32 = 326;
    pub const CLUTCH_ENGAGEMENT: u32 = 327;
    pub const DRIVE_TORQUE: u32 = 328;
    pub const MUSCLE_WORK: u32 = 329;
    pub const LOAD_WORK: u32 = 330;
    pub const DRIVE_WORK: u32 = 331;
    pub const ENERGY_BALANCE_ERROR: u32 = 332;
    pub const FLYWHEEL_ANGLE: u32 = 333;
}

const RPM: f64 = PI / 30.0;

pub const VARIABLES: &[Variable] = &[
    // ----- parameters -----
    Variable::parameter(vr::BODY_HEIGHT, "body_height", Start::Real(1.80), "m", "Body height H; Winter anthropometrics scale from it (thesis Table 2.1)"),
    Variable::parameter(vr::BODY_MASS, "body_mass", Start::Real(70.0), "kg", "Body mass M; Winter segment masses scale from it (thesis Table 2.2)"),
    Variable::parameter(vr::TRUNK_RECLINE, "trunk_recline", Start::Real(60.0 * PI / 180.0), "rad", "Trunk inclination back from vertical; sets hip flexion (default 60 deg, semi-supine posture: hip 58-95 deg at the default crank)").display("deg"),
    Variable::parameter(vr::CRANK_X, "crank_x", Start::Real(0.70), "m", "Crank centre forward of the hip"),
    Variable::parameter(vr::CRANK_Y, "crank_y", Start::Real(0.0), "m", "Crank centre above the hip"),
    Variable::parameter(vr::CRANK_LENGTH, "crank_length", Start::Real(0.14), "m", "Crank arm length"),
    Variable::parameter(vr::PEDAL_FORWARD_OFFSET, "pedal_forward_offset", Start::Real(0.0), "m", "Pedal spindle offset perpendicular to the shank axis toward the toes (the spindle is at shank length + foot height along it)"),
    Variable::parameter(vr::CRANK_ASSEMBLY_INERTIA, "crank_assembly_inertia", Start::Real(0.01), "kg.m2", "Crank, pedals and shaft about the crank axis"),
    Variable::parameter(vr::GRAVITY, "gravity", Start::Real(9.81), "m/s2", "Gravitational acceleration; 0 for the inertia measurement (thesis eq. 5.3)"),
    Variable::parameter(vr::PASSIVE_MODEL, "passive_model", Start::Integer(2), "", "Passive joint moments: 0 none, 1 viscous only, 2 Edrich elastic (thesis eq. 4.14, Table 4.1) + viscous"),
    Variable::parameter(vr::KNEE_DAMPING, "knee_damping", Start::Real(1.0), "N.m.s/rad", "Knee viscous damping (thesis eq. 4.15; chapter 3 used 0.287)"),
    Variable::parameter(vr::HIP_DAMPING, "hip_damping", Start::Real(2.0), "N.m.s/rad", "Hip viscous damping (thesis eq. 4.15; chapter 3 used 0)"),
    Variable::parameter(vr::BEARING_FRICTION_COEFFICIENT, "bearing_friction_coefficient", Start::Real(0.0015), "", "Crank ball-bearing rotational friction coefficient (thesis ch. 2.4)"),
    Variable::parameter(vr::BEARING_RADIUS, "bearing_radius", Start::Real(0.01), "m", "Crank bearing effective radius (thesis ch. 2.4)"),
    Variable::parameter(vr::FLYWHEEL_ENABLED, "flywheel_enabled", Start::Boolean(true), "", "false: no flywheel, the clutch command is ignored"),
    Variable::parameter(vr::FLYWHEEL_MASS, "flywheel_mass", Start::Real(5.0), "kg", "Solid-disc flywheel mass (GA parameter K10)"),
    Variable::parameter(vr::FLYWHEEL_RADIUS, "flywheel_radius", Start::Real(0.2), "m", "Flywheel radius; inertia m r^2 / 2 (thesis eq. 5.5)"),
    Variable::parameter(vr::GEAR_RATIO, "gear_ratio", Start::Real(0.83), "", "R = crank speed / flywheel speed (thesis eq. A.16); referred inertia I_f / R^2 (eq. 5.11)"),
    Variable::parameter(vr::FLYWHEEL_FRICTION_TORQUE, "flywheel_friction_torque", Start::Real(0.005), "N.m", "Flywheel bearing friction torque (regularised Coulomb)"),
    Variable::parameter(vr::CLUTCH_MODEL, "clutch_model", Start::Integer(0), "", "0 rigid (momentum-conserving lock), 1 friction (lag, torque capacity, slip)"),
    Variable::parameter(vr::CLUTCH_TORQUE_CAPACITY, "clutch_torque_capacity", Start::Real(10.0), "N.m", "Friction clutch torque capacity, crank side"),
    Variable::parameter(vr::CLUTCH_TIME_CONSTANT, "clutch_time_constant", Start::Real(0.02), "s", "Friction clutch engagement time constant"),
    Variable::parameter(vr::DRIVE_MODE, "drive_mode", Start::Integer(0), "", "0 free, 1 crank driven at drive_cadence (reference knee trajectories, thesis ch. 3.2)"),
    Variable::parameter(vr::DRIVE_CADENCE, "drive_cadence", Start::Real(35.0 * RPM), "rad/s", "Crank speed in drive mode").display("rpm"),
    Variable::parameter(vr::INITIAL_CRANK_ANGLE, "initial_crank_angle", Start::Real(110.0 * PI / 180.0), "rad", "Crank angle at the start time (right arm; 0 = pointing back toward the hip)").display("deg"),
    Variable::parameter(vr::INITIAL_CRANK_SPEED, "initial_crank_speed", Start::Real(0.0), "rad/s", "Crank speed at the start time (ignored in drive mode)").display("rpm"),
    Variable::parameter(vr::INITIAL_FLYWHEEL_SPEED, "initial_flywheel_speed", Start::Real(0.0), "rad/s", "Flywheel speed at the start time").display("rpm"),
    Variable::parameter(vr::MAX_INTERNAL_STEP, "max_internal_step", Start::Real(0.001), "s", "Upper bound of the internal Runge-Kutta step"),
    Variable::parameter(vr::BEARING_LOAD, "bearing_load", Start::Real(200.0), "N", "Constant normal load on the crank bearing (friction = coefficient * radius * load)"),
    Variable::parameter(vr::FRICTION_SMOOTHING_SPEED, "friction_smoothing_speed", Start::Real(0.01), "rad/s", "Coulomb friction regularisation speed: torque * tanh(speed / this)").display("rpm"),
    Variable::parameter(vr::MIN_KNEE_FLEXION, "min_knee_flexion", Start::Real(25.0 * PI / 180.0), "rad", "Smallest knee flexion the leg may reach over the revolution; a crank geometry needing less is unreachable (0 = purely geometric limit)").display("deg"),
    Variable::parameter(vr::INTEGRATOR_ORDER, "integrator_order", Start::Integer(5), "", "Internal fixed-step integrator: 5 Dormand-Prince 5th order (default), 4 classic RK4"),
    // ----- inputs -----
    Variable::input(vr::RIGHT_KNEE_EXTENSION_TORQUE, "right_knee_extension_torque", Start::Real(0.0), "N.m", "Right quadriceps knee extension torque"),
    Variable::input(vr::RIGHT_HIP_FLEXION_TORQUE, "right_hip_flexion_torque", Start::Real(0.0), "N.m", "Right rectus femoris hip flexion torque"),
    Variable::input(vr::LEFT_KNEE_EXTENSION_TORQUE, "left_knee_extension_torque", Start::Real(0.0), "N.m", "Left quadriceps knee extension torque"),
    Variable::input(vr::LEFT_HIP_FLEXION_TORQUE, "left_hip_flexion_torque", Start::Real(0.0), "N.m", "Left rectus femoris hip flexion torque"),
    Variable::input(vr::LOAD_TORQUE, "load_torque", Start::Real(0.0), "N.m", "External load torque on the crank, opposing positive crank speed (ergometer brake)"),
    Variable::input(vr::CLUTCH_COMMAND, "clutch_command", Start::Boolean(false), "", "Clutch engagement command"),
    // ----- outputs -----
    Variable::output(vr::CRANK_ANGLE, "crank_angle", VarType::Real, "rad", "Crank angle wrapped to [0, 2 pi)").display("deg"),
    Variable::output(vr::CRANK_ANGLE_UNWRAPPED, "crank_angle_unwrapped", VarType::Real, "rad", "Crank angle, not wrapped").display("deg"),
    Variable::output(vr::CRANK_SPEED, "crank_speed", VarType::Real, "rad/s", "Crank angular speed").display("rpm"),
    Variable::output(vr::CRANK_ACCELERATION, "crank_acceleration", VarType::Real, "rad/s2", "Crank angular acceleration with the current inputs"),
    Variable::output(vr::FLYWHEEL_SPEED, "flywheel_speed", VarType::Real, "rad/s", "Flywheel angular speed").display("rpm"),
    Variable::output(vr::FLYWHEEL_SPEED_REFERRED, "flywheel_speed_referred", VarType::Real, "rad/s", "Flywheel speed referred to the crank, gear_ratio * flywheel_speed").display("rpm"),
    Variable::output(vr::RIGHT_KNEE_ANGLE, "right_knee_angle", VarType::Real, "rad", "Right knee flexion (0 straight)").display("deg"),
    Variable::output(vr::RIGHT_KNEE_SPEED, "right_knee_speed", VarType::Real, "rad/s", "Right knee flexion speed"),
    Variable::output(vr::RIGHT_HIP_ANGLE, "right_hip_angle", VarType::Real, "rad", "Right hip flexion from the downward trunk axis").display("deg"),
    Variable::output(vr::RIGHT_HIP_SPEED, "right_hip_speed", VarType::Real, "rad/s", "Right hip flexion speed"),
    Variable::output(vr::LEFT_KNEE_ANGLE, "left_knee_angle", VarType::Real, "rad", "Left knee flexion (0 straight)").display("deg"),
    Variable::output(vr::LEFT_KNEE_SPEED, "left_knee_speed", VarType::Real, "rad/s", "Left knee flexion speed"),
    Variable::output(vr::LEFT_HIP_ANGLE, "left_hip_angle", VarType::Real, "rad", "Left hip flexion from the downward trunk axis").display("deg"),
    Variable::output(vr::LEFT_HIP_SPEED, "left_hip_speed", VarType::Real, "rad/s", "Left hip flexion speed"),
    Variable::output(vr::CRANK_INERTIA, "crank_inertia", VarType::Real, "kg.m2", "Crank-referred inertia I(theta) of legs + crank assembly, without the flywheel"),
    Variable::output(vr::MUSCLE_POWER, "muscle_power", VarType::Real, "W", "Muscle torques times joint speeds (power delivered to the crank)"),
    Variable::output(vr::FLYWHEEL_POWER, "flywheel_power", VarType::Real, "W", "Flywheel power I_f * flywheel acceleration * flywheel speed (thesis eq. 5.6)"),
    Variable::output(vr::FLYWHEEL_ENERGY, "flywheel_energy", VarType::Real, "J", "Flywheel kinetic energy (thesis eq. 5.4)"),
    Variable::output(vr::KINETIC_ENERGY, "kinetic_energy", VarType::Real, "J", "Kinetic energy of legs, crank and flywheel"),
    Variable::output(vr::POTENTIAL_ENERGY, "potential_energy", VarType::Real, "J", "Gravitational potential energy of the legs, zero at hip height"),
    Variable::output(vr::ELASTIC_ENERGY, "elastic_energy", VarType::Real, "J", "Work done against the passive elastic joint moments since the start"),
    Variable::output(vr::DISSIPATED_ENERGY, "dissipated_energy", VarType::Real, "J", "Energy dissipated by joint damping and bearing friction since the start"),
    Variable::output(vr::CLUTCH_ENGAGED, "clutch_engaged", VarType::Boolean, "", "Clutch engaged (rigid: locked; friction: engagement >= 0.5)"),
    Variable::output(vr::CLUTCH_ENGAGEMENTS, "clutch_engagements", VarType::Integer, "", "Number of clutch engagements (command off-to-on) since the start"),
    Variable::output(vr::CLUTCH_DISSIPATED_ENERGY, "clutch_dissipated_energy", VarType::Real, "J", "Energy dissipated in the clutch (rigid lock losses, friction slip) since the start"),
    Variable::output(vr::EFFECTIVE_INERTIA, "effective_inertia", VarType::Real, "kg.m2", "Crank-referred inertia including the flywheel when coupled (I + I_f / R^2)"),
    Variable::output(vr::CLUTCH_TORQUE, "clutch_torque", VarType::Real, "N.m", "Torque the clutch transmits from crank to flywheel, crank side"),
    Variable::output(vr::CLUTCH_ENGAGEMENT, "clutch_engagement", VarType::Real, "", "Clutch engagement 0..1 (friction model: lagged command)"),
    Variable::output(vr::DRIVE_TORQUE, "drive_torque", VarType::Real, "N.m", "Torque the drive applies to the crank in drive mode"),
    Variable::output(vr::MUSCLE_WORK, "muscle_work", VarType::Real, "J", "Work done by the muscle torques since the start"),
    Variable::output(vr::LOAD_WORK, "load_work", VarType::Real, "J", "Work absorbed by the load torque since the start"),
    Variable::output(vr::DRIVE_WORK, "drive_work", VarType::Real, "J", "Work done by the drive since the start"),
    Variable::output(vr::ENERGY_BALANCE_ERROR, "energy_balance_error", VarType::Real, "J", "kinetic + potential + elastic + dissipated + clutch_dissipated - muscle_work + load_work - drive_work, minus its start value (integration error)"),
    Variable::output(vr::FLYWHEEL_ANGLE, "flywheel_angle", VarType::Real, "rad", "Flywheel rotation angle since the start").display("deg"),
];

/// The `fes_bike` FMU model.
#[derive(Clone, Serialize, Deserialize)]
pub struct BikeFmu {
    plant: Option<Plant>,
}

/// Read every parameter into typed structs (initialisation only).
pub fn read_params(v: &Values) -> Result<PlantParams, String> {
    let passive = PassiveModel::from_int(v.integer(vr::PASSIVE_MODEL))?;
    let clutch_model = ClutchModel::from_int(v.integer(vr::CLUTCH_MODEL))?;
    let drive_mode = match v.integer(vr::DRIVE_MODE) {
        0 => false,
        1 => true,
        i => return Err(format!("drive_mode = {i} is invalid: allowed 0 (free), 1 (driven)")),
    };
    Ok(PlantParams {
        geometry: Geometry {
            body_height: v.real(vr::BODY_HEIGHT),
            body_mass: v.real(vr::BODY_MASS),
            trunk_recline: v.real(vr::TRUNK_RECLINE),
            crank_x: v.real(vr::CRANK_X),
            crank_y: v.real(vr::CRANK_Y),
            crank_length: v.real(vr::CRANK_LENGTH),
            pedal_forward_offset: v.real(vr::PEDAL_FORWARD_OFFSET),
            crank_assembly_inertia: v.real(vr::CRANK_ASSEMBLY_INERTIA),
            min_knee_flexion: v.real(vr::MIN_KNEE_FLEXION),
        },
        passive: PassiveParams {
            model: passive,
            knee_damping: v.real(vr::KNEE_DAMPING),
            hip_damping: v.real(vr::HIP_DAMPING),
        },
        bearing: BearingParams {
            coefficient: v.real(vr::BEARING_FRICTION_COEFFICIENT),
            radius: v.real(vr::BEARING_RADIUS),
            load: v.real(vr::BEARING_LOAD),
            smoothing_speed: v.real(vr::FRICTION_SMOOTHING_SPEED),
        },
        flywheel: FlywheelParams {
            enabled: v.boolean(vr::FLYWHEEL_ENABLED),
            mass: v.real(vr::FLYWHEEL_MASS),
            radius: v.real(vr::FLYWHEEL_RADIUS),
            gear_ratio: v.real(vr::GEAR_RATIO),
            friction_torque: v.real(vr::FLYWHEEL_FRICTION_TORQUE),
            clutch_model,
            clutch_torque_capacity: v.real(vr::CLUTCH_TORQUE_CAPACITY),
            clutch_time_constant: v.real(vr::CLUTCH_TIME_CONSTANT),
        },
        gravity: v.real(vr::GRAVITY),
        drive_mode,
        drive_cadence: v.real(vr::DRIVE_CADENCE),
        initial_crank_angle: v.real(vr::INITIAL_CRANK_ANGLE),
        initial_crank_speed: v.real(vr::INITIAL_CRANK_SPEED),
        initial_flywheel_speed: v.real(vr::INITIAL_FLYWHEEL_SPEED),
        max_internal_step: v.real(vr::MAX_INTERNAL_STEP),
        integrator_order: Order::from_int(v.integer(vr::INTEGRATOR_ORDER))?,
    })
}

#[inline]
fn read_inputs(v: &Values) -> Inputs {
    Inputs {
        right_knee_extension_torque: v.real(vr::RIGHT_KNEE_EXTENSION_TORQUE),
        right_hip_flexion_torque: v.real(vr::RIGHT_HIP_FLEXION_TORQUE),
        left_knee_extension_torque: v.real(vr::LEFT_KNEE_EXTENSION_TORQUE),
        left_hip_flexion_torque: v.real(vr::LEFT_HIP_FLEXION_TORQUE),
        load_torque: v.real(vr::LOAD_TORQUE),
        clutch_command: v.boolean(vr::CLUTCH_COMMAND),
    }
}

/// Write every output from the plant's current state.
pub fn write_outputs(plant: &Plant, u: &Inputs, v: &mut Values) {
    let ev = plant.eval_now(u);
    let x = &plant.x;
    let p = &plant.p;
    let th = x[crate::dynamics::TH];
    let mut wrapped = th.rem_euclid(2.0 * PI);
    if wrapped >= 2.0 * PI {
        wrapped = 0.0;
    }
    let w = x[crate::dynamics::W];
    let wf = x[crate::dynamics::WF];
    let rr = p.flywheel.gear_ratio;
    let pose = &ev.pose;
    let coupled = p.flywheel.enabled && plant.coupling == Coupling::Locked;
    v.set_real(vr::CRANK_ANGLE, wrapped);
    v.set_real(vr::CRANK_ANGLE_UNWRAPPED, th);
    v.set_real(vr::CRANK_SPEED, w);
    v.set_real(vr::CRANK_ACCELERATION, ev.crank_acceleration);
    v.set_real(vr::FLYWHEEL_SPEED, wf);
    v.set_real(vr::FLYWHEEL_SPEED_REFERRED, rr * wf);
    v.set_real(vr::FLYWHEEL_ANGLE, x[crate::dynamics::THF]);
    v.set_real(vr::RIGHT_KNEE_ANGLE, pose.right.knee.v);
    v.set_real(vr::RIGHT_KNEE_SPEED, ev.joint_speeds[0]);
    v.set_real(vr::RIGHT_HIP_ANGLE, pose.right.hip.v);
    v.set_real(vr::RIGHT_HIP_SPEED, ev.joint_speeds[1]);
    v.set_real(vr::LEFT_KNEE_ANGLE, pose.left.knee.v);
    v.set_real(vr::LEFT_KNEE_SPEED, ev.joint_speeds[2]);
    v.set_real(vr::LEFT_HIP_ANGLE, pose.left.hip.v);
    v.set_real(vr::LEFT_HIP_SPEED, ev.joint_speeds[3]);
    v.set_real(vr::CRANK_INERTIA, pose.inertia);
    let i_f = plant.flywheel_inertia();
    let eff = if coupled { pose.inertia + i_f / (rr * rr) } else { pose.inertia };
    v.set_real(vr::EFFECTIVE_INERTIA, eff);
    v.set_real(vr::MUSCLE_POWER, ev.muscle_power);
    v.set_real(vr::FLYWHEEL_POWER, i_f * ev.flywheel_acceleration * wf);
    let e_fly = 0.5 * i_f * wf * wf;
    v.set_real(vr::FLYWHEEL_ENERGY, e_fly);
    let ke = 0.5 * pose.inertia * w * w + e_fly;
    let pe = p.gravity * pose.mass_height.v;
    v.set_real(vr::KINETIC_ENERGY, ke);
    v.set_real(vr::POTENTIAL_ENERGY, pe);
    v.set_real(vr::ELASTIC_ENERGY, x[E_EL]);
    v.set_real(vr::DISSIPATED_ENERGY, x[E_DISS]);
    v.set_real(vr::CLUTCH_DISSIPATED_ENERGY, x[E_CL]);
    v.set_real(vr::MUSCLE_WORK, x[W_MUS]);
    v.set_real(vr::LOAD_WORK, x[W_LOAD]);
    v.set_real(vr::DRIVE_WORK, x[W_DRV]);
    let total = ke + pe + x[E_EL] + x[E_DISS] + x[E_CL] - x[W_MUS] + x[W_LOAD] - x[W_DRV];
    v.set_real(vr::ENERGY_BALANCE_ERROR, total - plant.energy0);
    let engaged = p.flywheel.enabled
        && match p.flywheel.clutch_model {
            ClutchModel::Rigid => coupled,
            ClutchModel::Friction => plant.engagement >= 0.5,
        };
    v.set_boolean(vr::CLUTCH_ENGAGED, engaged);
    v.set_integer(vr::CLUTCH_ENGAGEMENTS, plant.engagements.min(i32::MAX as u32) as i32);
    v.set_real(vr::CLUTCH_TORQUE, ev.clutch_torque);
    v.set_real(vr::CLUTCH_ENGAGEMENT, plant.engagement);
    v.set_real(vr::DRIVE_TORQUE, ev.drive_torque);
}

impl Model for BikeFmu {
    const MODEL_IDENTIFIER: &'static str = "fes_bike";
    const GUID: &'static str = "{6f1c2a1e-5b7d-4c1a-9b1e-0fe5b1ce0b1e}";
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn new() -> Self {
        BikeFmu { plant: None }
    }

    fn initialize(&mut self, values: &mut Values, start_time: f64, _ctx: &mut Context) -> Result<(), String> {
        let params = read_params(values)?;
        let mut plant = Plant::new(params)?;
        plant.time = start_time;
        let u = read_inputs(values);
        u.validate()?;
        write_outputs(&plant, &u, values);
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, _ctx: &mut Context) -> Result<(), String> {
        let plant = self.plant.as_mut().ok_or_else(|| "fes_bike: doStep before initialisation".to_string())?;
        let u = read_inputs(values);
        plant.step(h, &u)?;
        write_outputs(plant, &u, values);
        Ok(())
    }
}

impl BikeFmu {
    /// The plant (after initialisation), for tests and diagnostics.
    pub fn plant(&self) -> Option<&Plant> {
        self.plant.as_ref()
    }
}
