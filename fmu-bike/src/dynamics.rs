//! Crank dynamics with flywheel, gear and clutch (SPEC section 4; thesis ch. 2.4, 5.2, A.3-A.4).
//!
//! One degree of freedom theta while the flywheel is coupled or absent, two while it is free
//! or slipping. With `I(theta)` the crank-referred inertia of legs + crank (see
//! `kinematics`):
//!
//! `I theta'' + 0.5 I'(theta) theta'^2 = Q_gravity + sum_j tau_j dphi_j/dtheta - T_bearing
//!  - T_load - T_clutch (+ T_drive)`,   `I_f w_f' = -T_flywheel_friction + R T_clutch`,
//!
//! with `tau_j` the flexion torques (passive elastic + viscous + muscle: knee extension acts
//! as negative flexion), `Q_gravity = -g d(sum m y)/dtheta`. Coupled (clutch locked):
//! `(I + I_f/R^2) theta'' + 0.5 I' theta'^2 = ... - T_flywheel_friction / R` (eq. 5.11).
//!
//! Fixed-step explicit Runge-Kutta (5th-order Dormand-Prince by default, classic RK4 on
//! request, see [`Order`]) with `n = ceil(h / max_internal_step)` equal sub-steps per
//! communication step, so any step length is handled exactly. Alongside the mechanics it
//! integrates the work terms (elastic, dissipated, clutch slip, muscle, load, drive work), so
//! `KE + PE + E_elastic + E_dissipated + E_clutch - W_muscle + W_load - W_drive` is constant
//! up to the integration error (about 1e-11 relative over 10 s at 1 ms) and the audit is
//! exact in that sense.
//!
//! Clutch:
//! - rigid: on engagement with differing speeds the speeds equalise at once, conserving
//!   `I w + (I_f / R) w_f = (I + I_f / R^2) w'`; the kinetic energy lost,
//!   `0.5 I (I_f/R^2) / (I + I_f/R^2) (w - R w_f)^2`, is added to the clutch dissipation.
//!   Then locked until released. In drive mode the crank has unbounded inertia, so the
//!   flywheel jumps to `w / R` and the drive supplies the impulse.
//! - friction: engagement `e' = (command - e) / tau_c` (solved exactly), capacity
//!   `e * clutch_torque_capacity`. Stick-slip (Karnopp) handling: while locked the constraint
//!   torque is checked at every Runge-Kutta stage; when it would exceed the capacity the break-away
//!   instant is located by bisection and the step continues slipping (two DOF, torque =
//!   capacity in the slip direction, `T * slip` dissipated); a slip that reaches zero is
//!   located the same way and the clutch locks again if the capacity holds.
//! - electromagnetic: the same friction mechanics with `e` the coil current (time constant
//!   `tau_on` energised, `tau_off` de-energised) and an armature that pulls in at
//!   `clutch_pull_in_current` and drops out at `clutch_drop_out_current`: capacity
//!   `e * clutch_torque_capacity` while pulled in, 0 otherwise. The pull-in and drop-out
//!   instants are solved exactly (`t = tau ln((e0 - u) / (threshold - u))`) and the step is
//!   split there.
//!
//! `engagements` counts physical engagements (rigid: locks; friction: `e` rising through 0.5,
//! checked after every internal step; electromagnetic: armature pull-ins), `commands` the
//! command's off-to-on edges.

use crate::drivetrain::{smooth_friction, BearingParams, ClutchModel, FlywheelParams};
use crate::kinematics::{Geometry, LegKinematics, Pose};
use crate::passive::PassiveParams;
use serde::{Deserialize, Serialize};

