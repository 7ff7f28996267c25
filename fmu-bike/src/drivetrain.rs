//! Bearing friction, flywheel, gear and clutch parameters (thesis chapters 2.4, 5.2, 5.4,
//! Appendix A.3-A.4).
//!
//! - Crank bearing: the thesis's vN4D ball-bearing friction, rotational coefficient 0.0015 at
//!   an effective radius 0.01 m (ch. 2.4): `T = mu * r_b * F_n`. vN4D used the bearing
//!   reaction force as F_n; this model uses a constant `bearing_load` (default 200 N: the
//!   weight of both shank-feet and half the thighs resting on the pedals, about 150 N, plus
//!   the crank assembly), giving 0.003 N m. Regularised as `T tanh(w / w_s)` so the integrator
//!   stays smooth (`friction_smoothing_speed` w_s, default 0.01 rad/s = 0.1 rpm).
//! - Flywheel: solid disc, `I_f = m r^2 / 2` (eq. 5.5); chapters 5-6 use 5 kg, 0.2 m.
//!   Bearing friction `flywheel_friction_torque` default 0.005 N m (not in the thesis, whose
//!   flywheel was frictionless; a ball-bearing disc of this size spins down from 60 rpm in
//!   about two minutes with it), same regularisation.
//! - Gear ratio R = crank speed / flywheel speed (eq. A.16 with the crank as input gear);
//!   ideal gear (efficiency h = 1, as the thesis assumes), referred inertia `I_f / R^2`
//!   (eq. 5.11 / A.25). The flywheel torque is `R` times the crank-side clutch torque
//!   (eq. A.17-A.18).
//! - Clutch (`clutch_model`):
//!   - 0 `rigid`: the thesis's on/off rigid constraint (speeds equalised within the step);
//!   - 1 `friction`: a friction-plate clutch (Appendix A.3.2; beyond the thesis) whose
//!     engagement follows the command with a first-order lag `clutch_time_constant` and whose
//!     transmitted torque is limited to `engagement * clutch_torque_capacity`;
//!   - 2 `electromagnetic` (the default): a dry single-face electromagnetic clutch. The coil
//!     current `i` (0..1 of its rated value) follows the command with `clutch_time_constant`
//!     when energised and `clutch_release_time_constant` when de-energised; the armature
//!     pulls in when `i` rises to `clutch_pull_in_current` and drops out when it falls to
//!     `clutch_drop_out_current` (hysteresis); while pulled in the clutch transmits up to
//!     `i * clutch_torque_capacity`, slipping until the speeds meet. The pull-in time is the
//!     dead time of the data sheets, the drop-out time their release time.
//!
//!   Defaults, from the data sheet of the Miki Pulley 102 micro electromagnetic clutches
//!   (24 V DC, size 05, 2.4 N m: armature pull-in t_a = 12 ms, torque build-up t_p = 31 ms,
//!   release t_d = 40 ms): tau_on = 0.02 s and pull-in at 0.5 give pull-in after
//!   `0.02 ln 2` = 13.9 ms and 80 % torque at 32 ms; tau_off = 0.03 s and drop-out at 0.25
//!   give release after `0.03 ln 4` = 41.6 ms. The capacity, 10 N m on the crank side, holds
//!   the referred 5 kg flywheel against the crank accelerations of FES cycling (of the order
//!   of the knee torques); clutches of that size are slower than the 2.4 N m one (the Miki
//!   series' times grow with size), so these times are at the fast end. With them a command
//!   shorter than 13.9 ms never engages the clutch, and every engagement lasts at least
//!   `0.03 ln(0.5 / 0.25)` = 20.8 ms: no engagement is shorter than the clutch's response.

use serde::{Deserialize, Serialize};

fmi2_export::modes! {
    /// Clutch model (FMU parameter `clutch_model`; module docs).
    #[derive(Serialize, Deserialize)]
    pub enum ClutchModel {
        /// the thesis's momentum-conserving lock
        Rigid = 0 => "rigid",
        /// first-order lag, torque capacity, slip
        Friction = 1 => "friction",
        /// coil lag, armature pull-in and drop-out, capacity following the current, slip; Miki Pulley 102 data sheet
        Electromagnetic = 2 => "electromagnetic",
    }
}

