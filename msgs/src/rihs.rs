//! ROS 2 type-description hashes, `RIHS01_<sha256>` (REP 2011), computed from `.msg` text.
//!
//! rmw_zenoh puts this hash in every data key and subscribers match it exactly, so it must be the
//! hash `rosidl` computes at build time. The recipe, as `rosidl_generator_type_description` runs it:
//!
//! 1. Each message becomes a *type description*: its `type_name` (`pkg/msg/Name`) and its fields,
//!    each a `name` and a `type` of four members: `type_id` (the `FieldType.msg` constant, see
//!    [`type_id`]), `capacity` (array size or sequence bound, 0 when unbounded),
//!    `string_capacity` (bound of a `string<=N`, else 0) and `nested_type_name` (`pkg/msg/Name` of
//!    a nested message, else empty). Comments, constants and default values are left out.
//! 2. The hashed document is `{"type_description": <the type>, "referenced_type_descriptions":
//!    [<every type it nests, transitively, sorted by type_name, each once>]}`.
//! 3. It is written as Python's `json.dumps(..., separators=(", ", ": "), ensure_ascii=True)`
//!    would: keys in the order above, no trailing spaces, non-ASCII as `\uXXXX`.
//! 4. The hash is `RIHS01_` + the lowercase hex SHA-256 of that text.
//!
//! Spelling in `.msg` files: `char` is `uint8` and `byte` is `octet` (as `rosidl_adapter` maps
//! them), an unqualified nested type is of the same package except `Header`, which is
//! `std_msgs/Header`, and an empty message gets rosidl's placeholder field
//! `uint8 structure_needs_at_least_one_member`.
//!
//! [`TypeRegistry::tipoff`] holds every `tipoff_msgs` type with its dependency
//! `builtin_interfaces/msg/Time`; [`type_hash`] gives the hash of one [`Message`].

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::{self, Write as _};
use std::sync::OnceLock;

use sha2::{Digest, Sha256};

use crate::error::{Error, Result};
use crate::{
    FlightCard, LaunchAdvice, Message, MotorSelection, NodeStatus, TrajectoryPreview,
    TrajectorySample, TrajectorySummary, WindSample, WindSourceStatus,
};

/// The `type_id` constants of `type_description_interfaces/msg/FieldType`.
pub mod type_id {
    /// A nested message.
    pub const NESTED_TYPE: u8 = 1;
    /// `int8`.
    pub const INT8: u8 = 2;
    /// `uint8` (and `.msg` `char`).
    pub const UINT8: u8 = 3;
    /// `int16`.
    pub const INT16: u8 = 4;
    /// `uint16`.
    pub const UINT16: u8 = 5;
    /// `int32`.
    pub const INT32: u8 = 6;
    /// `uint32`.
    pub const UINT32: u8 = 7;
    /// `int64`.
    pub const INT64: u8 = 8;
    /// `uint64`.
    pub const UINT64: u8 = 9;
    /// `float32`.
    pub const FLOAT: u8 = 10;
    /// `float64`.
    pub const DOUBLE: u8 = 11;
    /// `bool`.
    pub const BOOLEAN: u8 = 15;
    /// `byte` (IDL `octet`).
    pub const BYTE: u8 = 16;
    /// `string`.
    pub const STRING: u8 = 17;
    /// `wstring`.
    pub const WSTRING: u8 = 18;
    /// `string<=N`.
    pub const BOUNDED_STRING: u8 = 21;
    /// `wstring<=N`.
    pub const BOUNDED_WSTRING: u8 = 22;
    /// Added to the element's id for a fixed-size array `T[N]`.
    pub const ARRAY_OFFSET: u8 = 48;
    /// Added for a bounded sequence `T[<=N]`.
    pub const BOUNDED_SEQUENCE_OFFSET: u8 = 96;
    /// Added for an unbounded sequence `T[]`.
    pub const UNBOUNDED_SEQUENCE_OFFSET: u8 = 144;
}

/// The version prefix of the hashes this module computes.
pub const RIHS01_PREFIX: &str = "RIHS01_";

/// `builtin_interfaces/msg/Time`, the one dependency of the `tipoff_msgs` types.
pub const BUILTIN_TIME_MSG: &str = "int32 sec\nuint32 nanosec\n";