/// Everything the plant needs, copied at initialisation. `Default` = the start values
/// declared in [`crate::fmu`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub geometry: Geometry,
    pub passive: PassiveParams,
    pub bearing: BearingParams,
    pub flywheel: FlywheelParams,
    /// Gravitational acceleration (m/s^2), 9.81; 0 for the inertia measurement (eq. 5.3).
    pub gravity: f64,
    /// Crank driven at `drive_cadence` (kinematic), as the thesis's motor (ch. 3.2).
    pub drive_mode: bool,
    /// rad/s, 35 rpm.
    pub drive_cadence: f64,
    pub initial_crank_angle: f64,
    pub initial_crank_speed: f64,
    pub initial_flywheel_speed: f64,
    /// Upper bound of the internal step (s), 0.001.
    pub max_internal_step: f64,
    /// Internal Runge-Kutta method, default 5th order (see [`Order`]).
    pub integrator_order: Order,
}

impl PlantParams {
    /// The rules across parameters: the clutch currents and the reachable geometry (each
    /// parameter's own range is declared in [`crate::fmu`] and checked by the FMI glue).
    pub fn validate(&self) -> Result<(), String> {
        self.flywheel.validate()?;
        self.geometry.validate()
    }
}

/// Inputs held constant over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub right_knee_extension_torque: f64,
    pub right_hip_flexion_torque: f64,
    pub left_knee_extension_torque: f64,
    pub left_hip_flexion_torque: f64,
    pub load_torque: f64,
    pub clutch_command: bool,
}

impl Inputs {
    /// Reject non-finite or absurd inputs; the message names the input.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("right_knee_extension_torque", self.right_knee_extension_torque),
            ("right_hip_flexion_torque", self.right_hip_flexion_torque),
            ("left_knee_extension_torque", self.left_knee_extension_torque),
            ("left_hip_flexion_torque", self.left_hip_flexion_torque),
            ("load_torque", self.load_torque),
        ] {
            if !(v.is_finite() && v.abs() <= 1e4) {
                return Err(format!("input {name} = {} N.m is invalid: must be finite, |value| <= 10000 N.m", fmi2_export::Num(v)));
            }
        }
        Ok(())
    }
}

// state vector layout
pub const TH: usize = 0;
pub const W: usize = 1;
pub const THF: usize = 2;
pub const WF: usize = 3;
pub const E_EL: usize = 4;
pub const E_DISS: usize = 5;
pub const E_CL: usize = 6;
pub const W_MUS: usize = 7;
pub const W_LOAD: usize = 8;
pub const W_DRV: usize = 9;
pub const N: usize = 10;
type X = [f64; N];

/// How the clutch couples crank and flywheel during an interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Coupling {
    /// No torque (released, or no flywheel).
    Open,
    /// Rigidly coupled, `w = R w_f`.
    Locked,
    /// Slipping with `sign(w - R w_f) = sigma` (+1 or -1), torque = capacity.
    Slipping(i8),
}

/// A momentum-conserving lock: the figures a test or an auditor wants.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LockJump {
    pub crank_inertia: f64,
    pub referred_flywheel_inertia: f64,
    pub crank_speed_before: f64,
    pub flywheel_speed_before: f64,
    pub crank_speed_after: f64,
    pub flywheel_speed_after: f64,
    /// `I w + (I_f/R) w_f` before and after.
    pub momentum_before: f64,
    pub momentum_after: f64,
    pub energy_lost: f64,
}

/// Everything evaluated at one state (derivatives and the quantities the outputs need).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eval {
    pub pose: Pose,
    pub dx: X,
    pub crank_acceleration: f64,
    pub flywheel_acceleration: f64,
    /// Clutch torque on the crank side (crank -> flywheel positive).
    pub clutch_torque: f64,
    pub drive_torque: f64,
    pub muscle_power: f64,
    /// Joint speeds (right knee, right hip, left knee, left hip).
    pub joint_speeds: [f64; 4],
}

