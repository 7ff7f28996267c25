//! The Rust side of a modelDescription: one [`Variable`] per scalar variable.
//!
//! Each model crate declares a `const VARIABLES: &[Variable]` table. The XML files in
//! `modelDescriptions/` are what ships; a test in every model crate
//! ([`crate::md::check_model_description`]) fails when the two disagree.

use crate::modes::Item;
use serde::{Deserialize, Serialize};

pub use fmi2_spec::{Causality, VarType, Variability};

/// Start value; its variant also fixes the variable's type for parameters and inputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Start {
    /// No start value (calculated outputs and calculated parameters).
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// An enumeration type (`<SimpleType name><Enumeration><Item name value/>...`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub items: &'static [Item],
}

/// One scalar variable as the modelDescription declares it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// Unit name as declared in `<UnitDefinitions>` (`""` for none).
    pub unit: &'static str,
    /// Display unit (`"deg"`, `"rpm"`, or `""`).
    pub display_unit: &'static str,
    pub description: &'static str,
    /// Smallest allowed value (`min` attribute; `-inf`: none). The glue refuses a parameter
    /// outside `[min, max]` at the `fmi2Set*` call that sets it, and a start value outside it
    /// at fmi2ExitInitializationMode ([`Variable::real_refusal`], [`Variable::integer_refusal`]).
    pub min: f64,
    /// Largest allowed value (`max` attribute; `+inf`: none).
    pub max: f64,
    /// For an output: the inputs its value in Initialization Mode depends on (besides the
    /// parameters), written as the `dependencies` of its `InitialUnknowns` entry; `None`: all
    /// of them (no attribute).
    pub depends: Option<&'static [&'static str]>,
    /// Name of the `<SimpleType>` in `<TypeDefinitions>` the variable declares
    /// (`declaredType`; `""`: none). Its unit (and items) are written on the type, not on
    /// the variable; every variable of one declared type has the same type, unit and items.
    pub declared_type: &'static str,
    /// The named values of an Integer mode parameter ([`crate::modes`](mod@crate::modes)) or of an Enumeration
    /// variable; empty otherwise.
    pub items: &'static [Item],
    /// An Enumeration variable (exchanged as Integer; the XML element is `<Enumeration>`, its
    /// items those of the declared type): values outside the items are refused when set. A
    /// mode parameter is an Integer with items: a value that is not one is refused when set too.
    pub enumeration: bool,
    /// `initial="exact"` on a non-input, non-parameter variable with a start value (the
    /// start value of a state): settable before `fmi2ExitInitializationMode`, a Known of the
    /// initialisation, not an InitialUnknown.
    pub initial_exact: bool,
}

const fn type_of(start: Start) -> VarType {
    match start {
        Start::Real(_) | Start::None => VarType::Real,
        Start::Integer(_) => VarType::Integer,
        Start::Boolean(_) => VarType::Boolean,
        Start::String(_) => VarType::String,
    }
}

impl Variable {
    /// A variable with no unit, display unit, range, dependencies, declared type or items.
    const fn of(vr: u32, name: &'static str, ty: VarType, causality: Causality, variability: Variability, start: Start) -> Self {
        Variable {
            name,
            vr,
            ty,
            causality,
            variability,
            start,
            unit: "",
            display_unit: "",
            description: "",
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            depends: None,
            declared_type: "",
            items: &[],
            enumeration: false,
            initial_exact: false,
        }
    }

