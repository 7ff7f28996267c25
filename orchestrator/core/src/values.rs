//! What a person writes for a run, read the same way wherever it comes from (scenario and
//! experiment files, parameter files, sets files, SSP files, Python): a variable as
//! `instance.variable` ([`VarRef`]), a parameter value ([`ParamValue`], from TOML or from
//! text), one override of a parameter ([`Override`]) and the run's whole number of
//! communication steps ([`steps_for`]).
//!
//! Every parser here has one message for one mistake; callers attach where it was written
//! (a [`Location`]), so each error names the file, the line and the key.

use crate::error::{Error, Location, Result};
use crate::Num;

/// The shortest communication step: 1 us (the results file writes time to the nanosecond,
/// and no model here needs a finer exchange).
pub const MIN_STEP: f64 = 1e-6;
/// The most communication steps one run may take (a 20 minute session at 1 ms is 1.2e6).
pub const MAX_STEPS: f64 = 1e9;

// ----- values in messages -----

/// How messages show a value: [`clip`] (60 characters and "...", control characters as `?`).
pub use fmi2_import::clip::{clip, clip_to, SHOWN_CHARS};

// ----- instance.variable -----

/// `instance.variable` as written, with where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct VarRef {
    pub instance: String,
    pub variable: String,
    pub at: Location,
}

impl VarRef {
    /// `text` as `instance.variable`, written at `at` (which the error names).
    pub fn parse(text: &str, at: Location) -> Result<VarRef> {
        match text.parse::<VarRef>() {
            Ok(r) => Ok(VarRef { at, ..r }),
            Err(message) => Err(Error::Invalid { at, message }),
        }
    }

    /// Whether `self` and `other` name the same variable (wherever they were written).
    pub fn is(&self, other: &VarRef) -> bool {
        self.instance == other.instance && self.variable == other.variable
    }
}

impl std::str::FromStr for VarRef {
    /// Why the text is not `instance.variable`.
    type Err = String;

    /// One dot between two non-empty names (variable names are flat); surrounding spaces are
    /// ignored. The location is empty ([`VarRef::parse`] sets one).
    fn from_str(text: &str) -> std::result::Result<VarRef, String> {
        let t = text.trim();
        match t.split_once('.') {
            Some((i, v)) if !i.is_empty() && !v.is_empty() && !v.contains('.') => {
                Ok(VarRef { instance: i.to_string(), variable: v.to_string(), at: Location::default() })
            }
            _ => Err(format!("\"{}\" is not instance.variable (one dot: variable names are flat)", clip(t))),
        }
    }
}

impl std::fmt::Display for VarRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.instance, self.variable)
    }
}

// ----- parameter values -----

/// A parameter value as written; the variable's type decides what it means when the system is
/// built (`crate::system`): a number with a unit is converted to the variable's unit, text is
/// a String value, an enumeration item's name or a number with a unit.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A number with an optional unit (`None` means the variable's own unit).
    Real(f64, Option<String>),
    Integer(i64),
    Boolean(bool),
    /// Text: a String value, an item name (`"mamdani"`) or a number with a unit (`"10 deg"`).
    Text(String),
}

impl ParamValue {
    /// A TOML value as a parameter value. Without `unit`: as written (a string stays text,
    /// whatever it holds). With `unit` (an experiment's `unit` key): a number in that unit,
    /// written as a TOML number, `"<number>"` or `"<number> <unit>"` in the same unit.
    pub fn from_toml(v: &toml::Value, unit: Option<&str>) -> std::result::Result<ParamValue, String> {
        if let Some(u) = unit {
            let (x, written) = quantity(v)?;
            if let Some(w) = written.filter(|w| w != u) {
                return Err(format!("\"{}\" is in '{}' but the parameter's unit is '{u}'", clip(v.as_str().unwrap_or_default()), clip(&w)));
            }
            return Ok(ParamValue::Real(x, Some(u.to_string())));
        }
        Ok(match v {
            toml::Value::Float(x) => ParamValue::Real(*x, None),
            toml::Value::Integer(k) => ParamValue::Integer(*k),
            toml::Value::Boolean(b) => ParamValue::Boolean(*b),
            toml::Value::String(s) => ParamValue::Text(s.clone()),
            other => {
                return Err(format!(
                    "a parameter value is a number, an integer, a boolean or a string (\"10 deg\"), not a {}",
                    other.type_str()
                ))
            }
        })
    }