/// The crank-flywheel plant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub p: PlantParams,
    pub kin: LegKinematics,
    pub x: X,
    pub coupling: Coupling,
    /// Friction clutch engagement / electromagnetic coil current 0..1 (rigid: 0 or 1).
    pub engagement: f64,
    /// Electromagnetic clutch: armature pulled in (the friction and rigid models: unused).
    pub armature: bool,
    pub command: bool,
    /// Physical engagements since the start (see the module docs).
    pub engagements: u32,
    /// Command off-to-on edges since the start.
    pub commands: u32,
    /// Whether the clutch counted as engaged after the last internal step (for counting the
    /// friction model's engagements).
    engaged_before: bool,
    pub last_jump: Option<LockJump>,
    /// Largest excess of the locked friction clutch's constraint torque over its capacity
    /// seen at any accepted Runge-Kutta stage (N m; <= 0 means the capacity always held). The
    /// break-away point is bracketed to 2^-40 of a step, so this stays at round-off level.
    pub max_capacity_excess: f64,
    /// Total mechanical energy + work terms at the start (for the audit output).
    pub energy0: f64,
    pub time: f64,
    i_f: f64,
    i_fr: f64,
}

/// Capacity below which the friction clutch counts as open (N m).
const CAP_EPS: f64 = 1e-9;
/// Most iterations of the event search (break-away, slip reaching zero).
const EVENT_ITERATIONS: usize = 60;
/// Event times are located to within this (s): far below the 1 ms internal steps.
const EVENT_TOLERANCE: f64 = 1e-10;

/// The first time in `(0, h]` where `g` turns positive, given `g(0) <= 0 < g(h) = g_h`:
/// a bracket `[lo, hi]` with `g(lo) <= 0 < g(hi)` shrunk by the Illinois variant of regula
/// falsi (superlinear on the smooth event functions here; a bisection step whenever an
/// interpolation stalls) until it is shorter than [`EVENT_TOLERANCE`]. Returns the bracket:
/// `lo` with the payload `g` returned there (`None` for 0), and `hi`, the first length found
/// to fail, with its payload (`p_h` for `h`).
fn first_positive<P>(h: f64, g0: f64, g_h: f64, p_h: P, mut g: impl FnMut(f64) -> (f64, P)) -> (f64, Option<P>, f64, P) {
    let (mut lo, mut hi) = (0.0, h);
    let (mut g_lo, mut g_hi) = (g0.min(0.0), g_h);
    let mut p_hi = p_h;
    let mut p_lo = None;
    let mut side = 0i8;
    for _ in 0..EVENT_ITERATIONS {
        if hi - lo <= EVENT_TOLERANCE {
            break;
        }
        let mut mid = if g_hi > g_lo { lo + (hi - lo) * (-g_lo) / (g_hi - g_lo) } else { 0.5 * (lo + hi) };
        // keep the trial strictly inside, and bisect if it hugs an end
        let margin = 0.01 * (hi - lo);
        if !(mid > lo + margin && mid < hi - margin) {
            mid = 0.5 * (lo + hi);
        }
        let (gm, pm) = g(mid);
        if gm <= 0.0 {
            lo = mid;
            g_lo = gm;
            p_lo = Some(pm);
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = mid;
            g_hi = gm;
            p_hi = pm;
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        }
    }
    (lo, p_lo, hi, p_hi)
}

fmi2_export::modes! {
    /// Internal integrator (FMU parameter `integrator_order`).
    ///
    /// A 4th-order method changes by asymptotically exactly 1/16 when the step is halved, so
    /// "less than 1/16" (the convergence check) holds for RK4 only by the sign of its
    /// 5th-order error term (measured here: 0.0624 with damping, 0.0636-0.0651 without).
    /// The 5th-order default meets it with margin (about 1/32) for 1.5 times the work.
    #[derive(Serialize, Deserialize)]
    pub enum Order {
        /// classic 4th-order Runge-Kutta, 4 stages
        Rk4 = 4 => "rk4",
        /// Dormand-Prince 5th order at a fixed step, 6 stages
        Dp5 = 5 => "dp5",
    }
}

/// An explicit Runge-Kutta tableau with up to 6 stages.
struct Tableau {
    stages: usize,
    c: [f64; 6],
    a: [[f64; 6]; 6],
    b: [f64; 6],
}

const RK4: Tableau = Tableau {
    stages: 4,
    c: [0.0, 0.5, 0.5, 1.0, 0.0, 0.0],
    a: [
        [0.0; 6],
        [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0; 6],
        [0.0; 6],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0, 0.0, 0.0],
};

