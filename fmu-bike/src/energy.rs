//! The plant's energy audit: kinetic and potential energy at a state, the work terms the state
//! carries, and the balance of all of them.
//!
//! `KE + PE + E_elastic + E_dissipated + E_clutch - W_muscle + W_load - W_drive` is constant
//! up to the integration error (a few 1e-11 of the energies involved over 10 s at 1 ms
//! internal steps, with every loss and both clutch models: `tests/energy.rs`), so the audit is
//! exact in that sense. The kinetic energy includes the flywheel's, `0.5 I_f w_f^2` (thesis eq. 5.4
//! with the solid disc's `I_f = m r^2 / 2`, eq. 5.5). The passive elastic moments are not a
//! gradient (the knee's depends on the hip angle, see `passive`), so `E_elastic` is the work
//! done against them, integrated with the state like the other work terms (`dynamics`).

use crate::dynamics::{Plant, E_CL, E_DISS, E_EL, TH, W, WF, W_DRV, W_LOAD, W_MUS};
use crate::crank_terms::Configuration;

/// The energies and work terms at one state (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// Flywheel kinetic energy `0.5 I_f w_f^2` (thesis eq. 5.4).
    pub flywheel: f64,
    /// Kinetic energy of legs, crank and flywheel, `0.5 I(theta) w^2` + [`Energy::flywheel`].
    pub kinetic: f64,
    /// Gravitational potential energy of the legs, zero at hip height, `g sum m y`.
    pub potential: f64,
    /// Work done against the passive elastic joint moments since the start.
    pub elastic: f64,
    /// Energy dissipated by joint damping and bearing friction since the start.
    pub dissipated: f64,
    /// Energy dissipated in the clutch (rigid lock losses, friction slip) since the start.
    pub clutch_dissipated: f64,
    /// Work done by the muscle torques since the start.
    pub muscle_work: f64,
    /// Work absorbed by the load torque since the start.
    pub load_work: f64,
    /// Work done by the drive (drive mode) since the start.
    pub drive_work: f64,
    /// `kinetic + potential + elastic + dissipated + clutch_dissipated - muscle_work +
    /// load_work - drive_work`.
    pub total: f64,
    /// [`Energy::total`] minus its value at the start: 0 up to the integration error.
    pub balance_error: f64,
}

impl Plant {
    /// The energy audit at the current state.
    pub fn energy(&self) -> Energy {
        let (terms, config) = self.configuration(self.x[TH]);
        self.energy_at(terms.inertia, &config)
    }

    /// The energy audit at the current state given the crank-referred inertia and the
    /// configuration there (as [`Plant::eval_now`] returns them), so a caller that has
    /// evaluated the state does not compute the kinematics again.
    pub fn energy_at(&self, inertia: f64, config: &Configuration) -> Energy {
        let x = &self.x;
        let flywheel = 0.5 * self.i_f * x[WF] * x[WF];
        let kinetic = 0.5 * inertia * x[W] * x[W] + flywheel;
        let potential = self.p.gravity * config.mass_height;
        let total = kinetic + potential + x[E_EL] + x[E_DISS] + x[E_CL] - x[W_MUS] + x[W_LOAD] - x[W_DRV];
        Energy {
            flywheel,
            kinetic,
            potential,
            elastic: x[E_EL],
            dissipated: x[E_DISS],
            clutch_dissipated: x[E_CL],
            muscle_work: x[W_MUS],
            load_work: x[W_LOAD],
            drive_work: x[W_DRV],
            total,
            balance_error: total - self.energy0,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::crank_terms::Kinematics;
    use crate::dynamics::{Inputs, Plant, PlantParams};

    /// At the start the flywheel holds eq. 5.4 with the solid disc of eq. 5.5 (5 kg, 0.2 m:
    /// I_f = 0.1 kg m^2, 5 J at 10 rad/s), the kinetic energy adds `0.5 I(theta) w^2`, the
    /// potential energy is `g sum m y`, the work terms are 0 and so is the balance.
    #[test]
    fn start_energies_are_the_closed_forms() {
        let p = PlantParams { initial_crank_speed: 2.0, initial_flywheel_speed: 10.0, kinematics: Kinematics::Exact, ..Default::default() };
        let plant = Plant::new(p).unwrap();
        let e = plant.energy();
        let pose = plant.kin.pose(p.initial_crank_angle);
        assert!((e.flywheel - 5.0).abs() < 1e-14, "{}", e.flywheel);
        assert!((e.kinetic - (0.5 * pose.inertia * 2.0 * 2.0 + 5.0)).abs() < 1e-14);
        assert!((e.potential - 9.81 * pose.mass_height.v).abs() < 1e-14);
        let work = [e.elastic, e.dissipated, e.clutch_dissipated, e.muscle_work, e.load_work, e.drive_work];
        assert_eq!(work, [0.0; 6]);
        assert_eq!((e.total, e.balance_error), (plant.energy0, 0.0));
        // the audit from an evaluation's configuration is the same
        let (ev, config) = plant.eval_now(&Inputs::default());
        assert_eq!(plant.energy_at(ev.terms.inertia, &config), e);
        // and from the table within its error
        let tabulated = Plant::new(PlantParams { kinematics: Kinematics::Tabulated, ..p }).unwrap().energy();
        assert!((tabulated.kinetic - e.kinetic).abs() < 1e-11 * e.kinetic, "{} vs {}", tabulated.kinetic, e.kinetic);
        assert!((tabulated.potential - e.potential).abs() < 1e-11 * e.potential.abs(), "{} vs {}", tabulated.potential, e.potential);
    }
}