/// The type of a field, as the type description has it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldType {
    /// One of [`type_id`], with the array/sequence offset added.
    pub type_id: u8,
    /// Array size or sequence bound; 0 for a scalar or an unbounded sequence.
    pub capacity: u64,
    /// Bound of a bounded string; 0 otherwise.
    pub string_capacity: u64,
    /// `pkg/msg/Name` of a nested type; empty otherwise.
    pub nested_type_name: String,
}

/// A field: name and type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldDescription {
    /// Field name, e.g. `speed_mps`.
    pub name: String,
    /// Its type.
    pub field_type: FieldType,
}

/// A message type: its full name and fields in `.msg` order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypeDescription {
    /// `pkg/msg/Name` (or `pkg/srv/Name_Request`, …).
    pub type_name: String,
    /// Fields in definition order.
    pub fields: Vec<FieldDescription>,
}

fn bad(type_name: &str, reason: impl Into<String>) -> Error {
    Error::TypeDescription {
        type_name: type_name.to_string(),
        reason: reason.into(),
    }
}

/// Splits `pkg/msg/Name` (or `pkg/srv/Name`) into its package and name.
fn split_type_name(type_name: &str) -> Result<(&str, &str, &str)> {
    let mut it = type_name.split('/');
    match (it.next(), it.next(), it.next(), it.next()) {
        (Some(pkg), Some(kind), Some(name), None)
            if !pkg.is_empty() && !name.is_empty() && (kind == "msg" || kind == "srv") =>
        {
            Ok((pkg, kind, name))
        }
        _ => Err(bad(type_name, "type name must read pkg/msg/Name")),
    }
}

/// The part of a line before its comment (a `#` outside quotes).
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '#') => return &line[..i],
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            _ => {}
        }
    }
    line
}

fn parse_bound(type_name: &str, line: &str, text: &str) -> Result<u64> {
    text.trim()
        .parse::<u64>()
        .ok()
        .filter(|n| *n > 0)
        .ok_or_else(|| bad(type_name, format!("bad bound {text:?} in line {line:?}")))
}

/// The [`FieldType`] of a `.msg` type spelling such as `float64`, `string<=8`, `Time[<=1]`.
fn parse_field_type(type_name: &str, package: &str, spelling: &str) -> Result<FieldType> {
    // Array or sequence suffix.
    let (base, offset, capacity) = match spelling.strip_suffix(']') {
        Some(head) => {
            let open = head
                .rfind('[')
                .ok_or_else(|| bad(type_name, format!("unbalanced ']' in {spelling:?}")))?;
            let (base, inner) = (&head[..open], &head[open + 1..]);
            if inner.is_empty() {
                (base, type_id::UNBOUNDED_SEQUENCE_OFFSET, 0)
            } else if let Some(bound) = inner.strip_prefix("<=") {
                (
                    base,
                    type_id::BOUNDED_SEQUENCE_OFFSET,
                    parse_bound(type_name, spelling, bound)?,
                )
            } else {
                (
                    base,
                    type_id::ARRAY_OFFSET,
                    parse_bound(type_name, spelling, inner)?,
                )
            }
        }
        None => (spelling, 0, 0),
    };
    let scalar = |id: u8| FieldType {
        type_id: id + offset,
        capacity,
        string_capacity: 0,
        nested_type_name: String::new(),
    };
    let id = match base {
        "bool" => type_id::BOOLEAN,
        "byte" => type_id::BYTE,
        "char" | "uint8" => type_id::UINT8,
        "int8" => type_id::INT8,
        "int16" => type_id::INT16,
        "uint16" => type_id::UINT16,
        "int32" => type_id::INT32,
        "uint32" => type_id::UINT32,
        "int64" => type_id::INT64,
        "uint64" => type_id::UINT64,
        "float32" => type_id::FLOAT,
        "float64" => type_id::DOUBLE,
        "string" => type_id::STRING,
        "wstring" => type_id::WSTRING,
        _ => {
            for (prefix, id) in [
                ("string<=", type_id::BOUNDED_STRING),
                ("wstring<=", type_id::BOUNDED_WSTRING),
            ] {
                if let Some(bound) = base.strip_prefix(prefix) {
                    return Ok(FieldType {
                        string_capacity: parse_bound(type_name, spelling, bound)?,
                        ..scalar(id)
                    });
                }
            }
            let nested = nested_type_name(type_name, package, base)?;
            return Ok(FieldType {
                nested_type_name: nested,
                ..scalar(type_id::NESTED_TYPE)
            });
        }
    };
    Ok(scalar(id))
}