/// Dormand & Prince (1980) RK5(4)7M, 5th-order weights (the 7th, FSAL stage has weight 0).
const DP5: Tableau = Tableau {
    stages: 6,
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0],
    a: [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    ],
    b: [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
};

impl Plant {
    pub fn new(p: PlantParams) -> Result<Self, String> {
        p.validate()?;
        let kin = LegKinematics::new(&p.geometry);
        let mut x = [0.0; N];
        x[TH] = p.initial_crank_angle;
        x[W] = if p.drive_mode { p.drive_cadence } else { p.initial_crank_speed };
        x[WF] = if p.flywheel.enabled { p.initial_flywheel_speed } else { 0.0 };
        let i_f = if p.flywheel.enabled { p.flywheel.inertia() } else { 0.0 };
        let i_fr = if p.flywheel.enabled { p.flywheel.referred_inertia() } else { 0.0 };
        let mut plant = Plant {
            p,
            kin,
            x,
            coupling: Coupling::Open,
            engagement: 0.0,
            armature: false,
            command: false,
            engagements: 0,
            commands: 0,
            engaged_before: false,
            last_jump: None,
            max_capacity_excess: f64::NEG_INFINITY,
            energy0: 0.0,
            time: 0.0,
            i_f,
            i_fr,
        };
        plant.energy0 = plant.energy_total();
        Ok(plant)
    }

    pub fn flywheel_inertia(&self) -> f64 {
        self.i_f
    }

    /// Kinetic energy of legs, crank and flywheel (J).
    pub fn kinetic_energy(&self) -> f64 {
        let pose = self.kin.pose(self.x[TH]);
        0.5 * pose.inertia * self.x[W] * self.x[W] + self.flywheel_energy()
    }
    pub fn flywheel_energy(&self) -> f64 {
        0.5 * self.i_f * self.x[WF] * self.x[WF]
    }
    /// Gravitational potential of the legs, zero at hip height (J).
    pub fn potential_energy(&self) -> f64 {
        self.p.gravity * self.kin.pose(self.x[TH]).mass_height.v
    }
    /// KE + PE + E_elastic + E_dissipated + E_clutch - W_muscle + W_load - W_drive.
    pub fn energy_total(&self) -> f64 {
        self.kinetic_energy() + self.potential_energy() + self.x[E_EL] + self.x[E_DISS] + self.x[E_CL]
            - self.x[W_MUS]
            + self.x[W_LOAD]
            - self.x[W_DRV]
    }
    /// Change of [`Plant::energy_total`] since the start (0 up to the integration error).
    pub fn energy_balance_error(&self) -> f64 {
        self.energy_total() - self.energy0
    }

    /// Capacity of the clutch at time `s` into an interval starting with engagement `e0`
    /// (with the armature as it is: the caller splits intervals where it switches).
    #[inline]
    fn capacity(&self, e0: f64, s: f64) -> f64 {
        let fw = &self.p.flywheel;
        if fw.clutch_model == ClutchModel::Electromagnetic && !self.armature {
            return 0.0;
        }
        self.engagement_after(e0, s) * fw.clutch_torque_capacity
    }

    /// The torque the clutch can transmit now (N m; the rigid lock reports 0).
    pub fn capacity_now(&self) -> f64 {
        if !self.p.flywheel.enabled || self.p.flywheel.clutch_model == ClutchModel::Rigid {
            0.0
        } else {
            self.capacity(self.engagement, 0.0)
        }
    }

    /// Whether the clutch transmits torque as the `clutch_engaged` output reports it.
    pub fn engaged(&self) -> bool {
        self.p.flywheel.enabled
            && match self.p.flywheel.clutch_model {
                ClutchModel::Rigid => self.coupling == Coupling::Locked,
                ClutchModel::Friction => self.engagement >= 0.5,
                ClutchModel::Electromagnetic => self.armature,
            }
    }

