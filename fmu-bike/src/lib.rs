//! `fes_bike`: the seated humanoid's legs, crank, flywheel, gear and clutch (thesis chapters
//! 2.3-2.4, 4.2.3, 5.2, Appendix A.3-A.4).
//!
//! Physics in plain Rust, each file one job:
//! - [`body`]: Winter anthropometrics of the legs (thesis Tables 2.1-2.3);
//! - [`jet`]: second-order dual numbers in the crank angle (exact derivatives);
//! - [`kinematics`]: closed-chain leg/crank kinematics, I(theta) and its derivative (eq. 5.3),
//!   reachability;
//! - [`crank_terms`]: the crank angle's terms of the plant equation (Jacobians, I(theta),
//!   elastic and gravity torques), exact or from a table over the revolution;
//! - [`passive`]: passive joint moments (Edrich elastic, eq. 4.14, Table 4.1; viscous, eq. 4.15);
//! - [`drivetrain`]: bearing friction, flywheel (eq. 5.5) and gear (eq. A.16, 5.11);
//! - [`clutch`]: the rigid, friction and electromagnetic clutch models, their parameters and
//!   state, and their switching (stick-slip, armature pull-in and drop-out);
//! - [`dynamics`]: the plant equations and the stepping over a communication step;
//! - [`integrator`]: fixed-step explicit Runge-Kutta (RK4, Dormand-Prince 5);
//! - [`events`]: locating an event inside a step (regula falsi, Illinois);
//! - [`energy`]: the energy audit (eq. 5.4).
//!
//! [`fmu`] maps it onto FMI 2.0.
//!
//! Design, conventions and every deviation from the thesis: docs/design.md, section
//! "fes_bike" (frame and angle zeros: section "Frame and angle zeros").

pub mod body;
pub mod clutch;
pub mod crank_terms;
pub mod drivetrain;
pub mod dynamics;
pub mod energy;
pub mod events;
pub mod fmu;
pub mod integrator;
pub mod jet;
pub mod kinematics;
pub mod passive;
