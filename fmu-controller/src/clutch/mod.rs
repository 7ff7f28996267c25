//! Flywheel clutch engagement logic (thesis sections 3.5.1.1, 4.5.2, 5.4.1, 5.6, 6.2.2.2;
//! Tables 3.2 and 4.5; Figures 3.28-3.32, 3.38, 4.18-4.19, 5.28).
//!
//! A clutch logic ([`ClutchLogic`]) returns at every controller tick a decision value in
//! [0, 1] from what it sees ([`ClutchInputs`]); the controller ([`crate::controller`]) keeps
//! what every logic shares: the comparison with `clutch_threshold`, the activation time, the
//! minimum dwell and the hysteresis shift. The flywheel speed is multiplied by FAVSF (K5,
//! chapter 5) before any comparison. One file per logic: [`off`], [`boolean_crank`],
//! [`fuzzy_crank`], [`fuzzy_knee`], [`always`] (a fixed flywheel); [`sets`] holds the
//! membership sets of the Sugeno logics; [`SelectedLogic`] maps each item of the
//! `clutch_logic` parameter ([`ClutchLogicKind`]) to its logic.
//!
//! Adding a logic `l`: the file `l.rs` with its state and `impl ClutchLogic`; here its item of
//! [`ClutchLogicKind`], `pub mod l;` and its line in `selected_logic!`; its parameters, if it
//! has any, in `fmu_variables!` ([`crate::fmu`]) with their field in [`ControllerParams`];
//! then `cargo xtask md-draft fes_controller --write` for the modelDescription.
//!
//! ## Reading of the printed tables
//! Both tables print a split header cell, "Crank Vel / Fly Vel" (Table 4.5) and
//! "Flywheel Knee Ang Vel" (Table 3.2). Read with the first name labelling the columns and
//! the second the rows, both tables agree exactly with the thesis's own prose ("engage when
//! the crank is above the reference and the flywheel slower, or below the reference and
//! the flywheel faster"; Table 3.2: "On if Err=Pos" exactly where the flywheel is faster
//! than the knee). Read the other way, Table 4.5 contradicts the prose in four cells
//! (e.g. crank VerySlow, flywheel Slow = Off although the flywheel could assist). So:
//! Table 4.5 rows = flywheel speed, columns = crank speed; Table 3.2 rows = knee speed,
//! columns = flywheel speed. With that reading Table 4.5 is the Boolean rule with the
//! reference between the Slow and Fast sets, so the crank and flywheel sets are placed
//! relative to the cadence reference (see [`sets::ClutchSets`]).
//!
//! ## The diagonal: printed tables and the thesis's principle
//! Both tables put Off on their diagonal (crank and flywheel, or knee and flywheel, in the
//! same set), although the thesis's stated principle (the text before Table 4.5) is to assist
//! whenever the crank is below the reference and the flywheel faster, and to brake whenever
//! the crank is above it and the flywheel slower. Four coarse sets cannot tell a flywheel at
//! 30 rpm from a crank at 2 rpm: both are VerySlow, so the printed table never lets the
//! flywheel help a crank that is stalling (a 1200 s session with T_fat = 4 s stalls this
//! way). [`RuleTable::Principle`] (the default, `clutch_rule_table = 1`) keeps every printed
//! Off cell off the diagonal and splits each diagonal cell and each On cell into two rules on
//! the sign of the speed difference (flywheel - crank, or flywheel - |knee speed|), through
//! two PI-shaped sets Neg and Pos that cross at 0.5 at equal speeds (full beyond -/+ half the
//! set spacing). With it the logic engages exactly where the principle says, everywhere in
//! the speed plane (the tests of [`fuzzy_crank`] and [`fuzzy_knee`]);
//! [`RuleTable::Printed`] (`clutch_rule_table = 0`) is the tables as printed. At equal speeds
//! (a locked clutch) the diagonal decides 0.5, so the clutch releases, as the principle asks
//! (the energy exchange is over).

pub mod always;
pub mod boolean_crank;
pub mod fuzzy_crank;
pub mod fuzzy_knee;
pub mod off;
pub mod sets;

pub use sets::ClutchSets;

use crate::controller::ControllerParams;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::fmt::Debug;