    /// Electromagnetic clutch: time from now (coil current `e0`) until the armature pulls in
    /// or drops out under the current command, if it does.
    fn armature_switch_in(&self, e0: f64) -> Option<f64> {
        let fw = &self.p.flywheel;
        if fw.clutch_model != ClutchModel::Electromagnetic {
            return None;
        }
        let u = if self.command { 1.0 } else { 0.0 };
        // Pulled in, the armature drops out only as the current decays (command off); open, it
        // pulls in only as the current rises (command on).
        if self.armature == self.command {
            return None;
        }
        let thr = if self.armature { fw.clutch_drop_out_current } else { fw.clutch_pull_in_current };
        let past = if self.armature { e0 <= thr } else { e0 >= thr };
        Some(if past { 0.0 } else { fw.coil_time_constant(self.command) * ((e0 - u) / (thr - u)).ln() })
    }

    /// Derivatives and auxiliary quantities at state `x` with the given coupling and clutch
    /// capacity.
    pub fn eval(&self, x: &X, coupling: Coupling, cap: f64, u: &Inputs) -> Eval {
        let p = &self.p;
        let pose = self.kin.pose(x[TH]);
        let w = x[W];
        let wf = x[WF];
        let (r, l) = (&pose.right, &pose.left);
        let jac = [r.knee.d, r.hip.d, l.knee.d, l.hip.d];
        let sp = [jac[0] * w, jac[1] * w, jac[2] * w, jac[3] * w];
        let (ekr, ehr) = p.passive.elastic(r.knee.v, r.hip.v);
        let (ekl, ehl) = p.passive.elastic(l.knee.v, l.hip.v);
        let el = [ekr, ehr, ekl, ehl];
        let (ck, ch) = p.passive.damping();
        let damp = [ck, ch, ck, ch];
        let mus = [
            -u.right_knee_extension_torque,
            u.right_hip_flexion_torque,
            -u.left_knee_extension_torque,
            u.left_hip_flexion_torque,
        ];
        let mut q_joint = 0.0;
        let mut p_el = 0.0;
        let mut p_damp = 0.0;
        let mut p_mus = 0.0;
        for j in 0..4 {
            q_joint += (el[j] - damp[j] * sp[j] + mus[j]) * jac[j];
            p_el += el[j] * sp[j];
            p_damp += damp[j] * sp[j] * sp[j];
            p_mus += mus[j] * sp[j];
        }
        let q_g = -p.gravity * pose.mass_height.d;
        let ws = p.bearing.smoothing_speed;
        let t_b = smooth_friction(p.bearing.torque(), w, ws);
        let fw_on = p.flywheel.enabled;
        let t_ff = if fw_on { smooth_friction(p.flywheel.friction_torque, wf, ws) } else { 0.0 };
        let rr = p.flywheel.gear_ratio;
        // crank generalized force without clutch and inertia terms
        let q = q_joint + q_g - t_b - u.load_torque - 0.5 * pose.inertia_d * w * w;
        let (acc, accf, t_c, t_drive);
        match coupling {
            Coupling::Locked if fw_on => {
                let itot = pose.inertia + self.i_fr;
                let a = if p.drive_mode { 0.0 } else { (q - t_ff / rr) / itot };
                acc = a;
                accf = a / rr;
                t_c = self.i_fr * a + t_ff / rr;
                t_drive = if p.drive_mode { itot * a - (q - t_ff / rr) } else { 0.0 };
            }
            Coupling::Slipping(sigma) if fw_on => {
                t_c = sigma as f64 * cap;
                let a = if p.drive_mode { 0.0 } else { (q - t_c) / pose.inertia };
                acc = a;
                accf = (rr * t_c - t_ff) / self.i_f;
                t_drive = if p.drive_mode { t_c - q } else { 0.0 };
            }
            _ => {
                t_c = 0.0;
                let a = if p.drive_mode { 0.0 } else { q / pose.inertia };
                acc = a;
                accf = if fw_on { -t_ff / self.i_f } else { 0.0 };
                t_drive = if p.drive_mode { -q } else { 0.0 };
            }
        }
        let slip = w - rr * wf;
        let mut dx = [0.0; N];
        dx[TH] = w;
        dx[W] = acc;
        dx[THF] = wf;
        dx[WF] = accf;
        dx[E_EL] = -p_el;
        dx[E_DISS] = p_damp + t_b * w + t_ff * wf;
        dx[E_CL] = if matches!(coupling, Coupling::Slipping(_)) { t_c * slip } else { 0.0 };
        dx[W_MUS] = p_mus;
        dx[W_LOAD] = u.load_torque * w;
        dx[W_DRV] = t_drive * w;
        Eval {
            pose,
            dx,
            crank_acceleration: acc,
            flywheel_acceleration: accf,
            clutch_torque: t_c,
            drive_torque: t_drive,
            muscle_power: p_mus,
            joint_speeds: sp,
        }
    }

