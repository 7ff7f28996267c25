//! The interface of a muscle model of `fes_muscle`: [`MuscleModel`], what a model reports
//! ([`MuscleOutputs`]), and the macro `selected_model!`, which writes the one place that maps
//! the `model` parameter to a model ([`crate::fmu::SelectedModel`]).
//!
//! The FMU ([`crate::fmu::MuscleFmu`]) keeps what every model shares: the pulse-width
//! saturation and its warnings, the joint inputs and the quadriceps paths at them (the
//! `rf_length`, `vs_velocity`, ... outputs, eqs. 4.8, 4.10; [`QuadricepsGeometry`]), and the
//! force-drop indicator (eq. 2.6). A model gets the saturated pulse width and the posture and
//! reports the joint torques and, if it models them, the per-muscle quantities.
//!
//! Adding a model `m`: the file `m.rs` with its parameters, its state and `impl MuscleModel`;
//! in [`crate::fmu`] its item of [`MuscleModelKind`], its parameters in `fmu_variables!` (each
//! bound to a field of the model's parameter struct, a field of [`MuscleParameters`]) and its
//! line in `selected_model!`; `pub mod m;` in `lib.rs`; then
//! `cargo xtask md-draft fes_muscle --write` for the modelDescription.
//!
//! [`QuadricepsGeometry`]: crate::geometry::QuadricepsGeometry
//! [`MuscleModelKind`]: crate::fmu::MuscleModelKind

use crate::fmu::MuscleParameters;
use crate::geometry::Posture;
use serde::{de::DeserializeOwned, Serialize};

/// A muscle model: built from the FMU's parameters, stepped by the FMU over each
/// communication step (zero-order hold), its whole state in its fields (FMU state save and
/// restore serialise it).
pub trait MuscleModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// Push one message per violated rule across this model's parameters (each parameter's
    /// own range is declared in [`crate::fmu`] and checked by the FMI glue). The FMU runs the
    /// check of every model, selected or not: a parameter set is valid whatever `model` says.
    fn check(_p: &MuscleParameters, _errors: &mut Vec<String>) {}

    /// The model at rest, from the parameters (at initialisation; may allocate).
    fn build(p: &MuscleParameters) -> Result<Self, String>;

    /// The internal integration step (s) of a model that integrates on a grid; the FMU refuses
    /// a communication step holding more than `fmi2_export::check::MAX_INTERNAL_STEPS` of them.
    fn internal_step(&self) -> Option<f64> {
        None
    }

    /// At initialisation, after [`Self::build`]: the posture at the start time.
    fn start(&mut self, _posture: &Posture) {}

    /// Advance by `h > 0` with the saturated pulse width `d` (us) and the posture held.
    /// Must not allocate.
    fn advance(&mut self, d: f64, h: f64, posture: &Posture);

    /// What the model reports at the current time.
    fn outputs(&self) -> MuscleOutputs;
}

/// The quantities of one muscle a model may report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerMuscle {
    /// Activation (the Riener model: `a_fat = a_cal fit`, eq. 4.6).
    pub activation: f64,
    /// Fitness (eq. 4.4; 1 = rested).
    pub fitness: f64,
    /// Force (N).
    pub force: f64,
    /// Metabolic power (W).
    pub metabolic_power: f64,
    /// Metabolic energy so far (J).
    pub metabolic_energy: f64,
}

impl PerMuscle {
    /// What the FMU writes for a muscle its model does not model: 0, fitness 1 (no fatigue).
    pub const NOT_MODELLED: PerMuscle =
        PerMuscle { activation: 0.0, fitness: 1.0, force: 0.0, metabolic_power: 0.0, metabolic_energy: 0.0 };
}

/// What a model reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleOutputs {
    /// Active knee torque (N m), positive extends the knee.
    pub knee_extension_torque: f64,
    /// Active hip torque (N m), positive flexes the hip.
    pub hip_flexion_torque: f64,
    /// Rectus femoris.
    pub rf: PerMuscle,
    /// Vasti.
    pub vs: PerMuscle,
}

impl MuscleOutputs {
    /// The torques of a model that models no single muscle ([`PerMuscle::NOT_MODELLED`]).
    pub fn torques_only(knee_extension_torque: f64, hip_flexion_torque: f64) -> Self {
        MuscleOutputs { knee_extension_torque, hip_flexion_torque, rf: PerMuscle::NOT_MODELLED, vs: PerMuscle::NOT_MODELLED }
    }
}

