//! The message of an invalid value every model and the glue use,
//! `"<name> = <value> <unit> is invalid: <why>"` (the glue checks each parameter's declared
//! range and items with it, and the binding of each value to its field; a model's
//! `validate()` its rules across parameters), and the bound on the internal steps of one
//! `fmi2DoStep`.

use crate::variables::Num;

/// A value as a message shows it: a Real through [`Num`], an Integer as an integer, a
/// Boolean as `true`/`false`, a String quoted.
pub trait ShowValue {
    fn show(&self) -> String;
}

impl ShowValue for f64 {
    fn show(&self) -> String {
        Num(*self).to_string()
    }
}
impl ShowValue for i32 {
    fn show(&self) -> String {
        self.to_string()
    }
}
impl ShowValue for bool {
    fn show(&self) -> String {
        self.to_string()
    }
}
impl ShowValue for &str {
    fn show(&self) -> String {
        format!("\"{self}\"")
    }
}

/// The message for an invalid value (`unit` `""` for none).
pub fn invalid<T: ShowValue>(name: &str, value: T, unit: &str, why: &str) -> String {
    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    format!("{name} = {}{unit} is invalid: {why}", value.show())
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
    fn integers_booleans_and_strings_show_as_themselves() {
        assert_eq!(invalid("law", i32::MIN, "", "allowed 1 (pid)"), "law = -2147483648 is invalid: allowed 1 (pid)");
        assert_eq!(invalid("count", 1_000_000_000, "", "too many"), "count = 1000000000 is invalid: too many");
        assert_eq!(invalid("enabled", true, "", "no"), "enabled = true is invalid: no");
        assert_eq!(invalid("label", "x y", "", "no"), "label = \"x y\" is invalid: no");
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