/// `pkg/msg/Name` of a nested type spelled `pkg/Name`, `pkg/msg/Name` or `Name`.
fn nested_type_name(type_name: &str, package: &str, base: &str) -> Result<String> {
    let valid = |s: &str| {
        s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    let parts: Vec<&str> = base.split('/').collect();
    let full = match parts.as_slice() {
        ["Header"] => "std_msgs/msg/Header".to_string(),
        [name] => format!("{package}/msg/{name}"),
        [pkg, name] => format!("{pkg}/msg/{name}"),
        [pkg, "msg", name] => format!("{pkg}/msg/{name}"),
        _ => return Err(bad(type_name, format!("unknown field type {base:?}"))),
    };
    if full.split('/').all(valid) {
        Ok(full)
    } else {
        Err(bad(type_name, format!("unknown field type {base:?}")))
    }
}

fn valid_field_name(name: &str) -> bool {
    name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !name.contains("__")
        && !name.ends_with('_')
}

impl TypeDescription {
    /// Parses the fields of a `.msg` definition of type `type_name` (`pkg/msg/Name`). Constants
    /// (`TYPE NAME=value`) and default values are accepted and left out, as in the hash.
    pub fn from_msg(type_name: &str, definition: &str) -> Result<Self> {
        let (package, _, _) = split_type_name(type_name)?;
        let mut fields: Vec<FieldDescription> = Vec::new();
        for raw in definition.lines() {
            let line = strip_comment(raw).trim();
            if line.is_empty() {
                continue;
            }
            let (spelling, rest) = line
                .split_once(char::is_whitespace)
                .ok_or_else(|| bad(type_name, format!("line {line:?} has no field name")))?;
            let rest = rest.trim_start();
            let field_type = parse_field_type(type_name, package, spelling)?;
            if rest.contains('=') {
                // A constant: not part of the type description.
                continue;
            }
            let name = rest.split_whitespace().next().unwrap_or_default();
            if !valid_field_name(name) {
                return Err(bad(type_name, format!("bad field name {name:?}")));
            }
            if fields.iter().any(|f| f.name == name) {
                return Err(bad(type_name, format!("field {name:?} defined twice")));
            }
            fields.push(FieldDescription {
                name: name.to_string(),
                field_type,
            });
        }
        if fields.is_empty() {
            // rosidl gives every empty message this placeholder.
            fields.push(FieldDescription {
                name: "structure_needs_at_least_one_member".into(),
                field_type: FieldType {
                    type_id: type_id::UINT8,
                    capacity: 0,
                    string_capacity: 0,
                    nested_type_name: String::new(),
                },
            });
        }
        Ok(TypeDescription {
            type_name: type_name.to_string(),
            fields,
        })
    }

    fn nested(&self) -> impl Iterator<Item = &str> {
        self.fields
            .iter()
            .map(|f| f.field_type.nested_type_name.as_str())
            .filter(|n| !n.is_empty())
    }

    fn write_json(&self, out: &mut String) {
        out.push_str("{\"type_name\": ");
        write_json_str(out, &self.type_name);
        out.push_str(", \"fields\": [");
        for (i, f) in self.fields.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            out.push_str("{\"name\": ");
            write_json_str(out, &f.name);
            let t = &f.field_type;
            // Writing to a String cannot fail.
            let _ = write!(
                out,
                ", \"type\": {{\"type_id\": {}, \"capacity\": {}, \"string_capacity\": {}, \
                 \"nested_type_name\": ",
                t.type_id, t.capacity, t.string_capacity
            );
            write_json_str(out, &t.nested_type_name);
            out.push_str("}}");
        }
        out.push_str("]}");
    }
}

/// A JSON string as Python's `json.dumps(ensure_ascii=True)` writes it.
fn write_json_str(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            ' '..='~' => out.push(c),
            _ => {
                let mut units = [0u16; 2];
                for u in c.encode_utf16(&mut units) {
                    let _ = write!(out, "\\u{u:04x}");
                }
            }
        }
    }
    out.push('"');
}