    /// Text as a parameter value (a CSV cell, a Python string): `true` / `false`, an integer,
    /// a number, else the text itself (trimmed).
    pub fn from_text(text: &str) -> ParamValue {
        let t = text.trim();
        match t {
            "true" => return ParamValue::Boolean(true),
            "false" => return ParamValue::Boolean(false),
            _ => {}
        }
        if let Ok(k) = t.parse::<i64>() {
            return ParamValue::Integer(k);
        }
        match t.parse::<f64>() {
            // `1e309` stays text, so the message can name it as written
            Ok(x) if !overflows(t) => ParamValue::Real(x, None),
            _ => ParamValue::Text(t.to_string()),
        }
    }

    /// Text that reads as a number (`"0.5"`, `"120 deg"`) as that number with its unit; every
    /// other value as it is. How a sweep lists its values: the unit goes into the column
    /// header, the number into the cells.
    pub fn as_number(self) -> ParamValue {
        match self {
            ParamValue::Text(s) => match parse_quantity(&s) {
                Some((x, unit)) => ParamValue::Real(x, unit),
                None => ParamValue::Text(s),
            },
            v => v,
        }
    }

    /// The unit a number was written in.
    pub fn unit(&self) -> Option<&str> {
        match self {
            ParamValue::Real(_, u) => u.as_deref(),
            _ => None,
        }
    }
}

/// A number written as a TOML number or as `"<number> <unit>"`: (value, unit).
pub fn quantity(v: &toml::Value) -> std::result::Result<(f64, Option<String>), String> {
    match v {
        toml::Value::Float(x) => Ok((*x, None)),
        toml::Value::Integer(k) => Ok((*k as f64, None)),
        toml::Value::String(s) => parse_quantity(s).ok_or_else(|| format!("\"{}\" is not a number or \"<number> <unit>\"", clip(s))),
        other => Err(format!("expected a number or \"<number> <unit>\", not a {}", other.type_str())),
    }
}

/// Whether the number `text` starts with (`1e309`, `-2e400 deg`) is beyond the range of a
/// 64-bit float (it parses to an infinity though it does not spell one).
pub fn overflows(text: &str) -> bool {
    let num = text.split_whitespace().next().unwrap_or("");
    num.parse::<f64>().is_ok_and(f64::is_infinite) && !num.to_ascii_lowercase().contains("inf")
}

/// The message for a number [`overflows`] names: "1e309 is out of range of a 64-bit float".
pub fn out_of_range(text: &str) -> String {
    format!("{} is out of range of a 64-bit float", clip(text.split_whitespace().next().unwrap_or("")))
}

/// Split "10 deg" into (10, Some("deg")); "10" into (10, None). `None` when not a number.
pub fn parse_quantity(text: &str) -> Option<(f64, Option<String>)> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_whitespace()).unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let x: f64 = num.parse().ok()?;
    let unit = unit.trim();
    Some((x, (!unit.is_empty()).then(|| unit.to_string())))
}

// ----- overrides -----

/// One parameter set on top of a scenario: a scenario's `[parameters]` entry, a parameter
/// file's line, an experiment's fixed override or a point's value, a sets file's cell, a
/// program's override.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The variable, with where its name was written.
    pub target: VarRef,
    pub value: ParamValue,
    /// Where the value was written.
    pub at: Location,
}

impl Override {
    /// An override whose value was written where its name was.
    pub fn new(target: VarRef, value: ParamValue) -> Override {
        let at = target.at.clone();
        Override { target, value, at }
    }
}

/// Set `overrides` in `parameters` in turn, each replacing an earlier value of its variable
/// (so the last one written wins and each variable is set once).
///
/// Linear in the number of parameters and overrides: the last override of each variable is
/// found through a hash map of borrowed names, and the list is rebuilt once.
pub fn apply(parameters: &mut Vec<Override>, overrides: impl IntoIterator<Item = Override>) {
    use std::collections::HashMap;
    let overrides: Vec<Override> = overrides.into_iter().collect();
    if overrides.is_empty() {
        return;
    }
    fn key(o: &Override) -> (&str, &str) {
        (o.target.instance.as_str(), o.target.variable.as_str())
    }
    // each variable's last override
    let last: HashMap<(&str, &str), usize> = overrides.iter().enumerate().map(|(j, o)| (key(o), j)).collect();
    // what the overrides replace goes; each overridden variable keeps its last override only
    let kept: Vec<bool> = overrides.iter().enumerate().map(|(j, o)| last[&key(o)] == j).collect();
    parameters.retain(|p| !last.contains_key(&key(p)));
    drop(last);
    parameters.extend(overrides.into_iter().zip(kept).filter_map(|(o, k)| k.then_some(o)));
}

