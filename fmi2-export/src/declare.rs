//! One declaration per FMU variable: [`fmu_variables!`](crate::fmu_variables).
//!
//! A model crate writes each of its variables once, in one macro invocation:
//!
//! ```
//! # use serde::Deserialize;
//! # #[derive(Deserialize)] pub struct Geometry { pub crank_x: f64 }
//! # #[derive(Deserialize)] pub struct Params { pub geometry: Geometry, pub drive: bool, pub cadence: f64, pub order: Order }
//! # #[derive(Default)] pub struct Inputs { pub load: f64 }
//! fmi2_export::modes! {
//!     /// Internal integrator
//!     #[derive(Deserialize)]
//!     pub enum Order {
//!         /// classic Runge-Kutta
//!         Rk4 = 4 => "rk4",
//!         /// Dormand-Prince
//!         Dp5 = 5 => "dp5",
//!     }
//! }
//! fmi2_export::fmu_variables! {
//!     parameters -> Params {
//!         /// Crank centre forward of the hip
//!         0 crank_x: Real = 0.70, unit = "m" => geometry.crank_x;
//!         /// 0 free, 1 crank driven at drive_cadence
//!         1 drive_mode: Integer = 0 => drive;
//!         /// Crank speed in drive mode
//!         2 drive_cadence: Real = 3.665, unit = "rad/s", display = "rpm", tunable => cadence;
//!         /// Integrator
//!         3 order: Order = Order::Dp5 => order;
//!     }
//!     inputs -> Inputs {
//!         /// External load torque on the crank
//!         200 load_torque: Real = 0.0, unit = "N.m" => load;
//!     }
//!     outputs {
//!         /// Crank angular speed
//!         300 crank_speed: Real, unit = "rad/s", display = "rpm";
//!     }
//! }
//! assert_eq!(vr::crank_x, 0);
//! assert_eq!(VARIABLES[2].description, "Crank speed in drive mode");
//! assert_eq!(VARIABLES[3].description, "Integrator: 4 rk4 (classic Runge-Kutta), 5 dp5 (Dormand-Prince)");
//! assert_eq!((VARIABLES[3].min, VARIABLES[3].max), (4.0, 5.0));
//! let p = Params::default(); // the declared start values
//! assert_eq!((p.geometry.crank_x, p.drive, p.order), (0.70, false, Order::Dp5));
//! let mut v = fmi2_export::Values::from_variables(VARIABLES);
//! v.set_integer(vr::order, 4);
//! assert_eq!(read_parameters(&v).unwrap().order, Order::Rk4);
//! ```
//!
//! Each entry is `vr name: Type [= start], key [= value], ... [=> field.path[index]];` after its doc
//! comment, which becomes the variable's `description` (doc lines joined by spaces). `Type` is
//! `Real`, `Integer`, `Boolean`, `String` or a mode enum declared with
//! [`modes!`](macro@crate::modes) (an Integer whose range, items and the end of whose description
//! come from the enum; its start is an item, `Order::Dp5`). An array declaration
//! `vr name[1 2 ... n]: Type = start, ... => field;` declares the variables `name_1` ..
//! `name_n` (value references `vr` .. `vr + n - 1`, each description followed by `, k = <k>`),
//! element `k` bound to `field[k - 1]`. From the entries the macro writes:
//! - `pub mod vr`: one `u32` constant per variable, named as the variable (so
//!   `vr::crank_x` is the value reference of `crank_x`; an array: one `&[u32]`, so
//!   `vr::name[k - 1]` is that of `name_k`);
//! - `pub const VARIABLES: &[Variable]`: the table the glue, `cargo xtask md-draft` and the
//!   modelDescription check read; each `key [= value]` calls the [`Variable`] builder of that
//!   name (`unit`, `display`, `tunable`, `min`, `max`, ...);
//! - `impl Default for P`: the declared start values, bound onto the blank `P`
//!   ([`declared`], [`crate::blank`]), or onto `base()` with the form `parameters -> P = base`
//!   (for fields that are not FMU parameters). The start values and ranges are written here
//!   only: the parameter struct derives no `Default` of its own, its physics sub-structs take
//!   theirs from it, and a hand-written `validate()` keeps only rules across parameters (the
//!   glue refuses a value outside a declared range, or not an item of a mode, at the
//!   `fmi2Set*` call, and checks the start values again at fmi2ExitInitializationMode);
//! - `pub fn bind_parameters(&Values, &mut P)`, `pub fn read_parameters(&Values) ->
//!   Result<P, Vec<String>>` (from `P::default()`) and `pub fn read_inputs(&Values) ->
//!   Result<I, Vec<String>>` (from `I::default()`): write each bound variable's current
//!   value into its field through [`Bind`], collecting one message per value that does not
//!   fit (`"name = value is invalid: why"`). Variables without `=>` are declared but not
//!   bound (the model reads them by value reference).
//!
//! Adding a parameter is one line here (plus the field it binds to), then
//! `cargo xtask md-draft <model> --write` for the XML (the committed files are exactly the
//! draft); the modelDescription check of each model crate fails until the XML agrees.

