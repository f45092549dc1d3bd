//! Protobuf schemas: the `google.protobuf.FileDescriptorSet` of each of this project's
//! messages, built from its one field list, and the reading of any descriptor set and of the
//! messages it describes (into the JSON values the JSON encoding gives).
//!
//! A channel's schema is a serialized `FileDescriptorSet` holding the message's file and
//! every file it depends on, as Foxglove expects (schema encoding `protobuf`, schema name the
//! message's full name). Foxglove's own messages carry Foxglove's published descriptor sets,
//! unchanged (`schemas/*.bin`).

use super::messages::{FieldSink, Message, Time, TIMESTAMP_TYPE};
use super::wire::{
    finish_len_delimited, put_tag, put_varint, start_len_delimited, Reader, WireValue, I32, I64,
    LEN, VARINT,
};
use serde_json::{Map, Value};
use std::collections::{BTreeMap, HashMap};

// Field numbers of descriptor.proto (google/protobuf/descriptor.proto).
const SET_FILE: u32 = 1;
const FILE_NAME: u32 = 1;
const FILE_PACKAGE: u32 = 2;
const FILE_DEPENDENCY: u32 = 3;
const FILE_MESSAGE_TYPE: u32 = 4;
const FILE_SYNTAX: u32 = 12;
const MESSAGE_NAME: u32 = 1;
const MESSAGE_FIELD: u32 = 2;
const MESSAGE_NESTED_TYPE: u32 = 3;
const FIELD_NAME: u32 = 1;
const FIELD_NUMBER: u32 = 3;
const FIELD_LABEL: u32 = 4;
const FIELD_TYPE: u32 = 5;
const FIELD_TYPE_NAME: u32 = 6;
const FIELD_ONEOF_INDEX: u32 = 9;
const FIELD_JSON_NAME: u32 = 10;
const FIELD_PROTO3_OPTIONAL: u32 = 17;

// FieldDescriptorProto.Label and .Type values.
const LABEL_OPTIONAL: u64 = 1;
const LABEL_REPEATED: u64 = 3;
const TYPE_DOUBLE: u64 = 1;
const TYPE_FLOAT: u64 = 2;
const TYPE_INT64: u64 = 3;
const TYPE_UINT64: u64 = 4;
const TYPE_INT32: u64 = 5;
const TYPE_FIXED64: u64 = 6;
const TYPE_FIXED32: u64 = 7;
const TYPE_BOOL: u64 = 8;
const TYPE_STRING: u64 = 9;
const TYPE_GROUP: u64 = 10;
const TYPE_MESSAGE: u64 = 11;
const TYPE_BYTES: u64 = 12;
const TYPE_UINT32: u64 = 13;
const TYPE_ENUM: u64 = 14;
const TYPE_SFIXED32: u64 = 15;
const TYPE_SFIXED64: u64 = 16;
const TYPE_SINT32: u64 = 17;
const TYPE_SINT64: u64 = 18;

/// The file that defines `google.protobuf.Timestamp`, as protoc describes it (without its
/// language options).
const TIMESTAMP_FILE: &str = "google/protobuf/timestamp.proto";

/// One field as a descriptor states it.
#[derive(Clone, Debug, PartialEq)]
struct FieldDef {
    name: String,
    number: u32,
    repeated: bool,
    ty: u64,
    /// Full name of a message or enum type, without the leading dot.
    type_name: String,
    /// `optional` in proto3 (a synthetic one-of).
    proto3_optional: bool,
    oneof: bool,
}

/// Records a message's field list as descriptor fields, and those of the messages nested
/// in it by their type name.
#[derive(Default)]
struct Describe(Vec<FieldDef>, BTreeMap<String, Vec<FieldDef>>);

impl Describe {
    fn push(&mut self, name: &str, number: u32, repeated: bool, ty: u64, type_name: &str) {
        self.0.push(FieldDef {
            name: name.to_string(),
            number,
            repeated,
            ty,
            type_name: type_name.to_string(),
            proto3_optional: false,
            oneof: false,
        });
    }
}

impl FieldSink for Describe {
    fn time(&mut self, name: &str, number: u32, _: Time) {
        self.push(name, number, false, TYPE_MESSAGE, TIMESTAMP_TYPE);
    }
    fn double(&mut self, name: &str, number: u32, _: f64) {
        self.push(name, number, false, TYPE_DOUBLE, "");
    }
    fn optional_double(&mut self, name: &str, number: u32, x: f64) {
        self.double(name, number, x);
        if let Some(f) = self.0.last_mut() {
            f.proto3_optional = true;
        }
    }
    fn doubles(&mut self, name: &str, number: u32, _: &[f64]) {
        self.push(name, number, true, TYPE_DOUBLE, "");
    }
    fn string(&mut self, name: &str, number: u32, _: &str) {
        self.push(name, number, false, TYPE_STRING, "");
    }
    fn enumeration(&mut self, name: &str, number: u32, _: i32) {
        self.push(name, number, false, TYPE_ENUM, "");
    }
    fn message<F: Fn(&mut Self)>(&mut self, name: &str, number: u32, type_name: &str, body: F) {
        self.push(name, number, false, TYPE_MESSAGE, type_name);
        let mut nested = Describe::default();
        body(&mut nested);
        self.1.append(&mut nested.1);
        self.1.insert(type_name.to_string(), nested.0);
    }
    fn messages<F: Fn(&mut Self, usize)>(
        &mut self,
        name: &str,
        number: u32,
        type_name: &str,
        n: usize,
        body: F,
    ) {
        // The element type is described from the first element (a list without one
        // describes only the repeated field itself).
        self.push(name, number, true, TYPE_MESSAGE, type_name);
        if n > 0 {
            let mut nested = Describe::default();
            body(&mut nested, 0);
            self.1.append(&mut nested.1);
            self.1.insert(type_name.to_string(), nested.0);
        }
    }
}