/// Every `tipoff_msgs` message: short name and `.msg` text.
pub const TIPOFF_DEFINITIONS: [(&str, &str); 9] = [
    (WindSample::NAME, WindSample::DEFINITION),
    (MotorSelection::NAME, MotorSelection::DEFINITION),
    (FlightCard::NAME, FlightCard::DEFINITION),
    (LaunchAdvice::NAME, LaunchAdvice::DEFINITION),
    (TrajectorySample::NAME, TrajectorySample::DEFINITION),
    (TrajectorySummary::NAME, TrajectorySummary::DEFINITION),
    (TrajectoryPreview::NAME, TrajectoryPreview::DEFINITION),
    (NodeStatus::NAME, NodeStatus::DEFINITION),
    (WindSourceStatus::NAME, WindSourceStatus::DEFINITION),
];

/// A type hash, shown as `RIHS01_<64 hex digits>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TypeHash(pub [u8; 32]);

impl TypeHash {
    /// Parses `RIHS01_<64 lowercase or uppercase hex digits>`.
    pub fn parse(s: &str) -> Result<Self> {
        let err = || bad(s, "a type hash must read RIHS01_ and 64 hex digits");
        let hex = s.strip_prefix(RIHS01_PREFIX).ok_or_else(err)?;
        if hex.len() != 64 || !hex.is_ascii() {
            return Err(err());
        }
        let mut bytes = [0u8; 32];
        for (i, b) in bytes.iter_mut().enumerate() {
            *b = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|_| err())?;
        }
        Ok(TypeHash(bytes))
    }
}

impl fmt::Display for TypeHash {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(RIHS01_PREFIX)?;
        for b in self.0 {
            write!(f, "{b:02x}")?;
        }
        Ok(())
    }
}

/// Type descriptions by full name; computes hashes of any type whose dependencies it holds.
#[derive(Clone, Debug, Default)]
pub struct TypeRegistry {
    types: BTreeMap<String, TypeDescription>,
}

