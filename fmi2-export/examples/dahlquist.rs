// Dahlquist's test equation `dx/dt = -k x`, with an input `u` held over each step
// (`dx/dt = -k x + u`), as an FMU: the whole of what a model crate
// writes to become an FMI 2.0 and an FMI 3.0 Co-Simulation FMU with `fmi2-export` and
// `fmi3-export` (its modelDescriptions, in the workspace's `examples/dahlquist/`, are drafted
// from the table below by `fmi2_export::md::draft` and `fmi3_export::md::draft`; the tests
// check them).
//
// - one declaration per variable ([`fmi2_export::fmu_variables!`]): value reference, name,
//   type, start value, unit, range and description, from which the value references
//   (`vr::x`), the variable table (`VARIABLES`) and the parameter struct's binding
//   (`read_parameters`) come;
// - the model ([`fmi2_export::Model`]): validate the parameters and write the outputs at
//   initialisation, advance one communication step (here exactly: `x(t + h) = x(t)
//   exp(-k h) + u (1 - exp(-k h)) / k`);
// - the C symbols, one line per FMI version ([`fmi2_export::export_fmu!`],
//   [`fmi3_export::export_fmu3!`]), behind the `fmu` feature so that the crate can also be
//   used from Rust (tests, a master linking it).
//
// Everything else an importer relies on (the state machine, checks of every value set, a
// parameter refused outside its range, finite outputs, logging, FMU state, no panic across
// the C ABI) is the glue's. `cargo xtask package --tests` writes `target/fmu-test/dahlquist.fmu`
// and `target/fmu-test3/dahlquist.fmu`; `tests/python/test_example_fmu.py` validates and
// simulates both with FMPy against the closed form.

use fmi2_export::{Context, Model, Start, Values, Variable};
use serde::{Deserialize, Serialize};

/// The parameters (`Default`: the declared start values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub k: f64,
}

/// The inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    pub u: f64,
}

fmi2_export::fmu_variables! {
    parameters -> Params {
        /// Decay rate k of dx/dt = -k x
        0 k: Real = 1.0, unit = "1/s", min = 0.0, max = 1e6 => k;
    }
    inputs -> Inputs {
        /// Forcing u of dx/dt = -k x + u, held over each step
        2 u: Real = 0.0 => u;
    }
    outputs {
        /// The state x, x(0) its start value (settable before initialisation)
        1 x: Real, start_exact = Start::Real(1.0);
    }
}

/// The model: its parameters (the state `x` lives in `values`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Dahlquist {
    params: Params,
}

impl Model for Dahlquist {
    const MODEL_IDENTIFIER: &'static str = "dahlquist";
    const GUID: &'static str = "{3c9e5b1a-7d42-4f0e-9a6b-2e8d1c5f0b73}";
    const DESCRIPTION: &'static str = "Dahlquist's test equation dx/dt = -k x (an example FMU of fmi2-export and fmi3-export)";
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn new() -> Self {
        Dahlquist { params: Params::default() }
    }

    fn initialize(&mut self, values: &mut Values, _start_time: f64, _ctx: &mut Context) -> Result<(), String> {
        self.params = read_parameters(values).map_err(|e| e.join("; "))?;
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, _ctx: &mut Context) -> Result<(), String> {
        let u = read_inputs(values).map_err(|e| e.join("; "))?.u;
        let k = self.params.k;
        // The exact solution over the step; (1 - exp(-k h)) / k without cancellation, h at k = 0.
        let gain = if k > 0.0 { -(-k * h).exp_m1() / k } else { h };
        values.set_real(vr::x, values.real(vr::x) * (-k * h).exp() + u * gain);
        Ok(())
    }
}

#[cfg(feature = "fmu")]
fmi2_export::export_fmu!(Dahlquist);
#[cfg(feature = "fmu")]
fmi3_export::export_fmu3!(Dahlquist);

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::{Instance, Status};
    use std::path::Path;

    #[test]
    fn the_model_descriptions_are_the_drafts_of_the_table() {
        // Run from the crate that builds it (examples/dahlquist), where its descriptions are.
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        fmi2_export::md::assert_matches_file::<Dahlquist>(&dir.join("modelDescription.xml"));
        let fmi3 = std::fs::read_to_string(dir.join("modelDescription3.xml")).unwrap();
        assert_eq!(fmi3, fmi3_export::md::draft::<Dahlquist>(), "modelDescription3.xml: `cargo xtask md-draft dahlquist --fmi3 --write` regenerates it");
    }

    #[test]
    fn the_state_follows_the_exact_solution_and_a_negative_rate_is_refused() {
        let mut i = Instance::<Dahlquist>::new("d");
        assert_eq!(i.set_real(&[vr::k, vr::x], &[2.0, 3.0]), Status::Ok);
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        for k in 0..100 {
            assert_eq!(i.do_step(k as f64 * 0.01, 0.01), Status::Ok);
        }
        let x = i.values().real(vr::x);
        assert!((x - 3.0 * (-2.0f64).exp()).abs() < 1e-14, "{x}");
        // With a constant forcing, x tends to u / k.
        assert_eq!(i.set_real(&[vr::u], &[4.0]), Status::Ok);
        for k in 100..3000 {
            assert_eq!(i.do_step(k as f64 * 0.01, 0.01), Status::Ok);
        }
        assert!((i.values().real(vr::x) - 2.0).abs() < 1e-12, "{}", i.values().real(vr::x));
        let mut j = Instance::<Dahlquist>::new("e");
        assert_eq!(j.set_real(&[vr::k], &[-1.0]), Status::Error);
    }
}