    /// Evaluate at the current state with the current coupling.
    pub fn eval_now(&self, u: &Inputs) -> Eval {
        let cap = self.capacity(self.engagement, 0.0);
        self.eval(&self.x, self.coupling, cap, u)
    }

    /// One explicit Runge-Kutta step of length `h` from `x` (tableau by `integrator_order`)
    /// with engagement `e0` at its start. Returns the new state and, when `check` is set (a
    /// locked friction clutch), the largest excess of the constraint torque over the capacity
    /// at any stage and at the end point (negative when it holds everywhere).
    fn rk_step(&self, x: &X, h: f64, coupling: Coupling, e0: f64, u: &Inputs, check: bool) -> (X, f64) {
        let tab = match self.p.integrator_order {
            Order::Rk4 => &RK4,
            Order::Dp5 => &DP5,
        };
        let friction = self.p.flywheel.clutch_model != ClutchModel::Rigid;
        let mut excess = f64::NEG_INFINITY;
        let mut k = [[0.0; N]; 6];
        let mut xt = [0.0; N];
        for st in 0..tab.stages {
            xt.copy_from_slice(x);
            for j in 0..st {
                let a = tab.a[st][j];
                if a != 0.0 {
                    for i in 0..N {
                        xt[i] += h * a * k[j][i];
                    }
                }
            }
            let cap = if friction { self.capacity(e0, tab.c[st] * h) } else { 0.0 };
            let ev = self.eval(&xt, coupling, cap, u);
            if check {
                excess = excess.max(ev.clutch_torque.abs() - cap);
            }
            k[st] = ev.dx;
        }
        let mut out = *x;
        for st in 0..tab.stages {
            let b = tab.b[st];
            if b != 0.0 {
                for i in 0..N {
                    out[i] += h * b * k[st][i];
                }
            }
        }
        if check {
            // the end point too (it is the next step's first stage)
            let cap = if friction { self.capacity(e0, h) } else { 0.0 };
            let ev = self.eval(&out, coupling, cap, u);
            excess = excess.max(ev.clutch_torque.abs() - cap);
        }
        (out, excess)
    }

    fn engagement_after(&self, e0: f64, s: f64) -> f64 {
        let cmd = if self.command { 1.0 } else { 0.0 };
        cmd + (e0 - cmd) * (-s / self.p.flywheel.coil_time_constant(self.command)).exp()
    }

    /// Lock crank and flywheel conserving `I w + (I_f/R) w_f` (drive mode: the crank keeps its
    /// prescribed speed and the drive supplies the impulse). Records the loss.
    pub fn lock(&mut self) -> LockJump {
        let rr = self.p.flywheel.gear_ratio;
        let ic = self.kin.pose(self.x[TH]).inertia;
        let (w, wf) = (self.x[W], self.x[WF]);
        let slip = w - rr * wf;
        let (w2, loss) = if self.p.drive_mode {
            let loss = 0.5 * self.i_fr * slip * slip;
            // drive work = impulse * speed = change of flywheel KE + loss
            self.x[W_DRV] += w * self.i_fr * slip;
            (w, loss)
        } else {
            let w2 = (ic * w + self.i_f / rr * wf) / (ic + self.i_fr);
            (w2, 0.5 * ic * self.i_fr / (ic + self.i_fr) * slip * slip)
        };
        let jump = LockJump {
            crank_inertia: ic,
            referred_flywheel_inertia: self.i_fr,
            crank_speed_before: w,
            flywheel_speed_before: wf,
            crank_speed_after: w2,
            flywheel_speed_after: w2 / rr,
            momentum_before: ic * w + self.i_f / rr * wf,
            momentum_after: ic * w2 + self.i_f / rr * (w2 / rr),
            energy_lost: loss,
        };
        self.x[W] = w2;
        self.x[WF] = w2 / rr;
        self.x[E_CL] += loss;
        self.coupling = Coupling::Locked;
        self.last_jump = Some(jump);
        jump
    }