/// One field of a message's list as a descriptor would state it: name, number, repeated,
/// type (descriptor.proto's numbering), type name of a message field.
#[cfg(test)]
pub(super) type DescribedField = (String, u32, bool, u64, String);

/// The fields of `msg`'s list, and of the messages nested in it by type name (for the
/// tests that compare the lists with the descriptors).
#[cfg(test)]
pub(super) fn described_fields<M: Message>(
    msg: &M,
) -> (Vec<DescribedField>, BTreeMap<String, Vec<DescribedField>>) {
    let mut d = Describe::default();
    msg.fields(&mut d);
    let conv = |v: Vec<FieldDef>| {
        v.into_iter()
            .map(|f| (f.name, f.number, f.repeated, f.ty, f.type_name))
            .collect()
    };
    (
        conv(d.0),
        d.1.into_iter().map(|(k, v)| (k, conv(v))).collect(),
    )
}

fn put_string(buf: &mut Vec<u8>, number: u32, s: &str) {
    put_tag(buf, number, LEN);
    put_varint(buf, s.len() as u64);
    buf.extend_from_slice(s.as_bytes());
}

fn put_uint(buf: &mut Vec<u8>, number: u32, v: u64) {
    put_tag(buf, number, VARINT);
    put_varint(buf, v);
}

/// protoc's `json_name`: lowerCamelCase of the field name.
fn json_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut upper = false;
    for c in name.chars() {
        if c == '_' {
            upper = true;
        } else if upper {
            out.extend(c.to_uppercase());
            upper = false;
        } else {
            out.push(c);
        }
    }
    out
}

/// Appends a FileDescriptorProto holding one proto3 message `name` with `fields`.
fn put_file(
    buf: &mut Vec<u8>,
    file: &str,
    package: &str,
    deps: &[&str],
    name: &str,
    fields: &[FieldDef],
) {
    let at = start_len_delimited(buf, SET_FILE);
    put_string(buf, FILE_NAME, file);
    put_string(buf, FILE_PACKAGE, package);
    for d in deps {
        put_string(buf, FILE_DEPENDENCY, d);
    }
    let msg = start_len_delimited(buf, FILE_MESSAGE_TYPE);
    put_string(buf, MESSAGE_NAME, name);
    for f in fields {
        let at = start_len_delimited(buf, MESSAGE_FIELD);
        put_string(buf, FIELD_NAME, &f.name);
        put_uint(buf, FIELD_NUMBER, u64::from(f.number));
        put_uint(
            buf,
            FIELD_LABEL,
            if f.repeated {
                LABEL_REPEATED
            } else {
                LABEL_OPTIONAL
            },
        );
        put_uint(buf, FIELD_TYPE, f.ty);
        if !f.type_name.is_empty() {
            put_string(buf, FIELD_TYPE_NAME, &format!(".{}", f.type_name));
        }
        put_string(buf, FIELD_JSON_NAME, &json_name(&f.name));
        finish_len_delimited(buf, at);
    }
    finish_len_delimited(buf, msg);
    put_string(buf, FILE_SYNTAX, "proto3");
    finish_len_delimited(buf, at);
}

/// The serialized `FileDescriptorSet` of this project's message `full_name`
/// (`sinsrot.Errors`, …) whose fields `msg`'s list gives (the values are not used): the
/// timestamp's file, then `sinsrot/<Name>.proto` in package `sinsrot`, proto3, as protoc
/// would write them.
pub(super) fn descriptor_set<M: Message>(full_name: &str, msg: &M) -> Vec<u8> {
    let (package, name) = full_name.rsplit_once('.').unwrap_or(("", full_name));
    let mut d = Describe::default();
    msg.fields(&mut d);
    // This project's messages nest only the timestamp, whose file is added here; a test
    // checks that every type a set names is defined in it.
    let mut buf = Vec::new();
    let ts_fields = [
        FieldDef {
            name: "seconds".into(),
            number: 1,
            repeated: false,
            ty: TYPE_INT64,
            type_name: String::new(),
            proto3_optional: false,
            oneof: false,
        },
        FieldDef {
            name: "nanos".into(),
            number: 2,
            repeated: false,
            ty: TYPE_INT32,
            type_name: String::new(),
            proto3_optional: false,
            oneof: false,
        },
    ];
    put_file(
        &mut buf,
        TIMESTAMP_FILE,
        "google.protobuf",
        &[],
        "Timestamp",
        &ts_fields,
    );
    let file = format!("{}/{name}.proto", package.replace('.', "/"));
    put_file(&mut buf, &file, package, &[TIMESTAMP_FILE], name, &d.0);
    buf
}

