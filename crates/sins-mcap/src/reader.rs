//! Reading a log back: every message by topic, and the metadata records.
//!
//! Protobuf messages are decoded by `prost-reflect` with this build's descriptor set of the
//! schema their channel names (one of a sinsrot log's; the file's own set is not trusted:
//! a malformed one could make the decoder panic) and given as the JSON value
//! the JSON encoding of earlier versions had (see [`to_json`]); JSON logs of earlier
//! versions still read, into the same values, every double bit for bit.
//!
//! The in-memory forms take any bytes and return an error for anything that is not a
//! complete MCAP file of JSON or protobuf messages; they do not panic.

use crate::channels::{protobuf_schema, ANALYTIC_TOPIC, PROTOBUF_ENCODING, TOPICS};
use crate::error::Error;
use mcap::records::{op, Record};
use mcap::sans_io::{LinearReadEvent, LinearReaderOptions};
use mcap::McapError;
use prost_reflect::{
    DescriptorPool, DynamicMessage, Kind, MapKey, MessageDescriptor, ReflectMessage,
};
use serde_json::{Map, Value};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Every message of a log by topic: topic → (log time in seconds, message as JSON), in
/// log-time order.
pub type Topics = BTreeMap<String, Vec<(f64, serde_json::Value)>>;

/// The metadata records of a log: record name → key → value.
pub type MetadataRecords = BTreeMap<String, BTreeMap<String, String>>;

/// One topic of a log, as [`log_from_bytes`] reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct TopicLog {
    /// The topic.
    pub topic: String,
    /// The top-level number fields its schema declares (a JSON schema's `"type": "number"`
    /// properties, a protobuf message's singular `double` and `float` fields): a message
    /// may leave one out (a value that is not finite), and a reader of columns fills it.
    pub number_fields: Vec<String>,
    /// (log time in nanoseconds, message as JSON), in log-time order.
    pub messages: Vec<(u64, serde_json::Value)>,
}

/// The longest record the reader accepts, bytes, if the file is shorter. No record can be
/// longer than its file except inside a compressed chunk; there the sink writes messages of
/// about a kilobyte and other writers chunks of a few MiB, so 64 MiB passes every real log
/// and bounds what a corrupt length can make the reader allocate (mcap's `MessageStream`
/// sets no bound there and allocates what a corrupt length declares: exabytes, an abort).
const MAX_RECORD_BYTES: usize = sins_core::limits::MAX_MCAP_RECORD_BYTES as usize;

/// The whole file at `path`, read by the bounded reader (a regular file to its length, a
/// pipe within `MAX_PIPED_MCAP_BYTES`, a device or directory refused); a refused or
/// unreadable file is a usage error naming it.
fn read_file(path: &Path) -> Result<Vec<u8>, Error> {
    sins_core::limits::read_bounded(path, sins_core::limits::InputKind::Mcap).map_err(Error::from)
}

/// A usage error unless `bytes` starts like an MCAP file.
fn check_magic(bytes: &[u8], name: &str) -> Result<(), Error> {
    if bytes.starts_with(mcap::MAGIC) {
        Ok(())
    } else {
        Err(Error::usage(format!(
            "`{name}` is not a complete MCAP file: it does not begin with the MCAP magic bytes"
        )))
    }
}

fn invalid(name: &str, e: McapError) -> Error {
    Error::usage(format!("`{name}` is not a complete MCAP file: {e}"))
}

/// Every message of an MCAP file written by [`McapSink`](super::McapSink), by topic (see
/// [`Topics`]). The file is read whole. A file that is not MCAP, is incomplete, or has a
/// message that is neither JSON nor protobuf with its descriptor set is a usage error
/// naming it.
pub fn read_topics(path: &Path) -> Result<Topics, Error> {
    topics_from_bytes(&read_file(path)?, &path.display().to_string())
}

/// [`read_topics`] with only the messages of the topics in `wanted` decoded and kept (the
/// file is checked as by [`read_topics`]): `sinsrot plot` reads `/errors` and `/analytic`
/// of a log whose other channels hold seven messages in eight, which decoded whole took
/// 0.9 GB for a 1 h log.
pub fn read_topics_of(path: &Path, wanted: &[&str]) -> Result<Topics, Error> {
    topics_of_log(log_of_topics(
        &read_file(path)?,
        &path.display().to_string(),
        Some(wanted),
    )?)
}

