//! TOML files people write (scenario, experiment and parameter files): where each value was
//! written ([`Source`]: a byte span as the file's line, the table header in force and the key,
//! including for serde's own errors), tables that keep their order ([`Ordered`]), and the keys a
//! file's shape accepts ([`keys`]), for checking documentation against the parser; [`TomlFile`]
//! is how a scenario or an experiment file is read.

use crate::error::{Error, Location, Result};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::cell::RefCell;
use std::marker::PhantomData;
use std::path::Path;
use toml::Spanned;

/// `[parameters.<instance>]` in a scenario or experiment file: variable name -> value, in order.
pub type ParameterTable = Ordered<Spanned<String>, Spanned<toml::Value>>;

/// A table whose entries keep their order in the file.
pub struct Ordered<K, V>(pub Vec<(K, V)>);

impl<'de, K: Deserialize<'de>, V: Deserialize<'de>> Deserialize<'de> for Ordered<K, V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Vis<K, V>(PhantomData<(K, V)>);
        impl<'de, K: Deserialize<'de>, V: Deserialize<'de>> Visitor<'de> for Vis<K, V> {
            type Value = Ordered<K, V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> std::result::Result<Self::Value, A::Error> {
                let mut v = Vec::new();
                while let Some(e) = m.next_entry()? {
                    v.push(e);
                }
                Ok(Ordered(v))
            }
        }
        d.deserialize_map(Vis(PhantomData))
    }
}

/// A file people write in TOML (a scenario, an experiment): its raw shape, read by serde
/// with spans, and the checked value `build` makes of it, naming where each bad value was
/// written through the [`Source`]. `from_file` and `from_str` are the two ways in.
pub trait TomlFile: Sized {
    /// The file's shape as serde reads it (keys checked, values spanned).
    type Raw: de::DeserializeOwned;
    /// The file's kind in an I/O error: "read the scenario file".
    const READ: &'static str;

    /// The checked value of a file's raw shape.
    fn build(src: &Source, raw: Self::Raw) -> Result<Self>;

    /// Read and check the file `path`.
    fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, Self::READ, e))?;
        Self::from_str(&text, path)
    }

    /// Parse and check `text`, the contents of the file `path` (which names it in messages
    /// and anchors relative file names): a TOML error names the line and the key.
    fn from_str(text: &str, path: &Path) -> Result<Self> {
        let src = Source::new(path, text);
        let raw = src.parse()?;
        Self::build(&src, raw)
    }
}

/// The text of a TOML file, for turning byte spans into lines and keys.
pub struct Source<'a> {
    pub file: &'a Path,
    pub text: &'a str,
    /// Where each line starts, found once (on the first location asked for), so that every
    /// location is a binary search: naming each of 1e5 entries costs no rescans of the text.
    lines: std::cell::OnceCell<crate::error::Lines>,
}

