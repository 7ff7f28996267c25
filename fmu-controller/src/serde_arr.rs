//! Serde support for fixed-size arrays longer than serde's built-in 32 elements.
//!
//! Used as `#[serde(with = "crate::serde_arr")]` on rule and membership tables so the model
//! stays fixed-size (no allocation while stepping) yet serialises for FMU state
//! save/restore. Deserialising allocates once, which is outside the stepping path.

use serde::{de::Error, Deserialize, Deserializer, Serialize, Serializer};

pub fn serialize<S, T, const N: usize>(a: &[T; N], s: S) -> Result<S::Ok, S::Error>
where
    S: Serializer,
    T: Serialize,
{
    s.collect_seq(a.iter())
}

pub fn deserialize<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de> + Copy + Default,
{
    let v: Vec<T> = Vec::deserialize(d)?;
    if v.len() != N {
        return Err(D::Error::custom(format!("expected {N} elements, got {}", v.len())));
    }
    let mut a = [T::default(); N];
    a.copy_from_slice(&v);
    Ok(a)
}