/// What a message being decoded has of one field.
enum Slot {
    /// Nothing (yet).
    Absent,
    /// A double or float that is not finite: left out.
    NotFinite,
    /// The value (a repeated field's elements as an array).
    Value(Value),
}

/// A message type of a parsed descriptor set.
#[derive(Debug)]
struct MessageDef {
    /// Fields in declaration order.
    fields: Vec<FieldDef>,
    /// (field number, index into `fields`), sorted by number.
    by_number: Vec<(u32, usize)>,
    /// Fields without presence (proto3 singular scalars) read as their default if absent.
    implicit: Vec<bool>,
}

/// A parsed `FileDescriptorSet`: every message type it defines, by full name.
#[derive(Debug, Default)]
pub(super) struct Schema {
    messages: HashMap<String, MessageDef>,
}

/// Deepest nesting of messages read; protobuf's own default recursion limit is 100.
const MAX_DEPTH: usize = 64;

/// A string field, or an error naming it.
fn utf8<'a>(b: &'a [u8], what: &str) -> Result<&'a str, String> {
    std::str::from_utf8(b).map_err(|_| format!("{what} is not UTF-8"))
}

fn expect_len<'a>(v: WireValue<'a>, what: &str) -> Result<&'a [u8], String> {
    match v {
        WireValue::Len(b) => Ok(b),
        _ => Err(format!("{what} is not length-delimited")),
    }
}

fn expect_varint(v: WireValue<'_>, what: &str) -> Result<u64, String> {
    match v {
        WireValue::Varint(x) => Ok(x),
        _ => Err(format!("{what} is not a varint")),
    }
}

impl Schema {
    /// Parses a serialized `FileDescriptorSet`. Any bytes are accepted: what is not a
    /// descriptor set is an error, not a panic.
    pub(super) fn parse(bytes: &[u8]) -> Result<Schema, String> {
        let mut schema = Schema::default();
        let mut r = Reader::new(bytes);
        while !r.is_empty() {
            let (n, v) = r.field()?;
            if n == SET_FILE {
                schema.add_file(expect_len(v, "a file")?)?;
            }
        }
        Ok(schema)
    }

    fn add_file(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut package = String::new();
        let mut syntax = String::new();
        let mut messages = Vec::new();
        let mut r = Reader::new(bytes);
        while !r.is_empty() {
            let (n, v) = r.field()?;
            match n {
                FILE_PACKAGE => package = utf8(expect_len(v, "a package")?, "a package")?.into(),
                FILE_MESSAGE_TYPE => messages.push(expect_len(v, "a message type")?),
                FILE_SYNTAX => syntax = utf8(expect_len(v, "a syntax")?, "a syntax")?.into(),
                _ => {}
            }
        }
        // proto2 and editions give every singular field presence; proto3 only to messages,
        // `optional` fields and one-of members.
        let proto3 = syntax == "proto3";
        for m in messages {
            self.add_message(&package, m, proto3, 0)?;
        }
        Ok(())
    }

    fn add_message(
        &mut self,
        scope: &str,
        bytes: &[u8],
        proto3: bool,
        depth: usize,
    ) -> Result<(), String> {
        if depth > MAX_DEPTH {
            return Err("message types nested too deeply".into());
        }
        let mut name = String::new();
        let mut fields = Vec::new();
        let mut nested = Vec::new();
        let mut r = Reader::new(bytes);
        while !r.is_empty() {
            let (n, v) = r.field()?;
            match n {
                MESSAGE_NAME => {
                    name = utf8(expect_len(v, "a message name")?, "a message name")?.into()
                }
                MESSAGE_FIELD => fields.push(parse_field(expect_len(v, "a field")?)?),
                MESSAGE_NESTED_TYPE => nested.push(expect_len(v, "a nested type")?),
                _ => {}
            }
        }
        let full = if scope.is_empty() {
            name
        } else {
            format!("{scope}.{name}")
        };
        for m in nested {
            self.add_message(&full, m, proto3, depth + 1)?;
        }
        let mut by_number: Vec<(u32, usize)> = fields
            .iter()
            .enumerate()
            .map(|(i, f)| (f.number, i))
            .collect();
        by_number.sort_unstable();
        let implicit = fields
            .iter()
            .map(|f| {
                proto3
                    && !f.repeated
                    && !f.proto3_optional
                    && !f.oneof
                    && f.ty != TYPE_MESSAGE
                    && f.ty != TYPE_GROUP
            })
            .collect();
        self.messages.insert(
            full,
            MessageDef {
                fields,
                by_number,
                implicit,
            },
        );
        Ok(())
    }

    /// Whether the set defines the message `full_name`.
    pub(super) fn has(&self, full_name: &str) -> bool {
        self.messages.contains_key(full_name)
    }

    /// The singular `double` and `float` fields of message `full_name`: the number fields a
    /// reader may fill with NaN where a message has none.
    pub(super) fn number_fields(&self, full_name: &str) -> Vec<String> {
        self.messages.get(full_name).map_or_else(Vec::new, |m| {
            m.fields
                .iter()
                .filter(|f| !f.repeated && (f.ty == TYPE_DOUBLE || f.ty == TYPE_FLOAT))
                .map(|f| f.name.clone())
                .collect()
        })
    }