use crate::variables::{Values, Variable};

/// Conversion of a variable's FMI value into the Rust field it is bound to.
///
/// `Real -> f64`, `Integer -> i32`, `Boolean -> bool` and `String -> String` are the identity,
/// an Integer `0`/`1` binds to a `bool`, and [`modes!`](macro@crate::modes) writes the impl of a
/// mode enum (the error is the reason, e.g. `"allowed 0 (off), 1 (on)"`; the macro adds the
/// name and the value).
pub trait Bind<T>: Sized {
    fn bind(value: T) -> Result<Self, String>;
}

impl Bind<f64> for f64 {
    #[inline]
    fn bind(value: f64) -> Result<Self, String> {
        Ok(value)
    }
}

impl Bind<i32> for i32 {
    #[inline]
    fn bind(value: i32) -> Result<Self, String> {
        Ok(value)
    }
}

impl Bind<bool> for bool {
    #[inline]
    fn bind(value: bool) -> Result<Self, String> {
        Ok(value)
    }
}

/// An Integer switch `0`/`1` bound to a `bool`.
impl Bind<i32> for bool {
    fn bind(value: i32) -> Result<Self, String> {
        match value {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err("allowed 0 (off), 1 (on)".into()),
        }
    }
}

impl Bind<&str> for String {
    fn bind(value: &str) -> Result<Self, String> {
        Ok(value.to_string())
    }
}