/// [`read_topics`] of a log held in memory; `name` names it in errors. Any bytes are
/// accepted: what is not a complete MCAP file of JSON or protobuf messages is an error, not
/// a panic.
pub fn topics_from_bytes(bytes: &[u8], name: &str) -> Result<Topics, Error> {
    topics_of_log(log_from_bytes(bytes, name)?)
}

/// The topics with messages of a log, their times in seconds.
fn topics_of_log(log: Vec<TopicLog>) -> Result<Topics, Error> {
    Ok(log
        .into_iter()
        .filter(|t| !t.messages.is_empty())
        .map(|t| {
            let msgs = t
                .messages
                .into_iter()
                .map(|(ns, v)| (ns as f64 * 1e-9, v))
                .collect();
            (t.topic, msgs)
        })
        .collect())
}

/// Every topic of an MCAP file (see [`TopicLog`]), in the order of their first channel's
/// id, a topic without messages included. Errors as [`read_topics`].
pub fn read_log(path: &Path) -> Result<Vec<TopicLog>, Error> {
    log_from_bytes(&read_file(path)?, &path.display().to_string())
}

/// Message encoding of the JSON logs earlier versions wrote (`--mcap-encoding json`).
const MESSAGE_ENCODING: &str = "json";
/// Schema encoding of those logs.
const SCHEMA_ENCODING: &str = "jsonschema";

/// How the messages of one channel are decoded.
enum Decoder {
    Json,
    /// The message's descriptor, from its channel's descriptor set.
    Protobuf(MessageDescriptor),
    /// Not at all: the error a message on the channel is (a channel without messages is
    /// not an error).
    Refuse(Error),
}

/// [`read_log`] of a log held in memory; `name` names it in errors. Any bytes are accepted.
///
/// The messages are linked to their channels with the checks of mcap's `MessageStream`
/// (a schema or channel redefined differently, a channel of an unknown schema, a message
/// of an unknown channel are errors); the summary after the data end record is not
/// re-checked.
pub fn log_from_bytes(bytes: &[u8], name: &str) -> Result<Vec<TopicLog>, Error> {
    log_of_topics(bytes, name, None)
}

