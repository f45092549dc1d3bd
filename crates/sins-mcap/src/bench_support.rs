//! For `benches/mcap.rs` only (not part of the crate's API): the messages of a log, and
//! this crate's container writing them again at a given zstd level and chunk size, so that
//! the bench can time it against the `mcap` crate's writer on the same messages.

use crate::container::{Container, Options};
use std::collections::BTreeMap;
use std::io;

/// Every record a log's writer is given: schemas, channels and messages, in file order.
#[derive(Clone, Debug, Default)]
pub struct LogRecords {
    /// (id, name, encoding, data).
    pub schemas: Vec<(u16, String, String, Vec<u8>)>,
    /// (id, schema id, topic, message encoding).
    pub channels: Vec<(u16, u16, String, String)>,
    /// (channel id, sequence, log time, data); publish time = log time.
    pub messages: Vec<(u16, u32, u64, Vec<u8>)>,
}

impl LogRecords {
    /// The records of the MCAP file `bytes` (one this crate wrote).
    pub fn of(bytes: &[u8]) -> Result<LogRecords, mcap::McapError> {
        let mut out = LogRecords::default();
        let mut schemas = BTreeMap::new();
        let mut channels = BTreeMap::new();
        for m in mcap::MessageStream::new(bytes)? {
            let m = m?;
            let c = &m.channel;
            if let Some(s) = &c.schema {
                schemas
                    .entry(s.id)
                    .or_insert_with(|| (s.name.clone(), s.encoding.clone(), s.data.to_vec()));
            }
            channels.entry(c.id).or_insert_with(|| {
                (
                    c.schema.as_ref().map_or(0, |s| s.id),
                    c.topic.clone(),
                    c.message_encoding.clone(),
                )
            });
            out.messages
                .push((c.id, m.sequence, m.log_time, m.data.to_vec()));
        }
        out.schemas = schemas
            .into_iter()
            .map(|(id, (n, e, d))| (id, n, e, d))
            .collect();
        out.channels = channels
            .into_iter()
            .map(|(id, (s, t, e))| (id, s, t, e))
            .collect();
        Ok(out)
    }
}

/// `r` written by this crate's container at zstd `level` in chunks of `chunk_bytes`.
pub fn write_with_container(r: &LogRecords, level: i32, chunk_bytes: usize) -> io::Result<Vec<u8>> {
    let mut w = Container::new(Vec::new(), "bench", Options { level, chunk_bytes })?;
    for (id, name, encoding, data) in &r.schemas {
        w.schema(*id, name, encoding, data)?;
    }
    for (id, schema, topic, encoding) in &r.channels {
        w.channel(*id, *schema, topic, encoding)?;
    }
    for (ch, seq, t, data) in &r.messages {
        w.message_with(*ch, *seq, *t, *t, |b| b.extend_from_slice(data))?;
    }
    w.finish()
}
