//! Named values of an Integer parameter: [`modes!`](macro@crate::modes) declares a mode enum and
//! its items once.
//!
//! ```
//! fmi2_export::modes! {
//!     /// `law` values.
//!     pub enum Law {
//!         /// PID, eq. 3.1
//!         Pid = 1 => "pid",
//!         /// PD-like fuzzy, Table 4.4
//!         Mamdani = 2 => "mamdani",
//!     }
//! }
//! use fmi2_export::{Bind, Modes};
//! assert_eq!(Law::ITEMS[1].name, "mamdani");
//! assert_eq!(Law::TEXT, "1 pid (PID, eq. 3.1), 2 mamdani (PD-like fuzzy, Table 4.4)");
//! assert_eq!(Law::bind(2), Ok(Law::Mamdani));
//! assert_eq!(Law::bind(7).unwrap_err(), "allowed 1 (pid), 2 (mamdani)");
//! assert_eq!((Law::Mamdani.value(), Law::Mamdani.name()), (2, "mamdani"));
//! ```
//!
//! Each item is `Variant = value => "name"` after its doc comment (required: it is the item's
//! description). The enum has no `Default` of its own: a parameter's default is its declared
//! start value. The macro writes the enum (`Clone, Copy, Debug, PartialEq, Eq`, the value as
//! its discriminant; attributes before `enum`, such as serde derives, are kept), its
//! [`Modes`] impl (the items table and their text) and `Bind<i32>` (a value outside the items
//! is refused with a message listing them).
//!
//! A parameter declared with the enum as its type in [`fmu_variables!`](crate::fmu_variables)
//! (`2 law: Law = Law::Mamdani => law;`) is an FMI Integer whose `min`/`max` are the smallest
//! and largest item, whose description ends with [`Modes::TEXT`], and whose items the
//! modelDescription lists in its `fescycle` vendor annotation ([`crate::md`]), so a master
//! may set it by name (`law = "mamdani"`). The glue refuses a value that is not an item at
//! `fmi2SetInteger` ([`Variable::integer_refusal`](crate::Variable::integer_refusal)). Integer, not Enumeration: libcosim 0.11 does not
//! list Enumeration variables, so a system setting `law` would lose it there.

/// One named value: an item of a mode parameter or of an Enumeration type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Item {
    pub name: &'static str,
    pub value: i32,
    /// What the value selects (one line; `""` for none).
    pub description: &'static str,
}

/// A mode enum declared with [`modes!`](macro@crate::modes).
pub trait Modes: Copy + 'static {
    /// The items in declaration order.
    const ITEMS: &'static [Item];
    /// `"1 pid (PID, eq. 3.1), 2 mamdani (...)"`: the items as a description reads them.
    const TEXT: &'static str;
    /// The FMI value of this mode.
    fn value(self) -> i32;
    /// The item name of this mode.
    fn name(self) -> &'static str {
        let v = self.value();
        Self::ITEMS.iter().find(|i| i.value == v).map_or("", |i| i.name)
    }
}

/// `"allowed 1 (pid), 2 (mamdani)"`: the reason a value outside `items` is refused.
pub fn allowed(items: &[Item]) -> String {
    let list: Vec<String> = items.iter().map(|i| format!("{} ({})", i.value, i.name)).collect();
    format!("allowed {}", list.join(", "))
}

/// The total length of `parts` (for [`join`]).
pub const fn joined_len(parts: &[&str]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < parts.len() {
        n += parts[i].len();
        i += 1;
    }
    n
}

/// `parts` joined, as the bytes of a string of length `N` (= [`joined_len`]`(parts)`); used
/// through [`const_concat!`](crate::const_concat) to build a `&'static str` at compile time.
pub const fn join<const N: usize>(parts: &[&str]) -> [u8; N] {
    let mut out = [0u8; N];
    let mut n = 0;
    let mut i = 0;
    while i < parts.len() {
        let b = parts[i].as_bytes();
        let mut j = 0;
        while j < b.len() {
            out[n] = b[j];
            n += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(n == N, "join: N is not the joined length");
    out
}

/// `s` without its first `n` bytes (the leading separator of a joined list).
pub const fn skip(s: &'static str, n: usize) -> &'static str {
    if s.len() < n {
        return s;
    }
    match core::str::from_utf8(s.as_bytes().split_at(n).1) {
        Ok(t) => t,
        Err(_) => s,
    }
}

/// A `&'static str` joined at compile time from `&str` constant expressions.
#[doc(hidden)]
#[macro_export]
macro_rules! const_concat {
    ($($part:expr),* $(,)?) => {{
        const PARTS: &[&str] = &[$($part),*];
        const N: usize = $crate::modes::joined_len(PARTS);
        const BYTES: [u8; N] = $crate::modes::join::<N>(PARTS);
        match ::core::str::from_utf8(&BYTES) {
            Ok(s) => s,
            Err(_) => panic!("joined text is not UTF-8"),
        }
    }};
}

/// Declare a mode enum and its items once; see the [module documentation](mod@crate::modes).
#[macro_export]
macro_rules! modes {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[doc = $doc:literal])+ $variant:ident = $value:literal => $item:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis enum $name {
            $( $(#[doc = $doc])+ $variant = $value, )+
        }

        impl $crate::Modes for $name {
            const ITEMS: &'static [$crate::Item] = &[
                $( $crate::Item { name: $item, value: $value, description: $crate::declare::doc_text(concat!($($doc),+)) }, )+
            ];
            const TEXT: &'static str = $crate::modes::skip(
                $crate::const_concat!($( ", ", stringify!($value), " ", $item, " (", $crate::declare::doc_text(concat!($($doc),+)), ")" ),+),
                2,
            );
            #[inline]
            fn value(self) -> i32 {
                self as i32
            }
        }

        impl $crate::Bind<i32> for $name {
            fn bind(v: i32) -> ::std::result::Result<Self, ::std::string::String> {
                match v {
                    $( $value => Ok($name::$variant), )+
                    _ => Err($crate::modes::allowed(<$name as $crate::Modes>::ITEMS)),
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use crate::{Bind, Modes};

    crate::modes! {
        /// A test mode.
        enum Order {
            /// Classic Runge-Kutta,
            /// four stages
            Rk4 = 4 => "rk4",
            /// Dormand-Prince
            Dp5 = 5 => "dp5",
        }
    }

    #[test]
    fn items_text_and_binding_come_from_one_declaration() {
        assert_eq!(Order::ITEMS.len(), 2);
        assert_eq!(Order::ITEMS[0], crate::Item { name: "rk4", value: 4, description: "Classic Runge-Kutta, four stages" });
        assert_eq!(Order::TEXT, "4 rk4 (Classic Runge-Kutta, four stages), 5 dp5 (Dormand-Prince)");
        assert_eq!((Order::bind(4), Order::bind(5)), (Ok(Order::Rk4), Ok(Order::Dp5)));
        assert_eq!(Order::bind(3).unwrap_err(), "allowed 4 (rk4), 5 (dp5)");
        assert_eq!((Order::Dp5.value(), Order::Dp5.name(), Order::Rk4 as i32), (5, "dp5", 4));
    }

    #[test]
    fn compile_time_joining() {
        const S: &str = crate::const_concat!("ab", "", "cd");
        assert_eq!(S, "abcd");
        assert_eq!(super::skip(", x", 2), "x");
        assert_eq!(super::skip("", 2), "");
    }
}