/// The enum of every muscle model, one variant per item of [`crate::fmu::MuscleModelKind`]
/// (`Item => path::Type,`), its `kind()`, and its [`MuscleModel`] impl: `build` maps the `model` parameter
/// to its variant (an exhaustive match: an item without a model does not compile), `check`
/// runs every model's check, the other methods dispatch by one match. Static dispatch, no
/// allocation, serialisable as the models are (serde derive: the FMU state). A `Box<dyn>`
/// would cost the same (`benches/step.rs`: a Riener step with its outputs through the concrete
/// type, this enum and a `Box<dyn>` is 5108, 5110 and 5117 instructions) but needs a
/// hand-written tag and registry to serialise.
macro_rules! selected_model {
    ($(#[$attr:meta])* pub enum $name:ident { $($kind:ident => $model:ty),+ $(,)? }) => {
        $(#[$attr])*
        #[derive(Clone, serde::Serialize, serde::Deserialize)]
        pub enum $name {
            $($kind($model)),+
        }

        impl $name {
            /// The `model` item of this model.
            pub fn kind(&self) -> $crate::fmu::MuscleModelKind {
                match self {
                    $($name::$kind(_) => $crate::fmu::MuscleModelKind::$kind,)+
                }
            }
        }

        impl $crate::model::MuscleModel for $name {
            fn check(p: &$crate::fmu::MuscleParameters, errors: &mut Vec<String>) {
                $(<$model as $crate::model::MuscleModel>::check(p, errors);)+
            }

            fn build(p: &$crate::fmu::MuscleParameters) -> Result<Self, String> {
                match p.model {
                    $($crate::fmu::MuscleModelKind::$kind => <$model as $crate::model::MuscleModel>::build(p).map($name::$kind),)+
                }
            }

            #[inline]
            fn internal_step(&self) -> Option<f64> {
                match self {
                    $($name::$kind(m) => m.internal_step(),)+
                }
            }

            fn start(&mut self, posture: &$crate::geometry::Posture) {
                match self {
                    $($name::$kind(m) => m.start(posture),)+
                }
            }

            #[inline]
            fn advance(&mut self, d: f64, h: f64, posture: &$crate::geometry::Posture) {
                match self {
                    $($name::$kind(m) => $crate::model::MuscleModel::advance(m, d, h, posture),)+
                }
            }

            #[inline]
            fn outputs(&self) -> $crate::model::MuscleOutputs {
                match self {
                    $($name::$kind(m) => m.outputs(),)+
                }
            }
        }
    };
}
pub(crate) use selected_model;

#[cfg(test)]
mod tests {
    //! A test-only model run through the FMU's own driving code (`MuscleFmu<M>` in the FMI
    //! state machine of `fmi2_export::Instance`): the interface is all a model needs.

    use super::*;
    use crate::fmu::{vr, MuscleFmu};
    use crate::geometry::{rectus_femoris_path, vasti_path, Joints, KneeMomentArm};
    use fmi2_export::{Instance, Status};
    use serde::Deserialize;

    /// A static gain with no dynamics: knee torque `G d` (Ferrarin's gain, `ferrarin_gain`), a
    /// rectus femoris hip torque `G d` times its hip moment arm, the vasti "activation"
    /// `d / pulse_width_max`; the rectus femoris not modelled. A declared internal step of
    /// 0.5 s, and a rule across parameters (`ferrarin_gain` at most 0.5 N m/us).
    #[derive(Clone, Serialize, Deserialize)]
    struct StaticGain {
        gain: f64,
        pulse_width_max: f64,
        d: f64,
        hip_moment_arm: f64,
        started_at_knee: f64,
    }

    impl MuscleModel for StaticGain {
        fn check(p: &MuscleParameters, errors: &mut Vec<String>) {
            if p.ferrarin.gain > 0.5 {
                errors.push(format!("ferrarin_gain = {} N.m/us is too large for the static gain", p.ferrarin.gain));
            }
        }
        fn build(p: &MuscleParameters) -> Result<Self, String> {
            Ok(StaticGain { gain: p.ferrarin.gain, pulse_width_max: p.pulse_width_max, d: 0.0, hip_moment_arm: 0.0, started_at_knee: f64::NAN })
        }
        fn internal_step(&self) -> Option<f64> {
            Some(0.5)
        }
        fn start(&mut self, posture: &Posture) {
            self.started_at_knee = posture.joints.knee_angle;
            self.hip_moment_arm = posture.rf.hip_moment_arm;
        }
        fn advance(&mut self, d: f64, _h: f64, posture: &Posture) {
            self.d = d;
            self.hip_moment_arm = posture.rf.hip_moment_arm;
        }
        fn outputs(&self) -> MuscleOutputs {
            let torque = self.gain * self.d;
            let vs = PerMuscle { activation: self.d / self.pulse_width_max, metabolic_power: 2.0, ..PerMuscle::NOT_MODELLED };
            MuscleOutputs { knee_extension_torque: torque, hip_flexion_torque: torque * self.hip_moment_arm, rf: PerMuscle::NOT_MODELLED, vs }
        }
    }

    #[test]
    fn the_selected_model_is_the_one_model_names() {
        use crate::fmu::{MuscleModelKind, SelectedModel};
        use fmi2_export::{Bind, Modes};
        for item in MuscleModelKind::ITEMS {
            let kind = MuscleModelKind::bind(item.value).unwrap();
            let m = SelectedModel::build(&MuscleParameters { model: kind, ..MuscleParameters::default() }).unwrap();
            assert_eq!(m.kind(), kind, "{}", item.name);
        }
    }

    type Fmu = Instance<MuscleFmu<StaticGain>>;

    fn ready(reals: &[(u32, f64)]) -> (Fmu, Status) {
        let mut inst = Fmu::new("static");
        for &(r, x) in reals {
            assert_eq!(inst.set_real(&[r], &[x]), Status::Ok);
        }
        assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        let s = inst.exit_initialization_mode();
        (inst, s)
    }

    fn get(inst: &mut Fmu, r: u32) -> f64 {
        let mut o = [0.0];
        assert_eq!(inst.get_real(&[r], &mut o), Status::Ok);
        o[0]
    }

    #[test]
    fn a_test_only_model_runs_through_the_fmu() {
        let (knee, hip) = (0.8, 1.3);
        let (mut inst, s) = ready(&[(vr::knee_angle, knee), (vr::hip_angle, hip), (vr::pulse_width, 200.0)]);
        assert_eq!(s, Status::Ok);
        assert_eq!(inst.model().model().started_at_knee, knee, "start() sees the initial posture");
        // At initialisation: the initial pulse width is applied, the torque still 0 (no step).
        assert_eq!(get(&mut inst, vr::applied_pulse_width), 200.0);
        assert_eq!(get(&mut inst, vr::knee_extension_torque), 0.0);
        // A pulse width above the limit: clamped to 500 us with one warning; the model sees 500.
        inst.set_real(&[vr::pulse_width, vr::knee_speed], &[650.0, 1.5]);
        assert_eq!(inst.do_step(0.0, 0.005), Status::Warning);
        assert_eq!(get(&mut inst, vr::applied_pulse_width), 500.0);
        assert_eq!(get(&mut inst, vr::knee_extension_torque), 0.04 * 500.0);
        assert_eq!(get(&mut inst, vr::hip_flexion_torque), 0.04 * 500.0 * 0.045);
        // Per-muscle outputs: the vasti as reported, the rectus femoris "not modelled".
        assert_eq!((get(&mut inst, vr::vs_activation), get(&mut inst, vr::rf_activation)), (1.0, 0.0));
        assert_eq!((get(&mut inst, vr::rf_fitness), get(&mut inst, vr::vs_fitness)), (1.0, 1.0));
        assert_eq!(get(&mut inst, vr::metabolic_power), 2.0);
        // The FMU's own geometry, for any model: eq. 4.8 / 4.10 at the posture.
        let j = Joints { knee_angle: knee, hip_angle: hip, knee_speed: 1.5, hip_speed: 0.0 };
        let vs = vasti_path(0.04, &KneeMomentArm::VASTI, &j);
        let rf = rectus_femoris_path(0.11, &KneeMomentArm::RECTUS_FEMORIS, &crate::geometry::HipMomentArm::Constant(0.045), &j);
        assert!((get(&mut inst, vr::vs_length) - vs.length).abs() < 1e-12);
        assert!((get(&mut inst, vr::rf_velocity) - rf.velocity).abs() < 1e-12);
        // The force-drop indicator counts the stimulus.
        let mut n = [0];
        assert_eq!(inst.get_integer(&[vr::stimulus_count], &mut n), Status::Ok);
        assert_eq!(n[0], 1);
        // FMU state: saved, changed, restored.
        let snap = inst.get_fmu_state().ok().unwrap();
        inst.set_real(&[vr::pulse_width], &[100.0]);
        assert_eq!(inst.do_step(0.005, 0.005), Status::Ok);
        assert_eq!(get(&mut inst, vr::knee_extension_torque), 0.04 * 100.0);
        assert_eq!(inst.set_fmu_state(&snap), Status::Ok);
        assert_eq!(get(&mut inst, vr::knee_extension_torque), 0.04 * 500.0);
        // The model's internal step bounds the communication step.
        assert_eq!(inst.do_step(0.005, 1e6), Status::Error);
        assert!(inst.log_messages().iter().any(|m| m.2.contains("internal steps of 0.5 s")), "{:?}", inst.log_messages());
    }

    #[test]
    fn a_test_only_models_rules_are_checked_at_initialisation() {
        let (inst, s) = ready(&[(vr::ferrarin_gain, 0.6), (vr::d_sat, 100.0)]);
        assert_eq!(s, Status::Error);
        let e: Vec<&str> = inst.log_messages().iter().map(|m| m.2.as_str()).collect();
        assert!(e.iter().any(|m| m.contains("ferrarin_gain = 0.6 N.m/us is too large")), "{e:?}");
        // The FMU's model's rules only: a single model does not check Riener's d_sat > d_thr.
        assert!(!e.iter().any(|m| m.contains("d_sat")), "{e:?}");
    }
}