impl TypeRegistry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// `builtin_interfaces/msg/Time` and every `tipoff_msgs` message.
    pub fn tipoff() -> Result<Self> {
        let mut r = Self::new();
        r.add_msg("builtin_interfaces/msg/Time", BUILTIN_TIME_MSG)?;
        for (name, definition) in TIPOFF_DEFINITIONS {
            r.add_msg(&format!("{}/msg/{name}", crate::ros2::PACKAGE), definition)?;
        }
        Ok(r)
    }

    /// Adds (or replaces) a message parsed from its `.msg` text.
    pub fn add_msg(&mut self, type_name: &str, definition: &str) -> Result<()> {
        let d = TypeDescription::from_msg(type_name, definition)?;
        self.types.insert(d.type_name.clone(), d);
        Ok(())
    }

    /// Adds a service `pkg/srv/Name` from its `.srv` text, as rosidl does since Iron: the
    /// request and response messages `Name_Request`, `Name_Response`, the event message
    /// `Name_Event` (`service_msgs/ServiceEventInfo info`, `Name_Request[<=1] request`,
    /// `Name_Response[<=1] response`) and the service type itself (`request_message`,
    /// `response_message`, `event_message`). `service_msgs/msg/ServiceEventInfo` must be added
    /// before the service's hash is asked for.
    pub fn add_srv(&mut self, type_name: &str, definition: &str) -> Result<()> {
        let (pkg, kind, name) = split_type_name(type_name)?;
        if kind != "srv" {
            return Err(bad(type_name, "a service type name must read pkg/srv/Name"));
        }
        let mut request = String::new();
        let mut response = String::new();
        let mut seen_separator = false;
        for line in definition.lines() {
            if strip_comment(line).trim() == "---" {
                if seen_separator {
                    return Err(bad(type_name, "a .srv file has one '---' line"));
                }
                seen_separator = true;
            } else {
                let part = if seen_separator {
                    &mut response
                } else {
                    &mut request
                };
                part.push_str(line);
                part.push('\n');
            }
        }
        if !seen_separator {
            return Err(bad(type_name, "a .srv file needs a '---' line"));
        }
        let full = |suffix: &str| format!("{pkg}/srv/{name}{suffix}");
        let nested = |type_name: String, offset: u8, capacity: u64| FieldType {
            type_id: type_id::NESTED_TYPE + offset,
            capacity,
            string_capacity: 0,
            nested_type_name: type_name,
        };
        let field = |name: &str, field_type: FieldType| FieldDescription {
            name: name.into(),
            field_type,
        };
        // Plain messages of the `srv` namespace: nested names resolve in the same package.
        for (suffix, text) in [("_Request", &request), ("_Response", &response)] {
            let mut d = TypeDescription::from_msg(&format!("{pkg}/msg/{name}{suffix}"), text)?;
            d.type_name = full(suffix);
            self.types.insert(d.type_name.clone(), d);
        }
        let event = TypeDescription {
            type_name: full("_Event"),
            fields: vec![
                field(
                    "info",
                    nested("service_msgs/msg/ServiceEventInfo".into(), 0, 0),
                ),
                field(
                    "request",
                    nested(full("_Request"), type_id::BOUNDED_SEQUENCE_OFFSET, 1),
                ),
                field(
                    "response",
                    nested(full("_Response"), type_id::BOUNDED_SEQUENCE_OFFSET, 1),
                ),
            ],
        };
        let service = TypeDescription {
            type_name: type_name.to_string(),
            fields: vec![
                field("request_message", nested(full("_Request"), 0, 0)),
                field("response_message", nested(full("_Response"), 0, 0)),
                field("event_message", nested(full("_Event"), 0, 0)),
            ],
        };
        self.types.insert(event.type_name.clone(), event);
        self.types.insert(service.type_name.clone(), service);
        Ok(())
    }

    /// The description of one type.
    pub fn get(&self, type_name: &str) -> Option<&TypeDescription> {
        self.types.get(type_name)
    }

    /// Names of every type held.
    pub fn type_names(&self) -> impl Iterator<Item = &str> {
        self.types.keys().map(String::as_str)
    }

    /// The canonical JSON that is hashed (step 3 of the module docs).
    pub fn hashable_json(&self, type_name: &str) -> Result<String> {
        let main = self
            .get(type_name)
            .ok_or_else(|| bad(type_name, "type is not in the registry"))?;
        // Every type nested, transitively; a BTreeSet sorts them by name and keeps each once.
        let mut referenced: BTreeSet<&str> = BTreeSet::new();
        let mut todo: Vec<&str> = main.nested().collect();
        while let Some(name) = todo.pop() {
            if name == type_name || !referenced.insert(name) {
                continue;
            }
            let d = self.get(name).ok_or_else(|| {
                bad(
                    type_name,
                    format!("nested type {name} is not in the registry"),
                )
            })?;
            todo.extend(d.nested());
        }
        let mut out = String::from("{\"type_description\": ");
        main.write_json(&mut out);
        out.push_str(", \"referenced_type_descriptions\": [");
        for (i, name) in referenced.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            self.types
                .get(*name)
                .expect("every referenced name was looked up above")
                .write_json(&mut out);
        }
        out.push_str("]}");
        Ok(out)
    }

    /// The `RIHS01` hash of one type.
    pub fn hash(&self, type_name: &str) -> Result<TypeHash> {
        let json = self.hashable_json(type_name)?;
        Ok(TypeHash(Sha256::digest(json.as_bytes()).into()))
    }
}

/// The `RIHS01` hash of a tipoff message, e.g. of `tipoff_msgs/msg/LaunchAdvice`.
pub fn type_hash<T: Message>() -> TypeHash {
    static HASHES: OnceLock<BTreeMap<&'static str, TypeHash>> = OnceLock::new();
    let hashes = HASHES.get_or_init(|| {
        let r = TypeRegistry::tipoff()
            .expect("the tipoff_msgs definitions parse: checked by the rihs unit tests");
        TIPOFF_DEFINITIONS
            .iter()
            .map(|(name, _)| {
                let full = format!("{}/msg/{name}", crate::ros2::PACKAGE);
                let h = r
                    .hash(&full)
                    .expect("every tipoff_msgs dependency is registered: checked by unit tests");
                (*name, h)
            })
            .collect()
    });
    *hashes
        .get(T::NAME)
        .expect("every Message is listed in TIPOFF_DEFINITIONS: checked by unit tests")
}

#[cfg(test)]
mod tests {
    use super::*;

    macro_rules! fixture {
        ($path:literal) => {
            include_str!(concat!("../fixtures/ros2/", $path))
        };
    }