    /// The variability of an input or output of type `ty`: continuous for Real, else discrete.
    const fn signal(ty: VarType) -> Variability {
        match ty {
            VarType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }

    /// A fixed parameter (`causality="parameter" variability="fixed"`); the start value's
    /// variant gives its type.
    pub const fn parameter(vr: u32, name: &'static str, start: Start, unit: &'static str, description: &'static str) -> Self {
        Self::of(vr, name, type_of(start), Causality::Parameter, Variability::Fixed, start).unit(unit).described(description)
    }

    /// An input (Real: continuous; Integer/Boolean: discrete) with its start value.
    pub const fn input(vr: u32, name: &'static str, start: Start, unit: &'static str, description: &'static str) -> Self {
        let ty = type_of(start);
        Self::of(vr, name, ty, Causality::Input, Self::signal(ty), start).unit(unit).described(description)
    }

    /// A calculated output (Real: continuous; Integer/Boolean: discrete), no start value.
    pub const fn output(vr: u32, name: &'static str, ty: VarType, unit: &'static str, description: &'static str) -> Self {
        Self::of(vr, name, ty, Causality::Output, Self::signal(ty), Start::None).unit(unit).described(description)
    }

    /// The variable's `description`.
    pub const fn described(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    /// Rename the variable (an element of an array declaration).
    pub const fn named(mut self, name: &'static str, vr: u32) -> Self {
        self.name = name;
        self.vr = vr;
        self
    }

    /// Give an output a start value an importer may set before initialisation
    /// (`initial="exact"`, FMI 2.0 section 2.2.7): the start value of a state, e.g. the
    /// height of a bouncing ball.
    pub const fn start_exact(mut self, start: Start) -> Self {
        self.start = start;
        self.initial_exact = true;
        self
    }

    /// Declare the variable's type as the `<SimpleType>` `name` of `<TypeDefinitions>` (the
    /// unit is then written on the type).
    pub const fn declared_type(mut self, name: &'static str) -> Self {
        self.declared_type = name;
        self
    }

    /// Make an Integer variable an Enumeration of the declared type `e`.
    pub const fn enumeration(mut self, e: &'static EnumerationType) -> Self {
        self.declared_type = e.name;
        self.items = e.items;
        self.enumeration = true;
        self
    }

    /// Give an Integer variable named values ([`crate::modes`](mod@crate::modes)): its `min` and `max` become
    /// the smallest and largest item.
    pub const fn modes(mut self, items: &'static [Item]) -> Self {
        self.items = items;
        let mut i = 0;
        while i < items.len() {
            let k = items[i].value as f64;
            if i == 0 || k < self.min {
                self.min = k;
            }
            if i == 0 || k > self.max {
                self.max = k;
            }
            i += 1;
        }
        self
    }

    /// Whether `k` is one of the items (always true for a variable without items).
    pub fn is_item(&self, k: i32) -> bool {
        self.items.is_empty() || self.items.iter().any(|i| i.value == k)
    }

    /// The items as `name = value, ...` for messages.
    pub fn items_text(&self) -> String {
        self.items.iter().map(|i| format!("{} = {}", i.name, i.value)).collect::<Vec<_>>().join(", ")
    }

    /// Declare the smallest allowed value (in the variable's unit).
    pub const fn min(mut self, min: f64) -> Self {
        self.min = min;
        self
    }

    /// Declare the largest allowed value (in the variable's unit).
    pub const fn max(mut self, max: f64) -> Self {
        self.max = max;
        self
    }

    /// Declare which inputs an output depends on in Initialization Mode (`&[]`: none).
    pub const fn depends(mut self, inputs: &'static [&'static str]) -> Self {
        self.depends = Some(inputs);
        self
    }

    /// Whether a value lies in `[min, max]`.
    pub fn in_range(&self, x: f64) -> bool {
        x >= self.min && x <= self.max
    }

    /// `[min, max] unit` for messages (an Integer's bounds as integers).
    pub fn range_text(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let bound = |x: f64, none: &str| match (x.is_finite(), self.ty) {
            (false, _) => none.to_string(),
            (true, VarType::Integer) => format!("{}", x as i64),
            (true, _) => Num(x).to_string(),
        };
        format!("[{}, {}]{unit}", bound(self.min, "-inf"), bound(self.max, "inf"))
    }

    /// Why the Real `x` is refused for this variable (`None`: allowed): outside `[min, max]`.
    /// The message names the variable, the value and the range.
    pub fn real_refusal(&self, x: f64) -> Option<String> {
        (!self.in_range(x)).then(|| crate::check::invalid(self.name, x, self.unit, &format!("allowed range {}", self.range_text())))
    }

    /// Why the Integer `k` is refused for this variable (`None`: allowed): not one of the
    /// items of a mode parameter or an enumeration, or outside `[min, max]`. The message names
    /// the variable, the value (as an integer) and the items or the range, e.g.
    /// `"law = 9 is invalid: allowed 1 (pid), 2 (mamdani), 3 (pattern)"`.
    pub fn integer_refusal(&self, k: i32) -> Option<String> {
        let why = if !self.is_item(k) {
            let allowed = crate::modes::allowed(self.items);
            if self.enumeration {
                format!("not an item of its enumeration {}: {allowed}", self.declared_type)
            } else {
                allowed
            }
        } else if !self.in_range(k as f64) {
            format!("allowed range {}", self.range_text())
        } else {
            return None;
        };
        Some(crate::check::invalid(self.name, k, self.unit, &why))
    }

    /// Declare the unit (a name of `<UnitDefinitions>`, e.g. `"N.m"`).
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = unit;
        self
    }