/// What a clutch logic sees at a tick (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClutchInputs {
    /// Crank angle (rad, any value): the right leg's own angle.
    pub crank_angle: f64,
    /// Crank speed (rad/s).
    pub crank_speed: f64,
    /// The scaled flywheel speed `favsf * flywheel_speed` (rad/s).
    pub flywheel_speed: f64,
    /// The cadence reference (rad/s).
    pub reference: f64,
    /// Knee flexion speeds (rad/s), [right, left].
    pub knee_speed: [f64; 2],
    /// Knee angle - knee reference (rad), [right, left].
    pub tracking_error: [f64; 2],
    /// While engaged, the shifts of the crank speed and of the scaled flywheel speed by the
    /// hysteresis, `(b h, -b h)` ([`crate::controller::Controller`]); `(0, 0)` while released.
    pub hysteresis: (f64, f64),
}

impl ClutchInputs {
    /// The crank and scaled flywheel speeds moved by the hysteresis: what the crank logics
    /// compare.
    #[inline]
    pub fn speeds_with_hysteresis(&self) -> (f64, f64) {
        (self.crank_speed + self.hysteresis.0, self.flywheel_speed + self.hysteresis.1)
    }
}

/// A flywheel clutch logic: built from the controller's parameters, asked for a decision at
/// every tick, its whole state in its fields (FMU state save and restore serialise it).
pub trait ClutchLogic: Clone + Debug + PartialEq + Send + Serialize + DeserializeOwned + 'static {
    /// The logic from the parameters (at initialisation; may allocate). The rules across the
    /// parameters are [`ControllerParams::validate`]'s.
    fn build(p: &ControllerParams) -> Self;

    /// False for a logic that never acts: the clutch stays released and `clutch_active`
    /// reads false.
    fn acts(&self) -> bool {
        true
    }

    /// The decision value in [0, 1] at this tick (the clutch engages while it exceeds
    /// `clutch_threshold`). Must not allocate.
    fn decide(&mut self, x: &ClutchInputs) -> f64;
}