    /// Constraint torque the locked clutch would carry now, with capacity `cap`.
    fn locked_torque(&self, u: &Inputs) -> f64 {
        self.eval(&self.x, Coupling::Locked, 0.0, u).clutch_torque
    }

    /// Apply a new clutch command at the start of a communication step.
    pub fn set_clutch_command(&mut self, cmd: bool) {
        if !self.p.flywheel.enabled {
            return;
        }
        if cmd && !self.command {
            self.commands += 1;
        }
        self.command = cmd;
        if self.p.flywheel.clutch_model == ClutchModel::Rigid {
            if cmd && self.coupling != Coupling::Locked {
                self.engagement = 1.0;
                self.engagements += 1;
                self.lock();
            } else if !cmd {
                self.engagement = 0.0;
                self.coupling = Coupling::Open;
            }
        }
    }

    /// Advance by `h` (> 0) with inputs `u` held. Errors if the state stops being finite.
    pub fn step(&mut self, h: f64, u: &Inputs) -> Result<(), String> {
        u.validate()?;
        self.set_clutch_command(u.clutch_command);
        let n = fmi2_export::check::internal_steps(h, self.p.max_internal_step, "integrator steps")?;
        let hi = h / n as f64;
        for _ in 0..n {
            self.internal_step(hi, u);
            if !self.x.iter().all(|v| v.is_finite()) {
                return Err(format!(
                    "fes_bike state became non-finite at t = {} s (crank speed {}, flywheel speed {})",
                    self.time, self.x[W], self.x[WF]
                ));
            }
        }
        Ok(())
    }

    fn internal_step(&mut self, h: f64, u: &Inputs) {
        let friction = self.p.flywheel.enabled && self.p.flywheel.clutch_model != ClutchModel::Rigid;
        if !friction {
            let (x, _) = self.rk_step(&self.x, h, self.coupling, self.engagement, u, false);
            self.x = x;
            self.time += h;
            return;
        }
        let mut left = h;
        // a few mode changes per internal step at most
        for _ in 0..8 {
            if left <= 0.0 {
                break;
            }
            let e0 = self.engagement;
            // An armature switch inside the interval ends it there.
            let switch = self.armature_switch_in(e0).filter(|&t| t < left);
            let span = switch.unwrap_or(left);
            let cap_end = self.capacity(e0, span);
            if self.capacity(e0, 0.0) < CAP_EPS && cap_end < CAP_EPS {
                self.coupling = Coupling::Open;
            } else if self.coupling == Coupling::Open {
                let slip = self.x[W] - self.p.flywheel.gear_ratio * self.x[WF];
                self.coupling = if slip > 0.0 {
                    Coupling::Slipping(1)
                } else if slip < 0.0 {
                    Coupling::Slipping(-1)
                } else {
                    Coupling::Locked
                };
            }
            let used = match self.coupling {
                Coupling::Open => {
                    if span > 0.0 {
                        let (x, _) = self.rk_step(&self.x, span, Coupling::Open, e0, u, false);
                        self.x = x;
                    }
                    span
                }
                Coupling::Locked => self.advance_locked(span, e0, u),
                Coupling::Slipping(s) => self.advance_slipping(span, e0, s, u),
            };
            self.engagement = self.engagement_after(e0, used);
            self.time += used;
            left -= used;
            if switch.is_some_and(|t| used >= t) {
                // The armature pulls in (a physical engagement) or drops out (torque gone).
                self.armature = !self.armature;
                if self.armature {
                    self.engagements += 1;
                    self.engagement = if self.command { self.p.flywheel.clutch_pull_in_current } else { self.engagement };
                } else {
                    self.engagement = self.p.flywheel.clutch_drop_out_current;
                    self.coupling = Coupling::Open;
                }
            }
        }
        if left > 0.0 {
            // pathological chattering: finish the interval in the current mode
            let (x, _) = self.rk_step(&self.x, left, self.coupling, self.engagement, u, false);
            self.x = x;
            self.engagement = self.engagement_after(self.engagement, left);
            self.time += left;
        }
        if self.p.flywheel.clutch_model == ClutchModel::Friction {
            let engaged = self.engaged();
            if engaged && !self.engaged_before {
                self.engagements += 1;
            }
            self.engaged_before = engaged;
        }
    }