    /// Make a parameter tunable (settable between steps).
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Declare a display unit (`deg` for `rad`, `rpm` for `rad/s`).
    pub const fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = display_unit;
        self
    }

    /// True when an importer may set this variable at all.
    pub fn is_settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input) || self.initial_exact
    }
}

/// Find a variable by name in a table (set-up time only, never in a stepping loop).
pub fn by_name<'a>(vars: &'a [Variable], name: &str) -> Option<&'a Variable> {
    vars.iter().find(|v| v.name == name)
}

/// The current values of every variable, indexed directly by value reference.
///
/// Value references are unique across types within one FMU, so each typed vector is as long
/// as the largest value reference plus one and slot `vr` of the vector of the variable's type
/// holds its value. Reading or writing is an index, never a lookup.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    pub strings: Vec<String>,
}

/// `get(vr)` and `set(vr, value)` of one typed vector of [`Values`].
macro_rules! accessors {
    ($($get:ident, $set:ident, $vec:ident: $t:ty;)*) => {$(
        #[inline]
        pub fn $get(&self, vr: u32) -> $t {
            self.$vec[vr as usize]
        }
        #[inline]
        pub fn $set(&mut self, vr: u32, value: $t) {
            self.$vec[vr as usize] = value;
        }
    )*};
}

impl Values {
    /// Values holding every variable's start value (0 / false / "" where there is none).
    pub fn from_variables(vars: &[Variable]) -> Self {
        let n = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        let mut values = Values {
            reals: vec![0.0; n],
            integers: vec![0; n],
            booleans: vec![false; n],
            strings: vec![String::new(); n],
        };
        for v in vars {
            let i = v.vr as usize;
            match v.start {
                Start::None => {}
                Start::Real(x) => values.reals[i] = x,
                Start::Integer(x) => values.integers[i] = x,
                Start::Boolean(x) => values.booleans[i] = x,
                Start::String(x) => values.strings[i] = x.to_string(),
            }
        }
        values
    }

    accessors! {
        real, set_real, reals: f64;
        integer, set_integer, integers: i32;
        boolean, set_boolean, booleans: bool;
    }

    #[inline]
    pub fn string(&self, vr: u32) -> &str {
        &self.strings[vr as usize]
    }
    #[inline]
    pub fn set_string(&mut self, vr: u32, value: &str) {
        let s = &mut self.strings[vr as usize];
        s.clear();
        s.push_str(value);
    }
}

/// A number for log and error messages: plain for ordinary magnitudes, scientific for very
/// large or small ones (Rust's `{}` would print 1e300 with 301 digits).
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e9).contains(&a) {
            // Seven significant digits, trailing zeros dropped: 1e300, 9.999999999999999e299
            // reads as 1e300, 1.234567891e-7 as 1.234568e-7.
            let t = format!("{:.6e}", self.0);
            let (mantissa, exponent) = t.split_once('e').unwrap_or((&t, "0"));
            let mantissa = if mantissa.contains('.') { mantissa.trim_end_matches('0').trim_end_matches('.') } else { mantissa };
            write!(f, "{mantissa}e{exponent}")
        } else {
            write!(f, "{}", self.0)
        }
    }
}