/// [`log_from_bytes`], decoding and keeping only the messages of the topics in `wanted`
/// (all if `None`; the other topics are listed without messages); every record is checked
/// either way.
pub fn log_of_topics(
    bytes: &[u8],
    name: &str,
    wanted: Option<&[&str]>,
) -> Result<Vec<TopicLog>, Error> {
    check_chunk_framing(bytes, name)?;
    let mut channels = mcap::read::ChannelAccumulator::default();
    let mut past_data_end = false;
    // Per topic: its first channel id, the number fields of its schema, its messages.
    let mut topics: Vec<(u16, TopicLog)> = Vec::new();
    let mut topic_index: HashMap<String, usize> = HashMap::new();
    // Per channel id: its topic's index and its decoder. Per schema id: the parsed schema.
    let mut decoders: HashMap<u16, (usize, Decoder)> = HashMap::new();
    let mut schemas: HashMap<u16, DescriptorPool> = HashMap::new();
    for_each_record(bytes, name, true, |opcode, body| {
        if past_data_end {
            return Ok(());
        }
        let parse = || mcap::parse_record(opcode, body).map_err(|e| invalid(name, e));
        match opcode {
            // A chunk may not hold a data end record (MCAP specification).
            op::DATA_END => past_data_end = true,
            op::SCHEMA => {
                if let Record::Schema { header, data } = parse()? {
                    channels
                        .add_schema_from_slice(header, &data)
                        .map_err(|e| invalid(name, e))?;
                }
            }
            op::CHANNEL => {
                if let Record::Channel(c) = parse()? {
                    let id = c.id;
                    channels.add_channel(c).map_err(|e| invalid(name, e))?;
                    if decoders.contains_key(&id) {
                        return Ok(()); // the same channel again (checked equal above)
                    }
                    let Some(channel) = channels.get(id) else {
                        return Ok(());
                    };
                    let topic = channel.topic.clone();
                    let (decoder, numbers) = decoder(&channel, &mut schemas, name)
                        .unwrap_or_else(|e| (Decoder::Refuse(e), Vec::new()));
                    let i = *topic_index.entry(topic.clone()).or_insert_with(|| {
                        topics.push((
                            id,
                            TopicLog {
                                topic,
                                number_fields: numbers,
                                messages: Vec::new(),
                            },
                        ));
                        topics.len() - 1
                    });
                    topics[i].0 = topics[i].0.min(id);
                    decoders.insert(id, (i, decoder));
                }
            }
            op::MESSAGE => {
                if let Record::Message { header, data } = parse()? {
                    let Some((i, decoder)) = decoders.get(&header.channel_id) else {
                        return Err(invalid(
                            name,
                            McapError::UnknownChannel(header.sequence, header.channel_id),
                        ));
                    };
                    let topic = &topics[*i].1.topic;
                    if wanted.is_some_and(|w| !w.contains(&topic.as_str())) {
                        return Ok(());
                    }
                    let v = match decoder {
                        Decoder::Json => serde_json::from_slice(&data).map_err(|e| {
                            Error::usage(format!(
                                "`{name}`: a message on `{topic}` is not JSON: {e}"
                            ))
                        })?,
                        Decoder::Protobuf(message) => {
                            let m = DynamicMessage::decode(message.clone(), &data[..]).map_err(
                                |e| {
                                    Error::usage(format!(
                                        "`{name}`: a message on `{topic}` is not a valid \
                                         protobuf `{}`: {e}",
                                        message.full_name()
                                    ))
                                },
                            )?;
                            to_json(&m)
                        }
                        Decoder::Refuse(e) => return Err(e.clone()),
                    };
                    topics[*i].1.messages.push((header.log_time, v));
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    topics.sort_by_key(|(id, _)| *id);
    Ok(topics
        .into_iter()
        .map(|(_, mut t)| {
            // The sink writes in time order; a stable sort keeps that and orders other files.
            t.messages.sort_by_key(|(ns, _)| *ns);
            t
        })
        .collect())
}

/// The decoder of `channel`'s messages and the number fields of its schema; a usage error
/// naming `name` for an encoding the reader does not read or a protobuf channel without a
/// valid descriptor set.
fn decoder(
    channel: &mcap::Channel<'_>,
    schemas: &mut HashMap<u16, DescriptorPool>,
    name: &str,
) -> Result<(Decoder, Vec<String>), Error> {
    let topic = &channel.topic;
    match channel.message_encoding.as_str() {
        MESSAGE_ENCODING => {
            let numbers = channel
                .schema
                .as_ref()
                .filter(|s| s.encoding == SCHEMA_ENCODING)
                .map(|s| json_number_fields(&s.data))
                .unwrap_or_default();
            Ok((Decoder::Json, numbers))
        }
        PROTOBUF_ENCODING => {
            let bad = |why: String| Error::usage(format!("`{name}`: topic `{topic}`: {why}"));
            let s = channel
                .schema
                .as_ref()
                .filter(|s| s.encoding == PROTOBUF_ENCODING)
                .ok_or_else(|| bad("protobuf messages without a protobuf schema".into()))?;
            // The messages are decoded with this build's own descriptor set of the schema the
            // channel names, never with the one the file carries: a descriptor set is code
            // for the decoder, and a malformed one can make prost-reflect panic (the fuzzer
            // found an index out of bounds in its error path). A log of this or an earlier
            // version names one of these schemas, whose field numbers have never changed.
            let pool = match schemas.get(&s.id) {
                Some(p) => p.clone(),
                None => {
                    let set = protobuf_schema(&s.name).ok_or_else(|| {
                        bad(format!(
                            "schema `{}` is not one of a sinsrot log's ({})",
                            s.name,
                            known_schemas()
                        ))
                    })?;
                    let p = DescriptorPool::decode(set)
                        .map_err(|e| bad(format!("this build's schema `{}`: {e}", s.name)))?;
                    schemas.insert(s.id, p.clone());
                    p
                }
            };
            let Some(message) = pool.get_message_by_name(&s.name) else {
                return Err(bad(format!(
                    "its schema does not define the message `{}`",
                    s.name
                )));
            };
            let numbers = message
                .fields()
                .filter(|f| !f.is_list() && !f.is_map())
                .filter(|f| matches!(f.kind(), Kind::Double | Kind::Float))
                .map(|f| f.name().to_string())
                .collect();
            Ok((Decoder::Protobuf(message), numbers))
        }
        other => Err(Error::usage(format!(
            "`{name}`: topic `{topic}` has message encoding `{other}`, expected \
             `{PROTOBUF_ENCODING}` or `{MESSAGE_ENCODING}`"
        ))),
    }
}

/// The schema names a sinsrot log uses, for an error message.
fn known_schemas() -> String {
    let mut names: Vec<&str> = TOPICS
        .iter()
        .chain(core::iter::once(&ANALYTIC_TOPIC))
        .map(|(_, schema)| *schema)
        .collect();
    names.sort_unstable();
    names.dedup();
    names.join(", ")
}

/// A decoded protobuf message as the JSON value the JSON encoding of the same message had:
///
/// - fields in declaration order; a proto3 scalar that is absent is its default (0,
///   false, ""), a field with presence (message, `optional`, one-of member, proto2) that
///   is absent is left out, and so is a repeated field without elements;
/// - a double or float that is not finite is left out (JSON has no NaN; the JSON
///   encoding left it out too), `null` inside a repeated field;
/// - `google.protobuf.Timestamp` and `Duration` are Foxglove's `{"sec", "nsec"}`;
/// - 64-bit integers and enums are numbers, bytes base64 text, a map an object.
fn to_json(m: &DynamicMessage) -> Value {
    let d = m.descriptor();
    if matches!(
        d.full_name(),
        "google.protobuf.Timestamp" | "google.protobuf.Duration"
    ) {
        let get = |field: &str| {
            m.get_field_by_name(field)
                .map(|v| value_json(&v).unwrap_or(Value::from(0)))
                .unwrap_or(Value::from(0))
        };
        let mut t = Map::with_capacity(2);
        t.insert("sec".to_string(), get("seconds"));
        t.insert("nsec".to_string(), get("nanos"));
        return Value::Object(t);
    }
    let mut out = Map::with_capacity(d.fields().len());
    // In declaration order, as the JSON encoding wrote them (`fields()` is by number).
    let declared = d.descriptor_proto().field.iter();
    for f in declared.filter_map(|f| d.get_field(f.number() as u32)) {
        if (f.supports_presence() || f.is_list() || f.is_map()) && !m.has_field(&f) {
            continue;
        }
        if let Some(v) = value_json(&m.get_field(&f)) {
            out.insert(f.name().to_string(), v);
        }
    }
    Value::Object(out)
}

/// One field's value as JSON; `None` for a double or float that is not finite.
fn value_json(v: &prost_reflect::Value) -> Option<Value> {
    use prost_reflect::Value as V;
    let finite = |x: f64| x.is_finite().then(|| Value::from(x));
    Some(match v {
        V::F64(x) => return finite(*x),
        V::F32(x) => return finite(f64::from(*x)),
        V::Bool(b) => Value::from(*b),
        V::I32(x) => Value::from(*x),
        V::I64(x) => Value::from(*x),
        V::U32(x) => Value::from(*x),
        V::U64(x) => Value::from(*x),
        V::EnumNumber(x) => Value::from(*x),
        V::String(s) => Value::from(s.as_str()),
        V::Bytes(b) => Value::from(base64(b)),
        V::Message(m) => to_json(m),
        V::List(xs) => Value::Array(
            xs.iter()
                .map(|x| value_json(x).unwrap_or(Value::Null))
                .collect(),
        ),
        V::Map(entries) => Value::Object(
            entries
                .iter()
                .map(|(k, x)| {
                    let key = match k {
                        MapKey::Bool(b) => b.to_string(),
                        MapKey::I32(x) => x.to_string(),
                        MapKey::I64(x) => x.to_string(),
                        MapKey::U32(x) => x.to_string(),
                        MapKey::U64(x) => x.to_string(),
                        MapKey::String(s) => s.clone(),
                    };
                    (key, value_json(x).unwrap_or(Value::Null))
                })
                .collect(),
        ),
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
                out.push(char::from(A[(n >> (18 - 6 * k)) as usize & 63]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The top-level `"type": "number"` properties of a JSON schema (none if it is not one).
fn json_number_fields(schema: &[u8]) -> Vec<String> {
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(schema) else {
        return Vec::new();
    };
    v.get("properties")
        .and_then(serde_json::Value::as_object)
        .map(|props| {
            props
                .iter()
                .filter(|(_, p)| {
                    p.get("type").and_then(serde_json::Value::as_str) == Some("number")
                })
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default()
}

/// The metadata records of an MCAP file (see [`MetadataRecords`]; a later record with the same name
/// replaces an earlier one). A file that is not MCAP is a usage error naming it.
pub fn read_metadata(path: &Path) -> Result<MetadataRecords, Error> {
    metadata_from_bytes(&read_file(path)?, &path.display().to_string())
}

/// [`read_metadata`] of a log held in memory; `name` names it in errors. Any bytes are
/// accepted: what is not a complete MCAP file is an error, not a panic.
pub fn metadata_from_bytes(bytes: &[u8], name: &str) -> Result<MetadataRecords, Error> {
    let mut out = BTreeMap::new();
    for_each_record(bytes, name, false, |opcode, body| {
        if opcode == op::METADATA {
            if let Record::Metadata(m) =
                mcap::parse_record(opcode, body).map_err(|e| invalid(name, e))?
            {
                out.insert(m.name, m.metadata);
            }
        }
        Ok(())
    })?;
    Ok(out)
}

/// Calls `f(opcode, body)` on every record of an MCAP file in file order, the records inside
/// the chunks in place of the chunks if `flatten`; a usage error naming `name` if the file
/// does not begin with the MCAP magic or its framing is broken (a record runs past the end
/// of the file, the end magic is missing, ...).
///
/// This drives mcap's sans-io reader rather than its `MessageStream` and `LinearReader`
/// because those cannot be given arbitrary bytes: `MessageStream` sets no bound on the
/// length that a record inside a compressed chunk declares, and allocates that length
/// before decompressing (a few corrupt bytes ask for exabytes), and both parse every record,
/// where `parse_record` panics on an attachment shorter than its header. Here every record
/// is bounded by [`MAX_RECORD_BYTES`] or the file's length, whichever is larger, and the
/// callers parse only the records they read.
fn for_each_record(
    bytes: &[u8],
    name: &str,
    flatten: bool,
    mut f: impl FnMut(u8, &[u8]) -> Result<(), Error>,
) -> Result<(), Error> {
    check_magic(bytes, name)?;
    let options = LinearReaderOptions::default()
        .with_record_length_limit(bytes.len().max(MAX_RECORD_BYTES))
        .with_emit_chunks(!flatten);
    let mut reader = mcap::sans_io::LinearReader::new_with_options(options);
    let mut rest = bytes;
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| invalid(name, e))? {
            LinearReadEvent::ReadRequest(need) => {
                // Zero bytes at the end of the file tell the reader it has ended.
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            LinearReadEvent::Record { opcode, data } => f(opcode, data)?,
        }
    }
    Ok(())
}

/// A usage error naming `name` if a record inside an uncompressed chunk runs past the end of
/// its chunk. mcap's sans-io reader, flattening a chunk, subtracts each such record's length
/// from what is left of the chunk unchecked (an overflow on a corrupt file), so this is
/// checked first, on the chunks whole.
fn check_chunk_framing(bytes: &[u8], name: &str) -> Result<(), Error> {
    // Each record: opcode (1 byte), length (u64 LE), body.
    const OPCODE_LEN: usize = 9;
    for_each_record(bytes, name, false, |opcode, body| {
        if opcode != op::CHUNK {
            return Ok(());
        }
        let data = match mcap::parse_record(opcode, body).map_err(|e| invalid(name, e))? {
            Record::Chunk { header, data } if header.compression.is_empty() => data,
            _ => return Ok(()),
        };
        let mut rest: &[u8] = &data;
        while !rest.is_empty() {
            let len = rest
                .get(1..OPCODE_LEN)
                .and_then(|b| <[u8; 8]>::try_from(b).ok())
                .map(u64::from_le_bytes)
                .filter(|&len| len <= (rest.len() - OPCODE_LEN) as u64);
            let Some(len) = len else {
                return Err(Error::usage(format!(
                    "`{name}` is not a complete MCAP file: a record runs past the end of its \
                     uncompressed chunk"
                )));
            };
            rest = &rest[OPCODE_LEN + len as usize..];
        }
        Ok(())
    })
}
