//! `feature_probe`: a test FMU for the FMI 2.0 features the project's three FMUs do not use,
//! built with the same glue (`fmi2-export`) so the master (`fescycle`), FMPy and libcosim
//! can be tested against each of them (issue 14). Its dynamics have closed forms, so a test
//! can compute every value it should produce:
//!
//! - `x`, a state with a settable start value (`initial="exact"`): `dx/dt = -rate x` in
//!   `mode = decay`, `+rate x` in `mode = grow` (an Enumeration parameter), advanced exactly:
//!   `x(t + h) = x(t) exp(-+rate h)`;
//! - `velocity`, a second state: `dv/dt = gravity`, where `gravity` has the declared type
//!   `Acceleration` whose unit (m/s2) is on the type, not the variable: `v(t + h) = v(t) +
//!   gravity h`;
//! - direct feed-through outputs, also in Initialization Mode: `y = gain u + x` (Real),
//!   `level_out = level + offset` (Integer), `enabled_out = enabled` (Boolean),
//!   `echo = label ":" command` (String), `mode_out = mode` (an Enumeration output);
//! - `steps`, the number of steps taken;
//! - a termination request: the first step that reaches `stop_at` asks the master to end the
//!   simulation (`fmi2DoStep` returns `fmi2Discard`, `fmi2Terminated` is true).
//!
//! Inputs are held over each communication step.
//!
//! For the master's crash tests (issue 23), the environment variable
//! `FEATURE_PROBE_ABORT_AT` (seconds) makes the first step that reaches that time abort the
//! process (`abort()`, SIGABRT), as a faulty FMU's library would crash, and
//! `FEATURE_PROBE_HANG_AT` makes it never return (as a library stuck in a loop): read when
//! the instance is initialised, unset in any normal use.

use fmi2_export::{Context, EnumerationType, Model, Modes, Start, Values, Variable};
use serde::{Deserialize, Serialize};

fmi2_export::modes! {
    /// `mode`: the sign of `x`'s rate.
    #[derive(Serialize, Deserialize)]
    pub enum Mode {
        /// dx/dt = -rate x
        Decay = 1 => "decay",
        /// dx/dt = rate x
        Grow = 2 => "grow",
    }
}

/// The `Mode` enumeration of `mode` and `mode_out`.
pub const MODE: EnumerationType = EnumerationType { name: "Mode", items: <Mode as Modes>::ITEMS };

/// The parameters (`Default`: the declared start values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub mode: Mode,
    pub rate: f64,
    pub gravity: f64,
    pub gain: f64,
    pub offset: i32,
    pub label: String,
    pub stop_at: f64,
}

/// The numeric inputs (the String input is read by value reference, without allocating).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    pub u: f64,
    pub level: i32,
    pub enabled: bool,
}

fmi2_export::fmu_variables! {
    parameters -> Params {
        /// Sign of x's rate: decay (dx/dt = -rate x) or grow (dx/dt = rate x)
        0 mode: Integer = Mode::Decay as i32, enumeration = &MODE => mode;
        /// Rate of x
        1 rate: Real = 0.5, unit = "1/s", min = 0.0, max = 100.0 => rate;
        /// Acceleration of velocity (declared type Acceleration, whose unit is m/s2)
        2 gravity: Real = -9.81, declared_type = "Acceleration", unit = "m/s2", min = -1000.0, max = 1000.0 => gravity;
        /// Gain of y = gain u + x
        3 gain: Real = 2.0, min = -1e6, max = 1e6 => gain;
        /// Offset of level_out = level + offset
        4 offset: Integer = 0, min = -1000.0, max = 1000.0 => offset;
        /// Prefix of echo = label ":" command
        5 label: String = "probe" => label;
        /// The first step that reaches this time asks the master to end the simulation
        6 stop_at: Real = 1e9, unit = "s", min = 0.0 => stop_at;
    }
    inputs -> Inputs {
        /// Input of y
        100 u: Real = 0.0 => u;
        /// Input of level_out
        101 level: Integer = 0, min = -1000000.0, max = 1000000.0 => level;
        /// Input of enabled_out
        102 enabled: Boolean = true => enabled;
        /// Input of echo
        103 command: String = "idle";
    }
    outputs {
        /// A state with a settable start value: dx/dt = -rate x (decay) or rate x (grow)
        200 x: Real, start_exact = Start::Real(1.0);
        /// A second state: dv/dt = gravity
        201 velocity: Real, unit = "m/s", start_exact = Start::Real(0.0);
        /// y = gain u + x
        202 y: Real, depends = &["u"];
        /// level_out = level + offset
        203 level_out: Integer, depends = &["level"];
        /// enabled_out = enabled
        204 enabled_out: Boolean, depends = &["enabled"];
        /// echo = label ":" command
        205 echo: String, depends = &["command"];
        /// The mode, as an Enumeration output
        206 mode_out: Integer, enumeration = &MODE, depends = &[];
        /// Steps taken since initialisation
        207 steps: Integer, depends = &[];
    }
}

/// The model: its parameters and the step count (the states live in `values`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FeatureProbe {
    params: Params,
    steps: i32,
    /// `FEATURE_PROBE_ABORT_AT`: the time at which a step aborts the process (tests only).
    #[serde(skip)]
    abort_at: Option<f64>,
    /// `FEATURE_PROBE_HANG_AT`: the time at which a step never returns (tests only).
    #[serde(skip)]
    hang_at: Option<f64>,
}

