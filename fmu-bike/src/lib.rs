//! `fes_bike`: the seated humanoid's legs, crank, flywheel, gear and clutch (SPEC sections
//! 3-4; thesis chapters 2.3-2.4, 4.2.3, 5.2, Appendix A.3-A.4).
//!
//! Physics in plain Rust: [`body`] (Winter anthropometrics), [`kinematics`] (closed-chain
//! leg/crank kinematics, I(theta), reachability), [`passive`] (Edrich passive moments),
//! [`drivetrain`] (bearing friction, flywheel, gear, clutch parameters), [`dynamics`] (the
//! integrated plant); [`fmu`] maps it onto FMI 2.0.

pub mod body;
pub mod drivetrain;
pub mod dynamics;
pub mod fmu;
pub mod jet;
pub mod kinematics;
pub mod passive;