    /// The standard types of the test vectors and their dependencies.
    fn standard_registry() -> TypeRegistry {
        let mut r = TypeRegistry::new();
        for (name, text) in [
            (
                "builtin_interfaces/msg/Time",
                fixture!("builtin_interfaces/msg/Time.msg"),
            ),
            ("std_msgs/msg/String", fixture!("std_msgs/msg/String.msg")),
            ("std_msgs/msg/Int32", fixture!("std_msgs/msg/Int32.msg")),
            ("std_msgs/msg/Float64", fixture!("std_msgs/msg/Float64.msg")),
            ("std_msgs/msg/Header", fixture!("std_msgs/msg/Header.msg")),
            (
                "geometry_msgs/msg/Vector3",
                fixture!("geometry_msgs/msg/Vector3.msg"),
            ),
            (
                "geometry_msgs/msg/Vector3Stamped",
                fixture!("geometry_msgs/msg/Vector3Stamped.msg"),
            ),
            (
                "service_msgs/msg/ServiceEventInfo",
                fixture!("service_msgs/msg/ServiceEventInfo.msg"),
            ),
        ] {
            r.add_msg(name, text).expect(name);
        }
        r.add_srv(
            "example_interfaces/srv/AddTwoInts",
            fixture!("example_interfaces/srv/AddTwoInts.srv"),
        )
        .expect("AddTwoInts");
        r
    }

    /// Published hashes of ROS 2 Jazzy (`shared/ros2/type-hashes.md`), and Float64 and Time as
    /// rosbags 0.11 computes them (its store is built from the Jazzy sources).
    #[test]
    fn hash_standard_types_match_published_vectors() {
        let r = standard_registry();
        for (name, expected) in [
            (
                "std_msgs/msg/String",
                "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18",
            ),
            (
                "std_msgs/msg/Int32",
                "RIHS01_b6578ded3c58c626cfe8d1a6fb6e04f706f97e9f03d2727c9ff4e74b1cef0deb",
            ),
            (
                "geometry_msgs/msg/Vector3Stamped",
                "RIHS01_d4829622288cbb443886e7ea94ea5671a3b1be6bab4ad04224432a65f7d7887a",
            ),
            (
                "example_interfaces/srv/AddTwoInts",
                "RIHS01_e118de6bf5eeb66a2491b5bda11202e7b68f198d6f67922cf30364858239c81a",
            ),
            (
                "std_msgs/msg/Float64",
                "RIHS01_705ba9c3d1a09df43737eb67095534de36fd426c0587779bda2bc51fe790182a",
            ),
            (
                "builtin_interfaces/msg/Time",
                "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
            ),
        ] {
            let got = r.hash(name).expect(name);
            assert_eq!(got.to_string(), expected, "{name}");
            assert_eq!(TypeHash::parse(expected).expect("parses"), got);
        }
    }