/// Regularised Coulomb friction torque `t0 * tanh(w / ws)`.
#[inline]
pub fn smooth_friction(t0: f64, w: f64, ws: f64) -> f64 {
    if t0 == 0.0 {
        0.0
    } else {
        t0 * (w / ws).tanh()
    }
}

/// Crank bearing friction (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BearingParams {
    /// Rotational friction coefficient (-), 0.0015 (ch. 2.4).
    pub coefficient: f64,
    /// Effective radius (m), 0.01 (ch. 2.4).
    pub radius: f64,
    /// Normal load on the bearing (N), 200 (see module docs).
    pub load: f64,
    /// Regularisation speed w_s of all Coulomb friction (rad/s), 0.01.
    pub smoothing_speed: f64,
}

impl Default for BearingParams {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().bearing
    }
}

impl BearingParams {
    pub fn torque(&self) -> f64 {
        self.coefficient * self.radius * self.load
    }
}

/// Flywheel, gear and clutch (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlywheelParams {
    /// false: no flywheel, the clutch command is ignored.
    pub enabled: bool,
    /// Disc mass (kg), 5 (ch. 5-6; GA parameter K10).
    pub mass: f64,
    /// Disc radius (m), 0.2.
    pub radius: f64,
    /// R = crank speed / flywheel speed, 0.83 (best of ch. 5.6).
    pub gear_ratio: f64,
    /// Flywheel bearing friction (N m), 0.005.
    pub friction_torque: f64,
    pub clutch_model: ClutchModel,
    /// Friction clutch torque capacity on the crank side (N m), 10.
    pub clutch_torque_capacity: f64,
    /// Friction clutch engagement / electromagnetic coil energising time constant (s), 0.02.
    pub clutch_time_constant: f64,
    /// Electromagnetic clutch coil de-energising time constant (s), 0.03.
    pub clutch_release_time_constant: f64,
    /// Electromagnetic clutch: coil current (fraction of rated) at which the armature pulls
    /// in, 0.5.
    pub clutch_pull_in_current: f64,
    /// Electromagnetic clutch: coil current at which the armature drops out, 0.25.
    pub clutch_drop_out_current: f64,
}

impl Default for FlywheelParams {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().flywheel
    }
}

impl FlywheelParams {
    /// The coil time constant with the command on or off (the friction model's lag is
    /// symmetric).
    pub fn coil_time_constant(&self, on: bool) -> f64 {
        if on || self.clutch_model != ClutchModel::Electromagnetic {
            self.clutch_time_constant
        } else {
            self.clutch_release_time_constant
        }
    }

    /// Pull-in time from a de-energised coil: the clutch's response time (s).
    pub fn clutch_response_time(&self) -> f64 {
        match self.clutch_model {
            ClutchModel::Rigid => 0.0,
            ClutchModel::Friction => self.clutch_time_constant * 2f64.ln(),
            ClutchModel::Electromagnetic => -self.clutch_time_constant * (1.0 - self.clutch_pull_in_current).ln(),
        }
    }

    /// Solid-disc inertia `m r^2 / 2` (eq. 5.5).
    pub fn inertia(&self) -> f64 {
        0.5 * self.mass * self.radius * self.radius
    }
    /// Inertia referred to the crank, `I_f / R^2` (eq. 5.11 with h = 1).
    pub fn referred_inertia(&self) -> f64 {
        self.inertia() / (self.gear_ratio * self.gear_ratio)
    }
    /// The armature drops out at or below the current it pulls in at (each parameter's own
    /// range is declared in [`crate::fmu`] and checked by the FMI glue).
    pub fn validate(&self) -> Result<(), String> {
        let (up, down) = (self.clutch_pull_in_current, self.clutch_drop_out_current);
        if !(down <= up) {
            return Err(format!(
                "clutch_pull_in_current = {up} and clutch_drop_out_current = {down} are invalid: need drop-out <= pull-in"
            ));
        }
        Ok(())
    }
}