impl FeatureProbe {
    /// Write every calculated output from the states and the inputs.
    fn outputs(&self, values: &mut Values) -> Result<(), String> {
        let i = read_inputs(values).map_err(|e| e.join("; "))?;
        let p = &self.params;
        let x = values.real(vr::x);
        values.set_real(vr::y, p.gain * i.u + x);
        let level = i
            .level
            .checked_add(p.offset)
            .ok_or_else(|| format!("level + offset = {} + {} does not fit a 32-bit Integer", i.level, p.offset))?;
        values.set_integer(vr::level_out, level);
        values.set_boolean(vr::enabled_out, i.enabled);
        values.set_integer(vr::mode_out, p.mode.value());
        values.set_integer(vr::steps, self.steps);
        // echo = label ":" command, reusing the output's buffer.
        let mut echo = std::mem::take(&mut values.strings[vr::echo as usize]);
        echo.clear();
        echo.push_str(&p.label);
        echo.push(':');
        echo.push_str(values.string(vr::command));
        values.strings[vr::echo as usize] = echo;
        Ok(())
    }
}

impl Model for FeatureProbe {
    const MODEL_IDENTIFIER: &'static str = "feature_probe";
    const GUID: &'static str = "{6f1c2a4e-9d3b-4c8a-b1e5-7a2f0c9d4e61}";
    const DESCRIPTION: &'static str =
        "Test FMU: an enumeration, String variables, a declared type with a unit, states with settable start values, discrete inputs and a termination request";
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn new() -> Self {
        FeatureProbe { params: Params::default(), steps: 0, abort_at: None, hang_at: None }
    }

    fn initialize(&mut self, values: &mut Values, _start_time: f64, _ctx: &mut Context) -> Result<(), String> {
        self.params = read_parameters(values).map_err(|e| e.join("; "))?;
        self.steps = 0;
        let time = |var: &str| std::env::var(var).ok().and_then(|v| v.trim().parse().ok());
        self.abort_at = time("FEATURE_PROBE_ABORT_AT");
        self.hang_at = time("FEATURE_PROBE_HANG_AT");
        self.outputs(values)
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, ctx: &mut Context) -> Result<(), String> {
        let p = &self.params;
        let sign = match p.mode {
            Mode::Decay => -1.0,
            Mode::Grow => 1.0,
        };
        values.set_real(vr::x, values.real(vr::x) * (sign * p.rate * h).exp());
        values.set_real(vr::velocity, values.real(vr::velocity) + p.gravity * h);
        self.steps = self.steps.saturating_add(1);
        self.outputs(values)?;
        let end = t + h;
        if self.abort_at.is_some_and(|a| end >= a) {
            std::process::abort();
        }
        while self.hang_at.is_some_and(|a| end >= a) {
            std::thread::sleep(std::time::Duration::from_secs(1));
        }
        if end >= p.stop_at - 1e-9 * p.stop_at.abs().max(1.0) {
            ctx.request_termination(format!("stop_at = {} s reached", fmi2_export::Num(p.stop_at)));
        }
        Ok(())
    }
}

fmi2_export::export_fmu!(FeatureProbe);
fmi3_export::export_fmu3!(FeatureProbe);

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::{Instance, Status};

    #[test]
    fn model_description_matches_the_rust_table() {
        fmi2_export::md::check_variable_table(VARIABLES).unwrap();
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
        fmi2_export::md::assert_matches_file::<FeatureProbe>(&path);
    }

    #[test]
    fn closed_forms_states_feed_through_and_termination() {
        let mut m = Instance::<FeatureProbe>::new("probe");
        assert_eq!(m.set_real(&[vr::x], &[2.0]), Status::Ok, "a state's start value is settable when instantiated");
        assert_eq!(m.set_integer(&[vr::mode], &[2]), Status::Ok);
        assert_eq!(m.set_integer(&[vr::mode], &[3]), Status::Error, "3 is not an item of Mode");
        m.reset();
        m.set_real(&[vr::x], &[2.0]);
        m.set_integer(&[vr::mode], &[2]);
        m.set_real(&[vr::stop_at], &[0.25]);
        m.set_string(&[vr::label], &["p"]);
        m.setup_experiment(0.0, None);
        m.enter_initialization_mode();
        m.set_real(&[vr::u], &[1.5]);
        m.set_string(&[vr::command], &["go"]);
        let mut y = [0.0];
        m.get_real(&[vr::y], &mut y);
        assert_eq!(y[0], 2.0 * 1.5 + 2.0, "y in Initialization Mode");
        let mut echo = Vec::new();
        m.get_string(&[vr::echo], &mut echo);
        assert_eq!(echo, ["p:go"]);
        assert_eq!(m.exit_initialization_mode(), Status::Ok);
        assert_eq!(m.set_real(&[vr::x], &[5.0]), Status::Error, "not after initialisation");
        m.reset();
        m.set_real(&[vr::x], &[2.0]);
        m.set_integer(&[vr::mode], &[2]);
        m.set_real(&[vr::stop_at], &[0.25]);
        m.setup_experiment(0.0, None);
        m.enter_initialization_mode();
        m.exit_initialization_mode();
        let h = 0.1;
        for k in 0..2 {
            assert_eq!(m.do_step(k as f64 * h, h), Status::Ok);
        }
        let mut x = [0.0, 0.0];
        m.get_real(&[vr::x, vr::velocity], &mut x);
        assert!((x[0] - 2.0 * (0.5f64 * 0.2).exp()).abs() < 1e-15, "{}", x[0]);
        assert!((x[1] - -9.81 * 0.2).abs() < 1e-15);
        assert_eq!(m.do_step(0.2, h), Status::Discard, "the step reaching stop_at asks to terminate");
        assert_eq!(m.terminated_status(), Ok(true));
        assert_eq!(m.last_successful_time(), Ok(0.30000000000000004));
    }
}
