//! The message of an invalid value every model and the glue use,
//! `"<name> = <value> <unit> is invalid: <why>"` (the glue checks each parameter's declared
//! range with it; a model's `validate()` its rules across parameters), and the bound on the
//! internal steps of one `fmi2DoStep`.

use crate::variables::Num;

/// The message for an invalid value.
pub fn invalid(name: &str, value: f64, unit: &str, why: &str) -> String {
    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    format!("{name} = {}{unit} is invalid: {why}", Num(value))
}

/// The most internal steps (integrator steps, controller ticks) one `fmi2DoStep` may take,
/// so that every call returns in bounded time (about a second of work at the models' cost of a
/// microsecond or less per internal step).
pub const MAX_INTERNAL_STEPS: u64 = 1_000_000;

/// How many internal steps of at most `step` cover a communication step `h`: an error, naming
/// `what` and the numbers, when that exceeds [`MAX_INTERNAL_STEPS`].
pub fn internal_steps(h: f64, step: f64, what: &str) -> Result<u64, String> {
    let n = (h / step - 1e-9).ceil().max(1.0);
    if !(n <= MAX_INTERNAL_STEPS as f64) {
        return Err(format!(
            "a communication step of {} s needs {} {what} of {} s, more than the {MAX_INTERNAL_STEPS} one fmi2DoStep may take: use shorter communication steps",
            Num(h),
            Num(n),
            Num(step)
        ));
    }
    Ok(n as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_parameter_value_and_range() {
        assert_eq!(invalid("gravity", -1.0, "m/s2", "allowed range [0, 100] m/s2"), "gravity = -1 m/s2 is invalid: allowed range [0, 100] m/s2");
        assert_eq!(invalid("gear_ratio", 0.0, "", "must be > 0"), "gear_ratio = 0 is invalid: must be > 0");
        assert_eq!(invalid("m", 1e300, "kg", "too large"), "m = 1e300 kg is invalid: too large");
    }

    #[test]
    fn internal_steps_are_bounded() {
        assert_eq!(internal_steps(0.005, 0.001, "steps"), Ok(5));
        assert_eq!(internal_steps(0.0045, 0.001, "steps"), Ok(5));
        assert_eq!(internal_steps(1e-9, 0.001, "steps"), Ok(1));
        let e = internal_steps(1e300, 0.001, "integrator steps").unwrap_err();
        assert!(e.contains("1e303 integrator steps of 0.001 s") && e.contains("1000000"), "{e}");
    }
}