/// The enum of every clutch logic, one variant per item of [`ClutchLogicKind`]
/// (`Item => path::Type,`), its `kind()`, and its [`ClutchLogic`] impl: `build` maps
/// `clutch_logic` to its variant (an exhaustive match: an item without a logic does not
/// compile), the other methods dispatch by one match. Static dispatch, no allocation,
/// serialisable as the logics are.
macro_rules! selected_logic {
    ($(#[$attr:meta])* pub enum $name:ident { $($kind:ident => $logic:ty),+ $(,)? }) => {
        $(#[$attr])*
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub enum $name {
            $($kind($logic)),+
        }

        impl $name {
            /// The `clutch_logic` item of this logic.
            pub fn kind(&self) -> ClutchLogicKind {
                match self {
                    $($name::$kind(_) => ClutchLogicKind::$kind,)+
                }
            }
        }

        impl ClutchLogic for $name {
            fn build(p: &ControllerParams) -> Self {
                match p.clutch_logic {
                    $(ClutchLogicKind::$kind => $name::$kind(<$logic as ClutchLogic>::build(p)),)+
                }
            }

            #[inline]
            fn acts(&self) -> bool {
                match self {
                    $($name::$kind(l) => l.acts(),)+
                }
            }

            #[inline]
            fn decide(&mut self, x: &ClutchInputs) -> f64 {
                match self {
                    $($name::$kind(l) => l.decide(x),)+
                }
            }
        }
    };
}

fmi2_export::modes! {
    /// `clutch_logic` parameter values.
    #[derive(Serialize, Deserialize)]
    pub enum ClutchLogicKind {
        /// no logic, the clutch stays released
        Off = 0 => "off",
        /// Boolean logic on crank and flywheel speed, ch. 3 scenario II, ch. 5
        BooleanCrank = 1 => "boolean_crank",
        /// Sugeno logic on crank and flywheel speed, Table 4.5 (ch. 4, 5.6, 6)
        FuzzyCrank = 2 => "fuzzy_crank",
        /// Sugeno logic on knee speed, flywheel speed, tracking-error sign and crank side, Table 3.2 (ch. 3 scenario I)
        FuzzyKnee = 3 => "fuzzy_knee",
        /// engaged from clutch_activation_time on: a fixed flywheel, thesis 5.2 (the baseline)
        Always = 4 => "always",
    }
}

selected_logic! {
    /// The clutch logic the `clutch_logic` parameter selects: one variant per
    /// [`ClutchLogicKind`] item, the logic's type after `=>`.
    pub enum SelectedLogic {
        Off => off::Off,
        BooleanCrank => boolean_crank::BooleanCrank,
        FuzzyCrank => fuzzy_crank::FuzzyCrank,
        FuzzyKnee => fuzzy_knee::FuzzyKnee,
        Always => always::Always,
    }
}

fmi2_export::modes! {
    /// `clutch_rule_table` values: the diagonal of Tables 4.5 and 3.2 (module docs).
    #[derive(Serialize, Deserialize)]
    pub enum RuleTable {
        /// Off on the diagonal, as printed
        Printed = 0 => "printed",
        /// decided by the sign of the speed difference (the thesis's principle: assist when the crank is slow and the flywheel faster, brake when fast and the flywheel slower)
        Principle = 1 => "principle",
    }
}

#[cfg(test)]
mod tests {
    //! A test-only logic run through the controller's own driving code (`Controller<L>`): the
    //! threshold, activation time and hysteresis are the controller's, the decision the logic's.

    use super::*;
    use crate::controller::{Controller, Inputs, Law};

    /// Engage (decision 1) once the crank, moved by the hysteresis, has been below the
    /// reference for 3 ticks in a row; 0.2 otherwise. Records the hysteresis it was given.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    struct Debounced {
        below_for: u32,
        hysteresis: (f64, f64),
    }

    impl ClutchLogic for Debounced {
        fn build(_p: &ControllerParams) -> Self {
            Debounced { below_for: 0, hysteresis: (f64::NAN, f64::NAN) }
        }

        fn decide(&mut self, x: &ClutchInputs) -> f64 {
            self.hysteresis = x.hysteresis;
            let (c, _) = x.speeds_with_hysteresis();
            self.below_for = if c < x.reference { self.below_for + 1 } else { 0 };
            if self.below_for >= 3 {
                1.0
            } else {
                0.2
            }
        }
    }

    #[test]
    fn a_test_only_logic_runs_through_the_controller() {
        let p = ControllerParams {
            law: Law::Pid,
            favsf: 1.0,
            clutch_activation_time: 0.02,
            clutch_hysteresis: 0.1,
            ..Default::default()
        };
        let r = p.cadence_reference;
        let mut c = Controller::<Debounced>::with_logic(p, 0.0).unwrap();
        let at = |crank_speed: f64| Inputs { crank_angle: 1.0, crank_speed, flywheel_speed: r, ..Inputs::default() };
        // (crank speed, decision, active, engaged) per 5 ms tick; activation at tick 4.
        let expect = [
            (r - 0.05, 0.2, false, false),
            (r - 0.05, 0.2, false, false),
            (r - 0.05, 1.0, false, false), // 3 ticks below, but before the activation time
            (r - 0.05, 1.0, false, false),
            (r - 0.05, 1.0, true, true), // engaged to assist (crank below): b = -1
            (r + 0.05, 1.0, true, true), // seen 0.1 lower: still below the reference
            (r + 0.15, 0.2, true, false), // seen at r + 0.05: released
            (r + 0.05, 0.2, true, false), // released: no shift, above the reference
        ];
        for (k, &(speed, decision, active, engaged)) in expect.iter().enumerate() {
            let o = *c.tick(&at(speed));
            assert_eq!((o.clutch_decision, o.clutch_active, o.clutch_command), (decision, active, engaged), "tick {k}");
            let shift = if (5..=6).contains(&k) { (-0.1, 0.1) } else { (0.0, 0.0) };
            assert_eq!(c.clutch_logic().hysteresis, shift, "tick {k}");
        }
        assert_eq!(c.clutch_logic().below_for, 0);
    }

    #[test]
    fn the_selected_logic_is_the_one_clutch_logic_names() {
        use fmi2_export::{Bind, Modes};
        for item in ClutchLogicKind::ITEMS {
            let kind = ClutchLogicKind::bind(item.value).unwrap();
            let l = SelectedLogic::build(&ControllerParams { clutch_logic: kind, ..Default::default() });
            assert_eq!(l.kind(), kind);
            // Only `off` never acts.
            assert_eq!(l.acts(), kind != ClutchLogicKind::Off, "{}", item.name);
        }
    }
}