    /// Decodes `bytes` as a message `full_name` into the JSON value the JSON encoding of
    /// the same message has:
    ///
    /// - fields in declaration order; a proto3 scalar that is absent is its default (0,
    ///   false, ""), a field with presence (message, `optional`, one-of member, proto2) that
    ///   is absent is left out, and so is a repeated field without elements;
    /// - a double or float that is not finite is left out (JSON has no NaN; the JSON
    ///   encoding leaves it out too), `null` inside a repeated field;
    /// - `google.protobuf.Timestamp` and `Duration` are Foxglove's `{"sec", "nsec"}`;
    /// - 64-bit integers and enums are numbers, bytes base64 text;
    /// - unknown fields are skipped; of a singular field given twice the last one counts.
    pub(super) fn decode(&self, full_name: &str, bytes: &[u8]) -> Result<Value, String> {
        self.decode_at(full_name, bytes, 0)
    }

    fn decode_at(&self, full_name: &str, bytes: &[u8], depth: usize) -> Result<Value, String> {
        if depth > MAX_DEPTH {
            return Err(format!("messages nested deeper than {MAX_DEPTH}"));
        }
        let m = self
            .messages
            .get(full_name)
            .ok_or_else(|| format!("the schema does not define `{full_name}`"))?;
        // One slot per field, one allocation per message (the decoding of a log is mostly
        // allocation): a repeated field collects its elements in an array in its slot.
        let mut slots: Vec<Slot> = Vec::with_capacity(m.fields.len());
        slots.resize_with(m.fields.len(), || Slot::Absent);
        let mut r = Reader::new(bytes);
        while !r.is_empty() {
            let (number, v) = r.field()?;
            let Ok(at) = m.by_number.binary_search_by_key(&number, |(n, _)| *n) else {
                continue; // an unknown field
            };
            let i = m.by_number[at].1;
            let f = &m.fields[i];
            let what = || format!("field `{}` of `{full_name}`", f.name);
            if f.repeated {
                if !matches!(slots[i], Slot::Value(Value::Array(_))) {
                    slots[i] = Slot::Value(Value::Array(Vec::new()));
                }
                let Slot::Value(Value::Array(list)) = &mut slots[i] else {
                    continue;
                };
                match (v, packable(f.ty)) {
                    (WireValue::Len(b), true) => {
                        let mut pr = Reader::new(b);
                        while !pr.is_empty() {
                            let x = match wire_of(f.ty) {
                                VARINT => WireValue::Varint(pr.varint()?),
                                I64 => WireValue::I64(pr.fixed64()?),
                                _ => WireValue::I32(pr.fixed32()?),
                            };
                            list.push(self.value(f, x, depth, &what)?.unwrap_or(Value::Null));
                        }
                    }
                    _ => list.push(self.value(f, v, depth, &what)?.unwrap_or(Value::Null)),
                }
            } else {
                slots[i] = match self.value(f, v, depth, &what)? {
                    Some(v) => Slot::Value(v),
                    None => Slot::NotFinite,
                };
            }
        }
        if full_name == TIMESTAMP_TYPE || full_name == "google.protobuf.Duration" {
            // Foxglove's `time`: {sec, nsec}, each 0 when absent.
            let mut t = Map::with_capacity(2);
            for (k, field) in [("sec", "seconds"), ("nsec", "nanos")] {
                let slot = m.fields.iter().position(|f| f.name == field);
                let v = match slot.map(|i| std::mem::replace(&mut slots[i], Slot::Absent)) {
                    Some(Slot::Value(v)) => v,
                    _ => Value::from(0),
                };
                t.insert(k.to_string(), v);
            }
            return Ok(Value::Object(t));
        }
        let mut out = Map::with_capacity(m.fields.len());
        for ((f, slot), implicit) in m.fields.iter().zip(slots).zip(&m.implicit) {
            match slot {
                Slot::Value(Value::Array(a)) if f.repeated && a.is_empty() => {}
                Slot::Value(v) => {
                    out.insert(f.name.clone(), v);
                }
                Slot::NotFinite => {}
                Slot::Absent if *implicit => {
                    if let Some(v) = default_value(f.ty) {
                        out.insert(f.name.clone(), v);
                    }
                }
                Slot::Absent => {}
            }
        }
        Ok(Value::Object(out))
    }