impl<'a> Source<'a> {
    pub fn new(file: &'a Path, text: &'a str) -> Source<'a> {
        Source { file, text, lines: std::cell::OnceCell::new() }
    }

    /// The 1-based line of byte `offset`.
    pub fn line_of(&self, offset: usize) -> usize {
        self.lines.get_or_init(|| crate::error::Lines::new(self.text)).line_of(offset)
    }

    /// The text parsed into `T`; a TOML or shape error names the line and the key
    /// ([`Source::toml_error`]).
    pub fn parse<T: de::DeserializeOwned>(&self) -> Result<T> {
        toml::from_str(self.text).map_err(|e| self.toml_error(&e))
    }

    /// Where `s` was written, as `key`.
    pub fn at<T>(&self, s: &Spanned<T>, key: impl Into<String>) -> Location {
        Location { file: self.file.to_path_buf(), line: self.line_of(s.span().start), key: key.into() }
    }

    /// An error about the value `s`, written as `key`.
    pub fn err<T>(&self, s: &Spanned<T>, key: impl Into<String>, message: impl std::fmt::Display) -> Error {
        Error::Invalid { at: self.at(s, key), message: message.to_string() }
    }

    /// An error at the line of the `[table]` header (or of the first key `table.x = ...`
    /// written with dots), for what a whole table gets wrong.
    pub fn err_table(&self, table: &str, key: impl Into<String>, message: impl std::fmt::Display) -> Error {
        let line = self
            .text
            .lines()
            .position(|l| {
                let t = l.trim_start();
                t.starts_with(&format!("[{table}")) || t.starts_with(&format!("{table}."))
            })
            .map(|i| i + 1)
            .unwrap_or(0);
        Error::Invalid { at: Location { file: self.file.to_path_buf(), line, key: key.into() }, message: message.to_string() }
    }

    /// An error about the whole file (no line).
    pub fn err_file(&self, key: impl Into<String>, message: impl std::fmt::Display) -> Error {
        Error::Invalid { at: Location { file: self.file.to_path_buf(), line: 0, key: key.into() }, message: message.to_string() }
    }

    /// The table header (`simulation`, `connections[2]`, `parameters.bike`) in force at
    /// `offset`: the last `[...]` line before it, with array-of-tables entries numbered.
    pub fn table_at(&self, offset: usize) -> String {
        let o = offset.min(self.text.len());
        let mut header = String::new();
        let mut counts: Vec<(String, usize)> = Vec::new();
        let mut pos = 0;
        for line in self.text.split_inclusive('\n') {
            if pos > o {
                break;
            }
            let t = line.trim();
            if let Some(inner) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
                let name = inner.trim().to_string();
                let n = match counts.iter_mut().find(|c| c.0 == name) {
                    Some(c) => {
                        c.1 += 1;
                        c.1
                    }
                    None => {
                        counts.push((name.clone(), 0));
                        0
                    }
                };
                header = format!("{name}[{n}]");
            } else if let Some(inner) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
                header = inner.trim().to_string();
            }
            pos += line.len();
        }
        header
    }

    /// A TOML error (syntax, or a value that does not fit the file's shape) at its line and
    /// key: its table, the key written before `=` on its line, and the field an unknown /
    /// missing field message names (`sweep.parameters."bike.crank_x".sstep`). An unknown
    /// field reads "unknown key: ...".
    pub fn toml_error(&self, e: &toml::de::Error) -> Error {
        let span = e.span().unwrap_or(0..0);
        let at = Location { file: self.file.to_path_buf(), line: self.line_of(span.start), key: String::new() };
        let line = self.text.lines().nth(at.line.saturating_sub(1)).unwrap_or("");
        let msg = e.message();
        let mut key = self.table_at(span.start);
        if !line.trim_start().starts_with('[') {
            if let Some((k, _)) = line.split_once('=') {
                key = join(&key, k.trim());
            }
        }
        if msg.starts_with("unknown field") || msg.starts_with("missing field") {
            let field = msg.split('`').nth(1).unwrap_or_default();
            if key != field && !key.ends_with(&format!(".{field}")) {
                key = join(&key, field);
            }
        }
        let message = if msg.starts_with("unknown field") { format!("unknown key: {msg}") } else { msg.to_string() };
        Error::Invalid { at: Location { key, ..at }, message }
    }
}

fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (false, true) => a.to_string(),
        (false, false) => format!("{a}.{b}"),
    }
}

// ----- the keys a shape accepts -----

/// Every key the TOML shape `T` accepts, dotted from the top (`simulation.step`,
/// `connections.from`): the serde field names of its structs, read from the type itself
/// (through a deserializer that offers every field once). A table of free keys
/// (`[instances]`, `[parameters.<instance>]`) is listed by its own name.
pub fn keys<T: de::DeserializeOwned>() -> Vec<String> {
    let out = RefCell::new(Vec::new());
    // The shape's own checks never fail on the values offered; the keys are what counts.
    let _ = T::deserialize(Keys { path: String::new(), out: &out });
    out.into_inner()
}

/// A deserializer that offers every field of each struct once, with a placeholder value.
struct Keys<'a> {
    path: String,
    out: &'a RefCell<Vec<String>>,
}

/// The fields toml's [`Spanned`] wraps a value in: not keys of the file.
const SPANNED_FIELD: &str = "$__serde_spanned_private_";

