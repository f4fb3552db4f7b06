//! Serde for optional fields: `null`/value in JSON, a bounded sequence `T[<=1]` in CDR.
//!
//! ROS 2 messages have no optional fields; the idiom is a sequence of at most one element, which
//! is what CDR carries here. Human-readable formats (JSON) keep the natural `null` or value.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Serializes `Option<T>` as `T[<=1]` for binary formats, as `null`/value otherwise.
pub fn serialize<S: Serializer, T: Serialize>(value: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
    if s.is_human_readable() {
        value.serialize(s)
    } else {
        let slice: &[T] = match value {
            Some(v) => std::slice::from_ref(v),
            None => &[],
        };
        slice.serialize(s)
    }
}

/// Reads what [`serialize`] writes; a CDR sequence longer than one element is an error.
pub fn deserialize<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    if d.is_human_readable() {
        Option::<T>::deserialize(d)
    } else {
        let v = Vec::<T>::deserialize(d)?;
        if v.len() > 1 {
            return Err(D::Error::invalid_length(
                v.len(),
                &"a sequence of at most 1 element",
            ));
        }
        Ok(v.into_iter().next())
    }
}