    /// One value of field `f`; `None` for a double or float that is not finite.
    fn value(
        &self,
        f: &FieldDef,
        v: WireValue<'_>,
        depth: usize,
        what: &dyn Fn() -> String,
    ) -> Result<Option<Value>, String> {
        let bad = || format!("{} has the wrong wire type", what());
        let float = |x: f64| Value::from(x); // from_f64: Null for non-finite, filtered below
        let out = match (f.ty, v) {
            (TYPE_DOUBLE, WireValue::I64(b)) => {
                let x = f64::from_bits(b);
                return Ok(x.is_finite().then(|| float(x)));
            }
            (TYPE_FLOAT, WireValue::I32(b)) => {
                let x = f64::from(f32::from_bits(b));
                return Ok(x.is_finite().then(|| float(x)));
            }
            (TYPE_INT64, WireValue::Varint(x)) => Value::from(x as i64),
            (TYPE_UINT64, WireValue::Varint(x)) => Value::from(x),
            (TYPE_INT32 | TYPE_ENUM, WireValue::Varint(x)) => Value::from(x as i64 as i32),
            (TYPE_UINT32, WireValue::Varint(x)) => Value::from(x as u32),
            (TYPE_BOOL, WireValue::Varint(x)) => Value::from(x != 0),
            (TYPE_SINT32, WireValue::Varint(x)) => Value::from(zigzag(x) as i32),
            (TYPE_SINT64, WireValue::Varint(x)) => Value::from(zigzag(x)),
            (TYPE_FIXED64, WireValue::I64(x)) => Value::from(x),
            (TYPE_SFIXED64, WireValue::I64(x)) => Value::from(x as i64),
            (TYPE_FIXED32, WireValue::I32(x)) => Value::from(x),
            (TYPE_SFIXED32, WireValue::I32(x)) => Value::from(x as i32),
            (TYPE_STRING, WireValue::Len(b)) => Value::from(utf8(b, &what())?),
            (TYPE_BYTES, WireValue::Len(b)) => Value::from(base64(b)),
            (TYPE_MESSAGE, WireValue::Len(b)) => self.decode_at(&f.type_name, b, depth + 1)?,
            _ => return Err(bad()),
        };
        Ok(Some(out))
    }
}

/// Whether a repeated field of type `ty` may be packed.
fn packable(ty: u64) -> bool {
    !matches!(ty, TYPE_STRING | TYPE_BYTES | TYPE_MESSAGE | TYPE_GROUP)
}

/// The wire type of a scalar type.
fn wire_of(ty: u64) -> u8 {
    match ty {
        TYPE_DOUBLE | TYPE_FIXED64 | TYPE_SFIXED64 => I64,
        TYPE_FLOAT | TYPE_FIXED32 | TYPE_SFIXED32 => I32,
        _ => VARINT,
    }
}

fn zigzag(x: u64) -> i64 {
    ((x >> 1) as i64) ^ -((x & 1) as i64)
}

/// The default value of a proto3 scalar of type `ty`, as JSON.
fn default_value(ty: u64) -> Option<Value> {
    Some(match ty {
        TYPE_DOUBLE | TYPE_FLOAT => Value::from(0.0),
        TYPE_BOOL => Value::from(false),
        TYPE_STRING | TYPE_BYTES => Value::from(""),
        TYPE_MESSAGE | TYPE_GROUP => return None,
        _ => Value::from(0),
    })
}