// ----- the time grid -----

/// Why a start time, stop time and step do not make a run: `key` names the one to change
/// (`start_time`, `stop_time` or `step`).
#[derive(Clone, Debug, PartialEq)]
pub struct StepsError {
    pub key: &'static str,
    pub message: String,
}

impl std::fmt::Display for StepsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for StepsError {}

impl From<StepsError> for Error {
    fn from(e: StepsError) -> Error {
        Error::Invalid { at: Location { key: e.key.to_string(), ..Location::default() }, message: e.message }
    }
}

/// The number of communication steps of `step` from `start` to `stop`: finite times, stop
/// after start, a step of at least [`MIN_STEP`], and a whole number of 1 to [`MAX_STEPS`]
/// steps. The one check of every way a run's times are set (scenario and SSP files, an
/// experiment's overrides, [`crate::scenario::Scenario::set_stop_time`] and `set_step`).
pub fn steps_for(start: f64, stop: f64, step: f64) -> std::result::Result<u64, StepsError> {
    let fail = |key, message| Err(StepsError { key, message });
    if !start.is_finite() {
        return fail("start_time", format!("start_time must be a finite number, not {}", Num(start)));
    }
    if !stop.is_finite() || stop <= start {
        return fail("stop_time", format!("stop_time must be a finite time after start_time ({} s), not {}", Num(start), Num(stop)));
    }
    if !(step.is_finite() && step > 0.0) {
        return fail("step", format!("step must be a finite number > 0, not {}", Num(step)));
    }
    if step < MIN_STEP {
        return fail("step", format!("step {} s is below the shortest communication step, {MIN_STEP} s", Num(step)));
    }
    let n = (stop - start) / step;
    if !(n.round() <= MAX_STEPS) {
        return fail(
            "stop_time",
            format!(
                "the run from {} s to {} s takes {} steps of {} s, more than {}",
                Num(start),
                Num(stop),
                Num(n.round()),
                Num(step),
                Num(MAX_STEPS)
            ),
        );
    }
    match whole_multiple(stop - start, step) {
        Some(k) => Ok(k),
        None => fail(
            "step",
            format!("the run from {} s to {} s is not a whole number of steps of {} s ({} steps)", Num(start), Num(stop), Num(step), Num(n)),
        ),
    }
}