    #[test]
    fn hashable_json_string_is_pythons_json_dumps() {
        let r = standard_registry();
        assert_eq!(
            r.hashable_json("std_msgs/msg/String").expect("String"),
            "{\"type_description\": {\"type_name\": \"std_msgs/msg/String\", \"fields\": \
             [{\"name\": \"data\", \"type\": {\"type_id\": 17, \"capacity\": 0, \
             \"string_capacity\": 0, \"nested_type_name\": \"\"}}]}, \
             \"referenced_type_descriptions\": []}"
        );
        // Referenced types: transitive, sorted, once each.
        let json = r
            .hashable_json("geometry_msgs/msg/Vector3Stamped")
            .expect("Vector3Stamped");
        let order: Vec<usize> = [
            "\"type_name\": \"builtin_interfaces/msg/Time\"",
            "\"type_name\": \"geometry_msgs/msg/Vector3\"",
            "\"type_name\": \"std_msgs/msg/Header\"",
        ]
        .iter()
        .map(|s| json.find(s).expect(s))
        .collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]), "{json}");
        assert_eq!(json.matches("\"type_name\": ").count(), 4);
    }

    #[test]
    fn builtin_time_matches_fixture() {
        assert_eq!(
            TypeDescription::from_msg("builtin_interfaces/msg/Time", BUILTIN_TIME_MSG),
            TypeDescription::from_msg(
                "builtin_interfaces/msg/Time",
                fixture!("builtin_interfaces/msg/Time.msg")
            )
        );
    }

    #[test]
    fn field_types_every_spelling_expected_ids() {
        let text = "bool a\nbyte b\nchar c\nfloat32 d\nfloat64[3] e\nstring<=5 f\n\
                    string<=5[<=2] g\nint8[] h\nHeader i\nTime[<=1] j\nfoo_msgs/Bar k\n\
                    wstring l # comment\nuint8 K=3\nstring m \"a # not a comment\"\n";
        let d = TypeDescription::from_msg("p/msg/T", text).expect("parses");
        let got: Vec<(&str, u8, u64, u64, &str)> = d
            .fields
            .iter()
            .map(|f| {
                let t = &f.field_type;
                (
                    f.name.as_str(),
                    t.type_id,
                    t.capacity,
                    t.string_capacity,
                    t.nested_type_name.as_str(),
                )
            })
            .collect();
        assert_eq!(
            got,
            vec![
                ("a", 15, 0, 0, ""),
                ("b", 16, 0, 0, ""),
                ("c", 3, 0, 0, ""),
                ("d", 10, 0, 0, ""),
                ("e", 11 + 48, 3, 0, ""),
                ("f", 21, 0, 5, ""),
                ("g", 21 + 96, 2, 5, ""),
                ("h", 2 + 144, 0, 0, ""),
                ("i", 1, 0, 0, "std_msgs/msg/Header"),
                ("j", 1 + 96, 1, 0, "p/msg/Time"),
                ("k", 1, 0, 0, "foo_msgs/msg/Bar"),
                ("l", 18, 0, 0, ""),
                ("m", 17, 0, 0, ""),
            ]
        );
    }

    #[test]
    fn from_msg_bad_lines_named_errors() {
        for (text, needle) in [
            ("float64", "has no field name"),
            ("float64 Speed", "bad field name \"Speed\""),
            ("float64 a\nfloat64 a", "defined twice"),
            ("float64[<=0] a", "bad bound"),
            ("float64] a", "unbalanced"),
            ("9bad x", "unknown field type"),
        ] {
            let e = TypeDescription::from_msg("p/msg/T", text).expect_err(text);
            let msg = e.to_string();
            assert!(msg.contains("p/msg/T") && msg.contains(needle), "{msg}");
        }
        let r = TypeRegistry::new();
        assert!(r.hash("p/msg/Missing").is_err());
        let mut r = TypeRegistry::new();
        r.add_msg("p/msg/T", "Other x").expect("parses");
        let e = r.hash("p/msg/T").expect_err("dependency missing");
        assert!(e.to_string().contains("p/msg/Other"), "{e}");
    }

    #[test]
    fn empty_message_gets_rosidl_placeholder() {
        let d = TypeDescription::from_msg("p/msg/Empty", "# nothing\n").expect("parses");
        assert_eq!(d.fields.len(), 1);
        assert_eq!(d.fields[0].name, "structure_needs_at_least_one_member");
        assert_eq!(d.fields[0].field_type.type_id, type_id::UINT8);
    }

    #[test]
    fn tipoff_types_fields_match_message_trait() {
        fn check<T: Message>(r: &TypeRegistry) {
            let d = r.get(&crate::ros2::type_name::<T>()).expect(T::NAME);
            let names: Vec<&str> = d.fields.iter().map(|f| f.name.as_str()).collect();
            let expected: Vec<&str> = T::FIELDS.iter().map(|(n, _)| *n).collect();
            assert_eq!(names, expected, "{}", T::NAME);
            let h = type_hash::<T>();
            assert_eq!(
                r.hash(T::TYPE_NAME).expect(T::NAME),
                h,
                "{} via the cache",
                T::NAME
            );
        }
        let r = TypeRegistry::tipoff().expect("tipoff types parse");
        check::<WindSample>(&r);
        check::<MotorSelection>(&r);
        check::<FlightCard>(&r);
        check::<LaunchAdvice>(&r);
        check::<TrajectorySample>(&r);
        check::<TrajectorySummary>(&r);
        check::<TrajectoryPreview>(&r);
        check::<NodeStatus>(&r);
        check::<WindSourceStatus>(&r);
        assert_eq!(
            r.type_names()
                .filter(|n| n.starts_with("tipoff_msgs/"))
                .count(),
            TIPOFF_DEFINITIONS.len()
        );
    }

    #[test]
    fn type_hash_parse_rejects_bad_text() {
        for bad in [
            "",
            "RIHS01_",
            "RIHS02_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18",
            "RIHS01_zz668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18",
            "RIHS01_df668c74",
        ] {
            assert!(TypeHash::parse(bad).is_err(), "{bad}");
        }
    }
}