/// Standard base64 with padding (how Foxglove's JSON gives bytes fields).
fn base64(b: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(b.len().div_ceil(3) * 4);
    for c in b.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn parse_field(bytes: &[u8]) -> Result<FieldDef, String> {
    let mut f = FieldDef {
        name: String::new(),
        number: 0,
        repeated: false,
        ty: 0,
        type_name: String::new(),
        proto3_optional: false,
        oneof: false,
    };
    let mut r = Reader::new(bytes);
    while !r.is_empty() {
        let (n, v) = r.field()?;
        match n {
            FIELD_NAME => f.name = utf8(expect_len(v, "a field name")?, "a field name")?.into(),
            FIELD_NUMBER => {
                f.number = u32::try_from(expect_varint(v, "a field number")?)
                    .map_err(|_| "a field number out of range")?;
            }
            FIELD_LABEL => f.repeated = expect_varint(v, "a label")? == LABEL_REPEATED,
            FIELD_TYPE => f.ty = expect_varint(v, "a field type")?,
            FIELD_TYPE_NAME => {
                let t = utf8(expect_len(v, "a type name")?, "a type name")?;
                // protoc writes fully qualified names with a leading dot.
                f.type_name = t.strip_prefix('.').unwrap_or(t).to_string();
            }
            FIELD_ONEOF_INDEX => f.oneof = true,
            FIELD_PROTO3_OPTIONAL => f.proto3_optional = expect_varint(v, "proto3_optional")? != 0,
            _ => {}
        }
    }
    if f.ty == 0 || f.ty > TYPE_SINT64 {
        return Err(format!("field `{}` has no known type", f.name));
    }
    if f.ty == TYPE_GROUP {
        return Err(format!(
            "field `{}` is a group, which is not supported",
            f.name
        ));
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::super::channels::{protobuf_schema, ANALYTIC_TOPIC, TOPICS};
    use super::super::messages::{
        location_fix, FrameTransform, FrameTransforms, Quaternion, Vector3, TIMESTAMP_TYPE,
    };
    use super::*;
    use prost::Message as _;
    use prost_types::field_descriptor_proto::{Label, Type};
    use prost_types::{DescriptorProto, FileDescriptorSet};
    use serde_json::json;
    use sins_core::attitude::Euler;
    use sins_core::earth::Position;
    use sins_core::frames::{Vec3, N};

    /// Every message type of a set by full name (no leading dot), nested ones included.
    fn messages(set: &FileDescriptorSet) -> BTreeMap<String, DescriptorProto> {
        fn walk(scope: &str, m: &DescriptorProto, out: &mut BTreeMap<String, DescriptorProto>) {
            let full = format!("{scope}.{}", m.name());
            for n in &m.nested_type {
                walk(&full, n, out);
            }
            out.insert(full, m.clone());
        }
        let mut out = BTreeMap::new();
        for f in &set.file {
            for m in &f.message_type {
                walk(f.package(), m, &mut out);
            }
        }
        out
    }

    /// Every enum type of a set by full name.
    fn enums(set: &FileDescriptorSet) -> Vec<String> {
        fn walk(scope: &str, m: &DescriptorProto, out: &mut Vec<String>) {
            let full = format!("{scope}.{}", m.name());
            out.extend(m.enum_type.iter().map(|e| format!("{full}.{}", e.name())));
            for n in &m.nested_type {
                walk(&full, n, out);
            }
        }
        let mut out = Vec::new();
        for f in &set.file {
            out.extend(
                f.enum_type
                    .iter()
                    .map(|e| format!("{}.{}", f.package(), e.name())),
            );
            for m in &f.message_type {
                walk(f.package(), m, &mut out);
            }
        }
        out
    }

    /// Each channel's schema, decoded by prost (an implementation independent of this
    /// module's): a valid set that defines its message, names only types it defines, lists
    /// every file a file depends on before it, and declares each field number once.
    #[test]
    fn every_channel_schema_is_a_complete_file_descriptor_set() {
        for (topic, name, _) in TOPICS.into_iter().chain([ANALYTIC_TOPIC]) {
            let bytes = protobuf_schema(name).unwrap_or_else(|| panic!("{topic}: no schema"));
            let set =
                FileDescriptorSet::decode(&bytes[..]).unwrap_or_else(|e| panic!("{topic}: {e}"));
            let msgs = messages(&set);
            let enums = enums(&set);
            assert!(
                msgs.contains_key(name),
                "{topic}: `{name}` is not in its set"
            );
            let mut seen = Vec::new();
            for f in &set.file {
                assert_eq!(f.syntax(), "proto3", "{topic}: {}", f.name());
                for d in &f.dependency {
                    assert!(
                        seen.contains(&d.as_str()),
                        "{topic}: {} needs {d} first",
                        f.name()
                    );
                }
                seen.push(f.name());
            }
            for (m, d) in &msgs {
                let mut numbers: Vec<i32> = d.field.iter().map(|f| f.number()).collect();
                numbers.sort_unstable();
                numbers.dedup();
                assert_eq!(
                    numbers.len(),
                    d.field.len(),
                    "{topic}: {m} repeats a number"
                );
                for f in &d.field {
                    if let Some(t) = f.type_name.as_deref() {
                        let t = t.strip_prefix('.').expect("fully qualified");
                        assert!(
                            msgs.contains_key(t) || enums.iter().any(|e| e == t),
                            "{topic}: {m}.{} names `{t}`, which the set does not define",
                            f.name()
                        );
                    }
                }
            }
            // This module's parser reads the same set.
            let parsed = Schema::parse(&bytes).unwrap_or_else(|e| panic!("{topic}: {e}"));
            assert!(parsed.has(name), "{topic}");
        }
    }

    /// This project's messages: the protobuf fields are the JSON schema's properties, in the
    /// same order, numbered 1.. (timestamp first), doubles except the timestamp, and the two
    /// increments repeated; none optional, so the set needs no one-of declarations.
    #[test]
    fn the_sinsrot_descriptors_have_the_json_field_names() {
        for (topic, name, json_schema) in TOPICS.into_iter().chain([ANALYTIC_TOPIC]) {
            if !name.starts_with("sinsrot.") {
                continue;
            }
            let set = FileDescriptorSet::decode(&protobuf_schema(name).expect("schema")[..])
                .expect("decodes");
            let m = &messages(&set)[name];
            let props: Vec<String> = serde_json::from_str::<serde_json::Value>(json_schema)
                .expect("json")["properties"]
                .as_object()
                .expect("properties")
                .keys()
                .cloned()
                .collect();
            let fields: Vec<String> = m.field.iter().map(|f| f.name().to_string()).collect();
            assert_eq!(fields, props, "{topic}");
            for (k, f) in m.field.iter().enumerate() {
                assert_eq!(f.number(), k as i32 + 1, "{topic}: {}", f.name());
                assert!(
                    f.proto3_optional.is_none() && f.oneof_index.is_none(),
                    "{topic}"
                );
                if f.name() == "timestamp" {
                    assert_eq!(f.r#type(), Type::Message);
                    assert_eq!(f.type_name(), format!(".{TIMESTAMP_TYPE}"));
                } else {
                    assert_eq!(f.r#type(), Type::Double, "{topic}: {}", f.name());
                    let repeated = f.name().starts_with("delta_");
                    assert_eq!(
                        f.label() == Label::Repeated,
                        repeated,
                        "{topic}: {}",
                        f.name()
                    );
                }
                assert_eq!(f.json_name(), json_name(f.name()));
            }
        }
    }

    /// Foxglove's published sets against the field lists the writer uses: every field
    /// written has Foxglove's number, label and type, nested Vector3 and Quaternion
    /// included, and every field not written (`color`, `metadata`) has presence or is
    /// repeated, so that leaving it out is valid. The timestamp file of this project's sets
    /// is Foxglove's, less its language options.
    #[test]
    fn the_writer_uses_foxglove_field_numbers() {
        let d = std::f64::consts::PI / 180.0;
        let pos = Position {
            lat: 0.3,
            lon: 1.9,
            height: 5.0,
        };
        let fix = location_fix(
            Time { sec: 1, nsec: 2 },
            &Euler::new(0.1 * d, 0.2 * d, 0.3 * d),
            &Vec3::<N>::new(1.0, 2.0, 3.0),
            &pos,
        );
        let pose = FrameTransform {
            timestamp: Time { sec: 1, nsec: 2 },
            parent_frame_id: "enu",
            child_frame_id: "x",
            translation: Vector3::from([1.0, 2.0, 3.0]),
            rotation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            },
        };
        let poses = [FrameTransform { ..pose }, FrameTransform { ..pose }];
        let tf = FrameTransforms { transforms: &poses };
        let lists = [
            ("foxglove.LocationFix", described_fields(&fix)),
            ("foxglove.FrameTransform", described_fields(&pose)),
            // `/tf`: its `transforms` and, nested, the same FrameTransform fields.
            ("foxglove.FrameTransforms", described_fields(&tf)),
        ];
        for (name, (top, nested)) in lists {
            let set = FileDescriptorSet::decode(&protobuf_schema(name).expect("schema")[..])
                .expect("set");
            let msgs = messages(&set);
            let check = |type_name: &str, list: &[DescribedField]| {
                let m = &msgs[type_name];
                for (fname, number, repeated, ty, tname) in list {
                    let f = m
                        .field
                        .iter()
                        .find(|f| f.name() == fname)
                        .unwrap_or_else(|| panic!("{type_name} has no field `{fname}`"));
                    assert_eq!(f.number(), *number as i32, "{type_name}.{fname}");
                    assert_eq!(
                        f.label() == Label::Repeated,
                        *repeated,
                        "{type_name}.{fname}"
                    );
                    assert_eq!(f.r#type() as i32 as u64, *ty, "{type_name}.{fname}");
                    if *ty == TYPE_MESSAGE {
                        assert_eq!(f.type_name(), format!(".{tname}"), "{type_name}.{fname}");
                    }
                    // `optional` in Foxglove's file is what the writer writes as present.
                    if *ty == TYPE_DOUBLE && !repeated {
                        let written_always = f.proto3_optional();
                        let mut probe = Describe::default();
                        match type_name {
                            "foxglove.LocationFix" => fix.fields(&mut probe),
                            "foxglove.FrameTransforms" => tf.fields(&mut probe),
                            _ => pose.fields(&mut probe),
                        }
                        if let Some(p) = probe.0.iter().find(|p| p.name == *fname) {
                            assert_eq!(p.proto3_optional, written_always, "{type_name}.{fname}");
                        }
                    }
                }
                for f in &m.field {
                    if !list.iter().any(|(n, ..)| n == f.name()) {
                        assert!(
                            f.proto3_optional() || f.label() == Label::Repeated,
                            "{type_name}.{} is not written but has no presence",
                            f.name()
                        );
                    }
                }
            };
            check(name, &top);
            for (t, list) in &nested {
                check(t, list);
            }
            // The timestamp: seconds int64 = 1, nanos int32 = 2, in both kinds of set.
            let ts = &msgs[TIMESTAMP_TYPE];
            let ours = FileDescriptorSet::decode(
                &protobuf_schema("sinsrot.Turntable").expect("schema")[..],
            )
            .expect("set");
            let our_ts = &messages(&ours)[TIMESTAMP_TYPE];
            assert_eq!(ts.field, our_ts.field);
            assert_eq!(ts.field[0].r#type(), Type::Int64);
            assert_eq!(ts.field[1].r#type(), Type::Int32);
        }
    }

    /// A hand-made set and message exercise what the writer does not write: proto2
    /// presence, an enum, negative, zigzag, fixed and float values, packed and unpacked
    /// repeated fields, bytes, a nested message twice, an unknown field.
    #[test]
    fn any_message_decodes_with_proto3_defaults_and_leaves_out_non_finite_numbers() {
        use super::super::wire::{put_len_delimited, I32};
        let field = |name: &str, number: u32, label: u64, ty: u64, type_name: &str| {
            let mut b = Vec::new();
            put_string(&mut b, FIELD_NAME, name);
            put_uint(&mut b, FIELD_NUMBER, u64::from(number));
            put_uint(&mut b, FIELD_LABEL, label);
            put_uint(&mut b, FIELD_TYPE, ty);
            if !type_name.is_empty() {
                put_string(&mut b, FIELD_TYPE_NAME, type_name);
            }
            b
        };
        let (o, r) = (LABEL_OPTIONAL, LABEL_REPEATED);
        let mut msg = Vec::new();
        put_string(&mut msg, MESSAGE_NAME, "M");
        for f in [
            field("d", 1, o, TYPE_DOUBLE, ""),
            field("absent", 2, o, TYPE_DOUBLE, ""),
            field("i", 3, o, TYPE_INT32, ""),
            field("s", 4, o, TYPE_SINT64, ""),
            field("f", 5, o, TYPE_FLOAT, ""),
            field("packed", 6, r, TYPE_DOUBLE, ""),
            field("unpacked", 7, r, TYPE_UINT32, ""),
            field("b", 8, o, TYPE_BYTES, ""),
            field("t", 9, o, TYPE_MESSAGE, ".p.M.T"),
            field("no_t", 10, o, TYPE_MESSAGE, ".p.M.T"),
            field("e", 11, o, TYPE_ENUM, ".p.E"),
            field("flag", 12, o, TYPE_BOOL, ""),
            field("nan", 13, o, TYPE_DOUBLE, ""),
            field("text", 14, o, TYPE_STRING, ""),
        ] {
            put_len_delimited(&mut msg, MESSAGE_FIELD, |b| b.extend_from_slice(&f));
        }
        put_len_delimited(&mut msg, MESSAGE_NESTED_TYPE, |b| {
            put_string(b, MESSAGE_NAME, "T");
            let f = field("x", 1, o, TYPE_FIXED64, "");
            put_len_delimited(b, MESSAGE_FIELD, |b| b.extend_from_slice(&f));
        });
        let mut set = Vec::new();
        put_len_delimited(&mut set, SET_FILE, |b| {
            put_string(b, FILE_NAME, "p.proto");
            put_string(b, FILE_PACKAGE, "p");
            put_len_delimited(b, FILE_MESSAGE_TYPE, |b| b.extend_from_slice(&msg));
            put_string(b, FILE_SYNTAX, "proto3");
        });
        let schema = Schema::parse(&set).expect("parses");
        assert_eq!(schema.number_fields("p.M"), ["d", "absent", "f", "nan"]);

        let mut m = Vec::new();
        put_tag(&mut m, 1, I64);
        m.extend_from_slice(&(-0.0f64).to_le_bytes());
        put_uint(&mut m, 3, -5i64 as u64); // int32 −5, ten bytes
        put_uint(&mut m, 4, 7); // sint64 zigzag 7 = −4
        put_tag(&mut m, 5, I32);
        m.extend_from_slice(&1.5f32.to_le_bytes());
        put_len_delimited(&mut m, 6, |b| {
            for x in [1.0, f64::NAN, 3.0] {
                b.extend_from_slice(&f64::to_le_bytes(x));
            }
        });
        put_uint(&mut m, 7, 4);
        put_uint(&mut m, 7, 5);
        put_len_delimited(&mut m, 8, |b| b.extend_from_slice(b"hi!?"));
        put_len_delimited(&mut m, 9, |b| {
            put_tag(b, 1, I64);
            b.extend_from_slice(&1u64.to_le_bytes());
        });
        put_len_delimited(&mut m, 9, |b| {
            put_tag(b, 1, I64);
            b.extend_from_slice(&9u64.to_le_bytes());
        });
        put_uint(&mut m, 99, 1); // unknown: skipped
        put_uint(&mut m, 11, 2);
        put_tag(&mut m, 13, I64);
        m.extend_from_slice(&f64::INFINITY.to_le_bytes());
        let v = schema.decode("p.M", &m).expect("decodes");
        let want = json!({
            "d": -0.0, "absent": 0.0, "i": -5, "s": -4, "f": 1.5,
            "packed": [1.0, null, 3.0], "unpacked": [4, 5], "b": "aGkhPw==",
            "t": {"x": 9}, "e": 2, "flag": false, "text": ""
        });
        assert_eq!(v.to_string(), want.to_string(), "values and field order");
        assert!(v["d"].as_f64().expect("d").is_sign_negative());

        // Malformed messages and sets are errors, not panics.
        for bad in [&[0x09u8, 1, 2][..], &[0x0b], &[0x4a, 5, 0x09]] {
            assert!(schema.decode("p.M", bad).is_err(), "{bad:?}");
        }
        assert!(schema.decode("p.Nope", &[]).is_err());
        assert!(Schema::parse(&[0x0a, 3, 0x22, 1]).is_err());
        // A message type that contains itself, nested deeper than the limit.
        let mut deep = Vec::new();
        for _ in 0..=MAX_DEPTH + 1 {
            let mut outer = Vec::new();
            put_len_delimited(&mut outer, 9, |b| b.extend_from_slice(&deep));
            deep = outer;
        }
        let mut rec = Vec::new();
        put_string(&mut rec, MESSAGE_NAME, "R");
        let f = field("t", 9, o, TYPE_MESSAGE, ".p.R");
        put_len_delimited(&mut rec, MESSAGE_FIELD, |b| b.extend_from_slice(&f));
        let mut set = Vec::new();
        put_len_delimited(&mut set, SET_FILE, |b| {
            put_string(b, FILE_PACKAGE, "p");
            put_len_delimited(b, FILE_MESSAGE_TYPE, |b| b.extend_from_slice(&rec));
            put_string(b, FILE_SYNTAX, "proto3");
        });
        let schema = Schema::parse(&set).expect("parses");
        let e = schema.decode("p.R", &deep).expect_err("too deep");
        assert!(e.contains("nested deeper"), "{e}");
    }

    #[test]
    fn base64_and_json_names_are_the_standard_ones() {
        // RFC 4648 §10 test vectors.
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
        assert_eq!(json_name("heading_err_deg_sigma"), "headingErrDegSigma");
        assert_eq!(json_name("x"), "x");
    }
}