impl<'de> Deserializer<'de> for Keys<'_> {
    type Error = de::value::Error;

    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_str("")
    }
    fn deserialize_bool<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_bool(false)
    }
    fn deserialize_i64<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_i64(0)
    }
    fn deserialize_u64<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_u64(0)
    }
    fn deserialize_f64<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_f64(0.0)
    }
    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_some(self)
    }
    fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_seq(One(Some(self)))
    }
    fn deserialize_map<V: Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, Self::Error> {
        v.visit_map(Fields { fields: &[], next: 0, keys: self })
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        v: V,
    ) -> std::result::Result<V::Value, Self::Error> {
        v.visit_map(Fields { fields, next: 0, keys: self })
    }

    serde::forward_to_deserialize_any! {
        i8 i16 i32 i128 u8 u16 u32 u128 f32 char str string bytes byte_buf unit unit_struct
        newtype_struct tuple tuple_struct enum identifier ignored_any
    }
}

/// A sequence of one element.
struct One<'a>(Option<Keys<'a>>);

impl<'de> SeqAccess<'de> for One<'_> {
    type Error = de::value::Error;
    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> std::result::Result<Option<T::Value>, Self::Error> {
        self.0.take().map(|k| seed.deserialize(k)).transpose()
    }
}

/// A struct's fields, each offered once (recorded under the path), then its value.
struct Fields<'a> {
    fields: &'static [&'static str],
    next: usize,
    keys: Keys<'a>,
}

impl<'de> MapAccess<'de> for Fields<'_> {
    type Error = de::value::Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> std::result::Result<Option<K::Value>, Self::Error> {
        match self.fields.get(self.next) {
            Some(f) => seed.deserialize(de::value::BorrowedStrDeserializer::new(f)).map(Some),
            None => Ok(None),
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> std::result::Result<V::Value, Self::Error> {
        let field = self.fields[self.next];
        self.next += 1;
        let path = if field.starts_with(SPANNED_FIELD) {
            self.keys.path.clone()
        } else {
            let p = join(&self.keys.path, field);
            self.keys.out.borrow_mut().push(p.clone());
            p
        };
        seed.deserialize(Keys { path, out: self.keys.out })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(dead_code)]
    #[derive(Deserialize)]
    struct Shape {
        name: Option<Spanned<String>>,
        table: Spanned<Inner>,
        #[serde(default)]
        list: Vec<Spanned<Inner>>,
        free: Option<Ordered<Spanned<String>, Spanned<toml::Value>>>,
    }

    #[allow(dead_code)]
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        x: f64,
        n: Option<Spanned<i64>>,
        flags: Vec<bool>,
        any: toml::Value,
    }

    #[test]
    fn keys_come_from_the_shape() {
        assert_eq!(
            keys::<Shape>(),
            ["name", "table", "table.x", "table.n", "table.flags", "table.any", "list", "list.x", "list.n", "list.flags", "list.any", "free"]
        );
    }

    #[test]
    fn toml_errors_name_line_table_and_key() {
        let text = "a = 1\n[t]\nx = 1\n[[l]]\nx = 1\n[[l]]\ny = 2\n[u]\nz = { w = 1 }\n";
        let src = Source::new(Path::new("f.toml"), text);
        assert_eq!(src.table_at(text.find("y = 2").unwrap()), "l[1]");
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct X {
            x: i64,
        }
        #[derive(Deserialize)]
        #[allow(dead_code)]
        struct F {
            a: i64,
            t: X,
            l: Vec<X>,
            u: Ordered<String, X>,
        }
        let e = src.parse::<F>().err().unwrap().to_string();
        assert!(e.starts_with("f.toml:7: key `l[1].y`: unknown key: unknown field `y`"), "{e}");
        let e = Source::new(Path::new("f.toml"), &text.replace("y = 2", "x = 2")).parse::<F>().err().unwrap().to_string();
        assert!(e.starts_with("f.toml:9: key `u.z.w`: unknown key"), "{e}");
        let e = Source::new(Path::new("f.toml"), "a = 1\n[t]\n").parse::<F>().err().unwrap().to_string();
        assert!(e.starts_with("f.toml:2: key `t.x`: missing field `x`"), "{e}");
    }
}