/// The description from doc-comment text: the doc lines joined (each starts with the space
/// after `///`), without the leading space.
pub const fn doc_text(s: &'static str) -> &'static str {
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() && b[i] == b' ' {
        i += 1;
    }
    match core::str::from_utf8(b.split_at(i).1) {
        Ok(t) => t,
        Err(_) => s,
    }
}

/// The number of variables in `pieces` (for [`flatten`]).
pub const fn table_len(pieces: &[&[Variable]]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < pieces.len() {
        n += pieces[i].len();
        i += 1;
    }
    n
}

/// The variables of `pieces` (one per declaration: one variable, or the elements of an array)
/// in order, as one table of length `N` (= [`table_len`]`(pieces)`).
pub const fn flatten<const N: usize>(pieces: &[&[Variable]]) -> [Variable; N] {
    let mut out = [Variable::output(0, "", crate::VarType::Real, "", ""); N];
    let mut n = 0;
    let mut i = 0;
    while i < pieces.len() {
        let mut j = 0;
        while j < pieces[i].len() {
            out[n] = pieces[i][j];
            n += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(n == N, "flatten: N is not the table length");
    out
}

/// The declared start values bound onto `base` (the blank value, [`crate::blank`], or the
/// model's own base): what the `Default` that [`fmu_variables!`](crate::fmu_variables)
/// writes for the parameter struct returns. Panics, naming the values, if a declared start value does not bind (a
/// declaration error every model crate's tests catch: they all build the defaults).
pub fn declared<P>(vars: &[Variable], bind: fn(&Values, &mut P) -> Result<(), Vec<String>>, mut p: P) -> P {
    if let Err(e) = bind(&Values::from_variables(vars), &mut p) {
        panic!("the declared start values do not bind: {}", e.join("; "));
    }
    p
}

/// Declare an FMU's variables once; see the [module documentation](crate::declare).
#[macro_export]
macro_rules! fmu_variables {
    (
        parameters -> $pty:ty $(= $base:path)? {
            $( $(#[doc = $pdoc:literal])* $pvr:literal $pname:ident $([ $($pk:literal)+ ])? : $pt:ident = $pstart:expr
               $(, $pkey:ident $(= $pval:expr)?)* $(=> $($pfield:ident).+ $([$pidx:literal])?)? ; )*
        }
        inputs -> $ity:ty {
            $( $(#[doc = $idoc:literal])* $ivr:literal $iname:ident $([ $($ik:literal)+ ])? : $it:ident = $istart:expr
               $(, $ikey:ident $(= $ival:expr)?)* $(=> $($ifield:ident).+ $([$iidx:literal])?)? ; )*
        }
        outputs {
            $( $(#[doc = $odoc:literal])* $ovr:literal $oname:ident : $ot:ident
               $(, $okey:ident $(= $oval:expr)?)* ; )*
        }
    ) => {
        /// Value references, one constant per variable, named as the variable (an array
        /// declaration: one slice, element `k` of the list at index `k - 1`).
        #[allow(non_upper_case_globals)]
        pub mod vr {
            $( $crate::__fmu_vr!([$($pdoc),*] $pname $pvr [$($($pk)+)?]); )*
            $( $crate::__fmu_vr!([$($idoc),*] $iname $ivr [$($($ik)+)?]); )*
            $( $(#[doc = $odoc])* pub const $oname: u32 = $ovr; )*
        }

        /// Every variable: parameters, inputs, outputs (the modelDescription's order).
        pub const VARIABLES: &[$crate::Variable] = {
            const PIECES: &[&[$crate::Variable]] = &[
                $( $crate::__fmu_piece!(parameter $pvr $pname $pt ($pstart) [$($($pk)+)?]
                    ($crate::declare::doc_text(concat!($($pdoc),*))) { $(.$pkey($($pval)?))* }), )*
                $( $crate::__fmu_piece!(input $ivr $iname $it ($istart) [$($($ik)+)?]
                    ($crate::declare::doc_text(concat!($($idoc),*))) { $(.$ikey($($ival)?))* }), )*
                $( &[$crate::Variable::output(
                    $ovr, stringify!($oname), $crate::VarType::$ot, "",
                    $crate::declare::doc_text(concat!($($odoc),*)),
                ) $(.$okey($($oval)?))*], )*
            ];
            const N: usize = $crate::declare::table_len(PIECES);
            const TABLE: [$crate::Variable; N] = $crate::declare::flatten::<N>(PIECES);
            &TABLE
        };

        /// Write the parameters' current values into their fields of `p` (see
        /// `fmi2_export::declare`); one message per value that does not fit.
        #[allow(unused_mut, unused_variables)]
        pub fn bind_parameters(values: &$crate::Values, p: &mut $pty) -> ::std::result::Result<(), ::std::vec::Vec<::std::string::String>> {
            let mut errors = ::std::vec::Vec::new();
            $( $crate::__fmu_bind!(p, values, errors, $pt, $pvr, $pname, [$($($pk)+)?]; $($($pfield).+ $([$pidx])?)?); )*
            if errors.is_empty() { Ok(()) } else { Err(errors) }
        }

        /// The parameters' current values, bound to their fields (see `fmi2_export::declare`).
        pub fn read_parameters(values: &$crate::Values) -> ::std::result::Result<$pty, ::std::vec::Vec<::std::string::String>> {
            let mut p = <$pty as ::std::default::Default>::default();
            bind_parameters(values, &mut p)?;
            Ok(p)
        }

        impl ::std::default::Default for $pty {
            /// The declared start values (`fmi2_export::declare::declared`).
            fn default() -> Self {
                $crate::declare::declared(VARIABLES, bind_parameters, $crate::__fmu_base!($pty $(, $base)?))
            }
        }

        /// The inputs' current values, bound to their fields (see `fmi2_export::declare`).
        #[allow(unused_mut, unused_variables)]
        #[inline]
        pub fn read_inputs(values: &$crate::Values) -> ::std::result::Result<$ity, ::std::vec::Vec<::std::string::String>> {
            let mut p = <$ity as ::std::default::Default>::default();
            let mut errors = ::std::vec::Vec::new();
            $( $crate::__fmu_bind!(p, values, errors, $it, $ivr, $iname, [$($($ik)+)?]; $($($ifield).+ $([$iidx])?)?); )*
            if errors.is_empty() { Ok(p) } else { Err(errors) }
        }
    };
}

/// The value the declared start values are bound onto: `base()`, else the blank value.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_base {
    ($pty:ty) => {
        $crate::blank::blank::<$pty>().unwrap_or_else(|e| panic!("{e}"))
    };
    ($pty:ty, $base:path) => {
        $base()
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_vr {
    ([$($doc:literal),*] $name:ident $vr:literal []) => {
        $(#[doc = $doc])* pub const $name: u32 = $vr;
    };
    ([$($doc:literal),*] $name:ident $vr:literal [$($k:literal)+]) => {
        $(#[doc = $doc])* pub const $name: &[u32] = &[$($vr + $k - 1),+];
    };
}

/// The variables of one parameter or input declaration: one, or one per element of an array
/// (`name_k`, value reference `vr + k - 1`, the description followed by `, k = <k>`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_piece {
    ($ctor:ident $vr:literal $name:ident $t:ident ($start:expr) [] ($desc:expr) $chain:tt) => {
        &[$crate::__fmu_one!($ctor ($vr) (stringify!($name)) $t ($start) ($crate::__fmu_desc!($t, $desc)) $chain)]
    };
    ($ctor:ident $vr:literal $name:ident $t:ident ($start:expr) [$($k:literal)+] ($desc:expr) $chain:tt) => {
        &[$(
            $crate::__fmu_one!($ctor ($vr + $k - 1) (concat!(stringify!($name), "_", $k)) $t ($start)
                ($crate::const_concat!($crate::__fmu_desc!($t, $desc), ", k = ", stringify!($k))) $chain)
        ),+]
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_one {
    ($ctor:ident ($vr:expr) ($name:expr) $t:ident ($start:expr) ($desc:expr) { $($chain:tt)* }) => {
        $crate::__fmu_typed!($t, $crate::Variable::$ctor($vr, $name, $crate::__fmu_start!($t, $start), "", $desc)) $($chain)*
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_start {
    (Real, $e:expr) => { $crate::Start::Real($e) };
    (Integer, $e:expr) => { $crate::Start::Integer($e) };
    (Boolean, $e:expr) => { $crate::Start::Boolean($e) };
    (String, $e:expr) => { $crate::Start::String($e) };
    ($mode:ident, $e:expr) => { $crate::Start::Integer($e as i32) };
}

/// `$mode` for a parameter whose type is a [`modes!`](macro@crate::modes) enum, `$plain` for the
/// FMI types (only the chosen expression is expanded).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_if_mode {
    (Real, $mode:expr, $plain:expr) => { $plain };
    (Integer, $mode:expr, $plain:expr) => { $plain };
    (Boolean, $mode:expr, $plain:expr) => { $plain };
    (String, $mode:expr, $plain:expr) => { $plain };
    ($t:ident, $mode:expr, $plain:expr) => { $mode };
}

/// A mode parameter gets the items (and the range they span); the others are as declared.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_typed {
    ($t:ident, $v:expr) => { $crate::__fmu_if_mode!($t, $v.modes(<$t as $crate::Modes>::ITEMS), $v) };
}

/// A mode parameter's description ends with its items (`"Control law: 1 pid (...), ..."`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_desc {
    ($t:ident, $d:expr) => { $crate::__fmu_if_mode!($t, $crate::const_concat!($d, ": ", <$t as $crate::Modes>::TEXT), $d) };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_get {
    (Real, $v:ident, $vr:expr) => { $v.real($vr) };
    (Boolean, $v:ident, $vr:expr) => { $v.boolean($vr) };
    (String, $v:ident, $vr:expr) => { $v.string($vr) };
    ($integer_or_mode:ident, $v:ident, $vr:expr) => { $v.integer($vr) };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_bind {
    ($p:ident, $v:ident, $errors:ident, $t:ident, $vr:expr, $name:ident, [$($k:literal)*]; ) => {};
    ($p:ident, $v:ident, $errors:ident, $t:ident, $vr:expr, $name:ident, []; $($field:ident).+ $([$idx:literal])?) => {
        $crate::__fmu_bind_one!($p, $v, $errors, $t, $vr, stringify!($name); { $($field).+ } $([$idx])?);
    };
    ($p:ident, $v:ident, $errors:ident, $t:ident, $vr:expr, $name:ident, [$($k:literal)+]; $($field:ident).+) => {
        $crate::__fmu_bind_each!($p, $v, $errors, $t, $vr, $name, { $($field).+ } $($k)+);
    };
}

/// Element `k` of an array declaration binds to `field[k - 1]`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_bind_each {
    ($p:ident, $v:ident, $errors:ident, $t:ident, $vr:expr, $name:ident, $path:tt $($k:literal)+) => {
        $( $crate::__fmu_bind_one!($p, $v, $errors, $t, $vr + $k - 1, concat!(stringify!($name), "_", $k); $path [$k - 1]); )+
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_bind_one {
    ($p:ident, $v:ident, $errors:ident, $t:ident, $vr:expr, $name:expr; { $($field:ident).+ } $([$idx:expr])?) => {
        let raw = $crate::__fmu_get!($t, $v, $vr);
        match $crate::declare::Bind::bind(raw) {
            Ok(x) => $p.$($field).+ $([$idx])? = x,
            Err(why) => $errors.push($crate::check::invalid($name, raw, "", &why)),
        }
    };
}

#[cfg(test)]
#[allow(dead_code)]
mod tests {
    use crate::{Causality, Start, Values, VarType, Variability};
    use serde::Deserialize;

    crate::modes! {
        #[derive(Deserialize)]
        pub enum Mode {
            /// Resting
            Off = 0 => "off",
            /// Running
            On = 1 => "on",
        }
    }
    #[derive(Deserialize)]
    pub struct Inner {
        pub gain: f64,
    }
    #[derive(Deserialize)]
    pub struct P {
        pub inner: Inner,
        pub mode: Mode,
        pub flag: bool,
        pub label: String,
        pub nodes: [f64; 3],
    }
    #[derive(Default)]
    pub struct I {
        pub u: f64,
        pub pair: [f64; 2],
    }

    crate::fmu_variables! {
        parameters -> P {
            /// A gain
            /// on two lines
            0 gain: Real = 2.5, unit = "N.m" => inner.gain;
            /// A mode
            1 mode: Mode = Mode::On, tunable => mode;
            2 flag: Boolean = true => flag;
            /// Not bound: read by value reference
            3 spare: Real = 1.0, unit = "rad", display = "deg";
            4 label: String = "x" => label;
            /// A node value
            5 node[1 2 3]: Real = 0.5, min = 0.0, max = 1.0 => nodes;
        }
        inputs -> I {
            /// The input
            10 u: Real = 0.5, unit = "m" => u;
            11 second: Real = -1.0 => pair[1];
        }
        outputs {
            /// The output
            20 y: Real, unit = "m";
            21 count: Integer;
        }
    }

    #[test]
    fn the_table_holds_every_declaration() {
        assert_eq!((vr::gain, vr::mode, vr::u, vr::y, vr::count), (0, 1, 10, 20, 21));
        assert_eq!(vr::node, &[5, 6, 7]);
        assert_eq!(VARIABLES.len(), 12);
        let g = &VARIABLES[0];
        assert_eq!((g.name, g.vr, g.ty, g.unit, g.start), ("gain", 0, VarType::Real, "N.m", Start::Real(2.5)));
        assert_eq!(g.description, "A gain on two lines");
        assert_eq!((g.causality, g.variability), (Causality::Parameter, Variability::Fixed));
        let m = &VARIABLES[1];
        assert_eq!((m.ty, m.start, m.variability), (VarType::Integer, Start::Integer(1), Variability::Tunable));
        assert_eq!((m.min, m.max, m.items.len(), m.enumeration), (0.0, 1.0, 2, false));
        assert_eq!(m.description, "A mode: 0 off (Resting), 1 on (Running)");
        assert_eq!((VARIABLES[3].display_unit, VARIABLES[3].description), ("deg", "Not bound: read by value reference"));
        assert_eq!(VARIABLES[2].description, "");
        let n = &VARIABLES[6];
        assert_eq!((n.name, n.vr, n.start, n.min, n.max), ("node_2", 6, Start::Real(0.5), 0.0, 1.0));
        assert_eq!(n.description, "A node value, k = 2");
        let u = &VARIABLES[8];
        assert_eq!((u.causality, u.variability, u.start), (Causality::Input, Variability::Continuous, Start::Real(0.5)));
        let c = &VARIABLES[11];
        assert_eq!((c.causality, c.variability, c.ty, c.start), (Causality::Output, Variability::Discrete, VarType::Integer, Start::None));
        crate::md::check_variable_table(VARIABLES).unwrap();
    }

    #[test]
    fn defaults_are_the_declared_start_values() {
        let p = P::default();
        assert_eq!((p.inner.gain, p.mode, p.flag, p.label.as_str(), p.nodes), (2.5, Mode::On, true, "x", [0.5; 3]));
    }

    #[test]
    fn values_bind_to_their_fields_and_bad_ones_are_named() {
        let mut v = Values::from_variables(VARIABLES);
        let p = read_parameters(&v).unwrap();
        assert_eq!((p.inner.gain, p.mode, p.flag, p.label.as_str()), (2.5, Mode::On, true, "x"));
        let i = read_inputs(&v).unwrap();
        assert_eq!((i.u, i.pair), (0.5, [0.0, -1.0]));
        v.set_real(vr::node[2], 0.25);
        assert_eq!(read_parameters(&v).unwrap().nodes, [0.5, 0.5, 0.25]);
        v.set_integer(vr::mode, 7);
        v.set_real(vr::gain, 1e300);
        let e = read_parameters(&v).err().unwrap();
        assert_eq!(e, vec!["mode = 7 is invalid: allowed 0 (off), 1 (on)".to_string()]);
        assert_eq!(<bool as crate::declare::Bind<i32>>::bind(2).unwrap_err(), "allowed 0 (off), 1 (on)");
    }
}