    /// Locked friction clutch: advance up to `h`; on break-away advance to it and switch to
    /// slipping. Returns the time used.
    fn advance_locked(&mut self, h: f64, e0: f64, u: &Inputs) -> f64 {
        let (x, ex) = self.rk_step(&self.x, h, Coupling::Locked, e0, u, true);
        if ex <= 0.0 {
            self.x = x;
            self.max_capacity_excess = self.max_capacity_excess.max(ex);
            return h;
        }
        // break-away inside the step: locate it on the sub-step length; advance to the
        // first failing length so the slip starts in the right direction
        let cap0 = self.capacity(e0, 0.0);
        let t0 = self.locked_torque(u);
        let (hi, x_hi) = if t0.abs() <= cap0 {
            let (_, _, t, (xm, exm)) = first_positive(h, t0.abs() - cap0, ex, (x, ex), |s| {
                let (xm, exm) = self.rk_step(&self.x, s, Coupling::Locked, e0, u, true);
                (exm, (xm, exm))
            });
            self.max_capacity_excess = self.max_capacity_excess.max(exm);
            (t, xm)
        } else {
            (0.0, self.x)
        };
        self.x = x_hi;
        self.x[WF] = self.x[W] / self.p.flywheel.gear_ratio;
        let tq = self.locked_torque(u);
        self.coupling = Coupling::Slipping(if tq >= 0.0 { 1 } else { -1 });
        hi
    }

    /// Slipping friction clutch: advance up to `h`; if the slip reaches zero, advance to that
    /// instant and lock (or reverse). Returns the time used.
    fn advance_slipping(&mut self, h: f64, e0: f64, sigma: i8, u: &Inputs) -> f64 {
        let rr = self.p.flywheel.gear_ratio;
        let sg = sigma as f64;
        let c = Coupling::Slipping(sigma);
        let (x, _) = self.rk_step(&self.x, h, c, e0, u, false);
        if sg * (x[W] - rr * x[WF]) > 0.0 {
            self.x = x;
            return h;
        }
        // g = -(slip in the slipping direction): <= 0 while slipping, > 0 once past zero
        let g_of = |x: &X| -sg * (x[W] - rr * x[WF]);
        let (g0, g_h) = (g_of(&self.x), g_of(&x));
        let start = self.x;
        // lo: the last length found still slipping the original way (within the tolerance)
        let (lo, x_lo, _, _) = first_positive(h, g0, g_h, x, |s| {
            let (xm, _) = self.rk_step(&start, s, c, e0, u, false);
            (g_of(&xm), xm)
        });
        let x_lo = x_lo.unwrap_or(start);
        self.x = x_lo;
        // slip is now ~0 on the original side: lock (tiny loss recorded), then check capacity
        let cap = self.capacity(e0, lo);
        self.lock();
        let tq = self.locked_torque(u);
        if tq.abs() > cap {
            self.coupling = Coupling::Slipping(if tq >= 0.0 { 1 } else { -1 });
        }
        // never return 0 so the caller's loop always progresses
        lo.max(f64::MIN_POSITIVE)
    }
}
