//! The clutch between crank and flywheel: its three models, their parameters and state.
//!
//! The thesis's clutch is "a rigid constraint with on/off operating condition" between the
//! flywheel and the crank shaft (thesis ch. 2.4); Appendix A.3.2 describes the friction-plate
//! electromagnetic clutch such a constraint stands for (a coil whose field pulls the armature
//! against the rotor, torque by friction, a spring that separates them when the coil is
//! de-energised). The crank-side clutch torque `T_c` (crank -> flywheel positive) enters the
//! crank equation as `-T_c` and the flywheel's as `R T_c` (thesis eq. A.17-A.18 with h = 1;
//! see `dynamics`). Models (`clutch_model`):
//!
//! - 0 `rigid`: the thesis's on/off rigid constraint. On engagement with differing speeds the
//!   speeds equalise at once, conserving `I w + (I_f / R) w_f = (I + I_f / R^2) w'`; the
//!   kinetic energy lost, `0.5 I (I_f/R^2) / (I + I_f/R^2) (w - R w_f)^2`, is added to the
//!   clutch dissipation. Then locked until released. In drive mode the crank has unbounded
//!   inertia, so the flywheel jumps to `w / R` and the drive supplies the impulse.
//! - 1 `friction`: a friction-plate clutch (beyond the thesis) whose engagement follows the
//!   command with a first-order lag, `e' = (command - e) / tau_c` (`clutch_time_constant`,
//!   solved exactly), and whose transmitted torque is limited to the capacity
//!   `e * clutch_torque_capacity`.
//! - 2 `electromagnetic` (the default): a dry single-face electromagnetic clutch. The coil
//!   current `e` (0..1 of its rated value) follows the command with `clutch_time_constant`
//!   when energised and `clutch_release_time_constant` when de-energised; the armature pulls
//!   in when the current rises to `clutch_pull_in_current` and drops out when it falls to
//!   `clutch_drop_out_current` (hysteresis); while pulled in the clutch transmits up to
//!   `e * clutch_torque_capacity`, 0 otherwise, slipping until the speeds meet. The pull-in
//!   time is the dead time of the data sheets, the drop-out time their release time. The
//!   pull-in and drop-out instants are solved exactly, `t = tau ln((e0 - u) / (threshold - u))`
//!   with `u` the command (0 or 1), and the step is split there.
//!
//! The coil current, the armature and the capacity are in `coil.rs`. The friction and
//! electromagnetic clutches share the stick-slip (Karnopp) handling of `switching.rs`: while
//! locked, the constraint torque is checked at every Runge-Kutta stage; when it would exceed
//! the capacity the break-away instant is located (regula falsi, [`crate::events`]) and the
//! step continues slipping (two degrees of freedom, torque = capacity in the slip direction,
//! `T * slip` dissipated); a slip that reaches zero is located the same way and the clutch
//! locks again if the capacity holds.
//!
//! Defaults, from the data sheet of the Miki Pulley 102 micro electromagnetic clutches
//! (24 V DC, size 05, 2.4 N m: armature pull-in t_a = 12 ms, torque build-up t_p = 31 ms,
//! release t_d = 40 ms): tau_on = 0.02 s and pull-in at 0.5 give pull-in after
//! `0.02 ln 2` = 13.9 ms and 80 % torque at 32 ms; tau_off = 0.03 s and drop-out at 0.25
//! give release after `0.03 ln 4` = 41.6 ms. The capacity, 10 N m on the crank side, holds
//! the referred 5 kg flywheel against the crank accelerations of FES cycling (of the order
//! of the knee torques); clutches of that size are slower than the 2.4 N m one (the Miki
//! series' times grow with size), so these times are at the fast end. With them a command
//! shorter than 13.9 ms never engages the clutch, and every engagement lasts at least
//! `0.03 ln(0.5 / 0.25)` = 20.8 ms: no engagement is shorter than the clutch's response.
//!
//! [`Clutch::engagements`] counts physical engagements (rigid: locks; friction: `e` rising
//! through 0.5, checked after every internal step; electromagnetic: armature pull-ins),
//! [`Clutch::commands`] the command's off-to-on edges.

mod coil;
mod switching;

use crate::dynamics::Plant;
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

/// Clutch (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClutchParams {
    pub clutch_model: ClutchModel,
    /// Friction and electromagnetic clutch torque capacity at full engagement (rated coil
    /// current), crank side (N m), 10.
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

impl Default for ClutchParams {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().clutch
    }
}

impl ClutchParams {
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
            ClutchModel::Friction => self.clutch_time_constant * libm::log(2f64),
            ClutchModel::Electromagnetic => -self.clutch_time_constant * libm::log(1.0 - self.clutch_pull_in_current),
        }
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

/// The clutch's state (its parameters are [`crate::dynamics::PlantParams::clutch`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clutch {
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
    /// break-away instant is bracketed to [`crate::events::EVENT_TOLERANCE`] (1e-10 s), so an
    /// excess is at most what the torque gains in that time (`tests/clutch.rs` bounds it by
    /// 1e-9 of the capacity).
    pub max_capacity_excess: f64,
}

impl Clutch {
    /// Released, de-energised, nothing counted.
    pub fn released() -> Self {
        Clutch {
            coupling: Coupling::Open,
            engagement: 0.0,
            armature: false,
            command: false,
            engagements: 0,
            commands: 0,
            engaged_before: false,
            last_jump: None,
            max_capacity_excess: f64::NEG_INFINITY,
        }
    }

    /// Whether the clutch transmits torque as the `clutch_engaged` output reports it (with a
    /// flywheel present).
    pub fn engaged(&self, p: &ClutchParams) -> bool {
        match p.clutch_model {
            ClutchModel::Rigid => self.coupling == Coupling::Locked,
            ClutchModel::Friction => self.engagement >= 0.5,
            ClutchModel::Electromagnetic => self.armature,
        }
    }
}

impl Plant {
    /// Whether the clutch transmits torque as the `clutch_engaged` output reports it.
    pub fn engaged(&self) -> bool {
        self.p.flywheel.enabled && self.clutch.engaged(&self.p.clutch)
    }

    /// The torque the clutch can transmit now (N m; the rigid lock reports 0).
    pub fn capacity_now(&self) -> f64 {
        if !self.p.flywheel.enabled || self.p.clutch.clutch_model == ClutchModel::Rigid {
            0.0
        } else {
            self.capacity(self.clutch.engagement, 0.0)
        }
    }

    /// Capacity of the clutch at time `s` into an interval starting with engagement `e0`
    /// (see [`Clutch::capacity`]).
    #[inline]
    pub(crate) fn capacity(&self, e0: f64, s: f64) -> f64 {
        self.clutch.capacity(&self.p.clutch, e0, s)
    }

    /// Engagement at time `s` into an interval starting with `e0` (see
    /// [`Clutch::engagement_after`]).
    pub(crate) fn engagement_after(&self, e0: f64, s: f64) -> f64 {
        self.clutch.engagement_after(&self.p.clutch, e0, s)
    }
}
