//! [`blank`]: the value of a parameter struct before its declared start values are bound.
//!
//! [`fmu_variables!`](crate::fmu_variables) derives a model's parameter defaults from the
//! declarations alone: `Default` of the parameter struct binds every declared start value onto
//! `blank()`, so no number is written twice. The blank value of any `Deserialize` type is
//! read from a deserializer that answers every number with 0, every `bool` with `false`,
//! every string with `""`, every option with `None`, every sequence with its declared length
//! (0 for a `Vec`) of blank elements, every struct with its fields blank and every enum with
//! its first variant (blank fields). A field that is not an FMU parameter therefore starts
//! blank; a struct that needs another value there sets it after binding.

use serde::de::{self, DeserializeOwned, DeserializeSeed, IntoDeserializer, Visitor};
use serde::forward_to_deserialize_any;

/// The blank value of `T` (see the module documentation). Fails only for types that
/// deserialize through `deserialize_any` (self-describing formats), which no parameter struct
/// of this project does.
pub fn blank<T: DeserializeOwned>() -> Result<T, String> {
    T::deserialize(Blank).map_err(|e| format!("no blank value for {}: {e}", std::any::type_name::<T>()))
}

#[derive(Debug)]
pub struct Error(String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for Error {}
impl de::Error for Error {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

#[derive(Clone, Copy)]
struct Blank;

impl<'de> IntoDeserializer<'de, Error> for Blank {
    type Deserializer = Blank;
    fn into_deserializer(self) -> Blank {
        self
    }
}

type Seq = de::value::SeqDeserializer<std::iter::RepeatN<Blank>, Error>;

fn seq(len: usize) -> Seq {
    de::value::SeqDeserializer::new(std::iter::repeat_n(Blank, len))
}

impl<'de> de::Deserializer<'de> for Blank {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Error> {
        Err(Error("a self-describing type has no blank value".into()))
    }
    fn deserialize_bool<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_bool(false)
    }
    fn deserialize_i8<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_i64(0)
    }
    fn deserialize_i16<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_i64(0)
    }
    fn deserialize_i32<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_i64(0)
    }
    fn deserialize_i64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_i64(0)
    }
    fn deserialize_u8<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_u64(0)
    }
    fn deserialize_u16<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_u64(0)
    }
    fn deserialize_u32<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_u64(0)
    }
    fn deserialize_u64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_u64(0)
    }
    fn deserialize_f32<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_f64(0.0)
    }
    fn deserialize_f64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_f64(0.0)
    }
    fn deserialize_str<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_str("")
    }
    fn deserialize_string<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_str("")
    }
    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_none()
    }
    fn deserialize_unit<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_unit()
    }
    fn deserialize_unit_struct<V: Visitor<'de>>(self, _: &'static str, v: V) -> Result<V::Value, Error> {
        v.visit_unit()
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(self, _: &'static str, v: V) -> Result<V::Value, Error> {
        v.visit_newtype_struct(self)
    }
    fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
        v.visit_seq(seq(0))
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, Error> {
        v.visit_seq(seq(len))
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(self, _: &'static str, len: usize, v: V) -> Result<V::Value, Error> {
        v.visit_seq(seq(len))
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, Error> {
        v.visit_map(de::value::MapDeserializer::new(fields.iter().map(|f| (*f, Blank))))
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, Error> {
        let first = variants.first().ok_or_else(|| Error("an enum without variants has no blank value".into()))?;
        v.visit_enum(FirstVariant(first))
    }
    forward_to_deserialize_any! { char bytes byte_buf map identifier ignored_any }
}

/// The first variant of an enum, its fields blank.
struct FirstVariant(&'static str);

impl<'de> de::EnumAccess<'de> for FirstVariant {
    type Error = Error;
    type Variant = Blank;
    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Blank), Error> {
        let name: de::value::StrDeserializer<'_, Error> = self.0.into_deserializer();
        Ok((seed.deserialize(name)?, Blank))
    }
}

impl<'de> de::VariantAccess<'de> for Blank {
    type Error = Error;
    fn unit_variant(self) -> Result<(), Error> {
        Ok(())
    }
    fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<S::Value, Error> {
        seed.deserialize(Blank)
    }
    fn tuple_variant<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, Error> {
        v.visit_seq(seq(len))
    }
    fn struct_variant<V: Visitor<'de>>(self, fields: &'static [&'static str], v: V) -> Result<V::Value, Error> {
        de::Deserializer::deserialize_struct(self, "", fields, v)
    }
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[allow(dead_code)]
    #[derive(Debug, PartialEq, Deserialize)]
    enum Shape {
        Circle(f64),
        Square { side: f64 },
    }

    #[derive(Debug, PartialEq, Deserialize)]
    struct Inner {
        a: f64,
        n: i32,
        on: bool,
    }

    #[derive(Debug, PartialEq, Deserialize)]
    struct P {
        inner: Inner,
        nodes: [f64; 3],
        label: String,
        shape: Shape,
        maybe: Option<u8>,
        list: Vec<f64>,
    }

    #[test]
    fn every_field_is_blank() {
        let p: P = super::blank().unwrap();
        assert_eq!(
            p,
            P {
                inner: Inner { a: 0.0, n: 0, on: false },
                nodes: [0.0; 3],
                label: String::new(),
                shape: Shape::Circle(0.0),
                maybe: None,
                list: vec![],
            }
        );
        assert!(super::blank::<serde_json_like::Any>().err().unwrap().contains("self-describing"));
    }

    mod serde_json_like {
        /// A type that asks for `deserialize_any`.
        pub struct Any;
        impl<'de> serde::Deserialize<'de> for Any {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl serde::de::Visitor<'_> for V {
                    type Value = Any;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str("anything")
                    }
                }
                d.deserialize_any(V)
            }
        }
    }
}