/// `x / unit` when it is a whole number of at least 1 (to a relative 1e-6, the rounding of
/// decimal times): a run's steps, a recording interval's steps.
pub fn whole_multiple(x: f64, unit: f64) -> Option<u64> {
    let n = x / unit;
    let k = n.round();
    (k >= 1.0 && (n - k).abs() <= 1e-6 * n.max(1.0)).then_some(k as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn var_refs() {
        let r: VarRef = " bike.gear_ratio ".parse().unwrap();
        assert_eq!((r.instance.as_str(), r.variable.as_str()), ("bike", "gear_ratio"));
        for bad in ["gear_ratio", ".x", "bike.", "a.b.c", ""] {
            let e = bad.parse::<VarRef>().unwrap_err();
            assert!(e.ends_with("is not instance.variable (one dot: variable names are flat)"), "{e}");
        }
        let at = Location { file: "f.toml".into(), line: 3, key: "record.variables[0]".into() };
        let e = VarRef::parse("x", at).unwrap_err().to_string();
        assert_eq!(e, "f.toml:3: key `record.variables[0]`: \"x\" is not instance.variable (one dot: variable names are flat)");
    }

    #[test]
    fn quantities() {
        assert_eq!(parse_quantity("10 deg"), Some((10.0, Some("deg".into()))));
        assert_eq!(parse_quantity(" 3.5 "), Some((3.5, None)));
        assert_eq!(parse_quantity("-1e-3  rad/s"), Some((-1e-3, Some("rad/s".into()))));
        assert_eq!(parse_quantity("deg"), None);
    }

    #[test]
    fn values_from_toml_keep_what_was_written() {
        let v = |s: &str| -> toml::Value { toml::from_str::<toml::Table>(&format!("v = {s}")).unwrap()["v"].clone() };
        assert_eq!(ParamValue::from_toml(&v("0.5"), None), Ok(ParamValue::Real(0.5, None)));
        assert_eq!(ParamValue::from_toml(&v("2"), None), Ok(ParamValue::Integer(2)));
        assert_eq!(ParamValue::from_toml(&v("true"), None), Ok(ParamValue::Boolean(true)));
        // a bare string stays text: an item name reaches the build as written
        assert_eq!(ParamValue::from_toml(&v("\"mamdani\""), None), Ok(ParamValue::Text("mamdani".into())));
        assert_eq!(ParamValue::from_toml(&v("\"10 deg\""), None), Ok(ParamValue::Text("10 deg".into())));
        let e = ParamValue::from_toml(&v("[1]"), None).unwrap_err();
        assert!(e.ends_with("not a array"), "{e}");
        // with a unit key: numbers in that unit
        let deg = Some("deg");
        assert_eq!(ParamValue::from_toml(&v("2"), deg), Ok(ParamValue::Real(2.0, Some("deg".into()))));
        assert_eq!(ParamValue::from_toml(&v("\"120 deg\""), deg), Ok(ParamValue::Real(120.0, Some("deg".into()))));
        assert_eq!(ParamValue::from_toml(&v("\"120\""), deg), Ok(ParamValue::Real(120.0, Some("deg".into()))));
        assert_eq!(ParamValue::from_toml(&v("\"2 rad\""), deg).unwrap_err(), "\"2 rad\" is in 'rad' but the parameter's unit is 'deg'");
        assert!(ParamValue::from_toml(&v("\"pid\""), deg).unwrap_err().contains("not a number"));
        assert!(ParamValue::from_toml(&v("true"), deg).unwrap_err().contains("not a boolean"));
    }

    #[test]
    fn values_from_text() {
        assert_eq!(ParamValue::from_text(" true"), ParamValue::Boolean(true));
        assert_eq!(ParamValue::from_text("3"), ParamValue::Integer(3));
        assert_eq!(ParamValue::from_text("0.83"), ParamValue::Real(0.83, None));
        assert_eq!(ParamValue::from_text("35 rpm"), ParamValue::Text("35 rpm".into()));
        assert_eq!(ParamValue::from_text("mamdani"), ParamValue::Text("mamdani".into()));
        assert_eq!(ParamValue::Text("120 deg".into()).as_number(), ParamValue::Real(120.0, Some("deg".into())));
        assert_eq!(ParamValue::Text("pid".into()).as_number(), ParamValue::Text("pid".into()));
    }

    #[test]
    fn an_override_replaces_the_earlier_value_of_its_variable() {
        let o = |t: &str, k: i64| Override::new(t.parse().unwrap(), ParamValue::Integer(k));
        let mut p = vec![o("a.x", 1), o("a.y", 2)];
        apply(&mut p, [o("a.x", 3), o("b.x", 4), o("b.x", 5)]);
        let got: Vec<(String, ParamValue)> = p.iter().map(|p| (p.target.to_string(), p.value.clone())).collect();
        let want = [("a.y", 2), ("a.x", 3), ("b.x", 5)].map(|(t, k)| (t.to_string(), ParamValue::Integer(k)));
        assert_eq!(got, want);
    }

    #[test]
    fn steps_are_checked_not_rounded() {
        assert_eq!(steps_for(0.0, 1.0, 0.005), Ok(200));
        assert_eq!(steps_for(0.0, 0.3, 0.1), Ok(3));
        let key = |start, stop, step| steps_for(start, stop, step).unwrap_err().key;
        assert_eq!(key(f64::NAN, 1.0, 0.1), "start_time");
        assert_eq!(key(0.0, 0.0, 0.1), "stop_time");
        assert_eq!(key(0.0, f64::INFINITY, 0.1), "stop_time");
        assert_eq!(key(0.0, 1.0, -1.0), "step");
        assert_eq!(key(0.0, 1.0, 1e-7), "step");
        assert_eq!(key(0.0, 1e5, 1e-5), "stop_time");
        assert_eq!(steps_for(0.0, 1e4, 1e-5), Ok(1_000_000_000), "MAX_STEPS steps are allowed");
        let e = steps_for(0.0, 1.0025, 0.005).unwrap_err();
        assert_eq!(e.key, "step");
        assert!(e.message.starts_with("the run from 0 s to 1.0025 s is not a whole number of steps of 0.005 s (200.49"), "{e}");
        assert!(steps_for(0.0, 0.001, 0.005).is_err(), "less than one step");
        assert_eq!(whole_multiple(0.01, 0.005), Some(2));
        assert_eq!(whole_multiple(0.0075, 0.005), None);
        assert_eq!(whole_multiple(0.001, 0.005), None);
    }
}
