//! Reading a log back: every message by topic, and the metadata records.
//!
//! The in-memory forms take any bytes and return an error for anything that is not a
//! complete MCAP file of JSON messages; they do not panic.

use super::channels::MESSAGE_ENCODING;
use crate::error::CliError;
use mcap::records::Record;
use mcap::sans_io::LinearReaderOptions;
use mcap::McapError;
use std::collections::BTreeMap;
use std::fs;
use std::io::Cursor;
use std::path::Path;

/// Every message of a log by topic: topic → (log time in seconds, message as JSON), in
/// log-time order.
pub type Topics = BTreeMap<String, Vec<(f64, serde_json::Value)>>;

/// The metadata records of a log: record name → key → value.
pub type MetadataRecords = BTreeMap<String, BTreeMap<String, String>>;

/// The longest record the reader accepts, bytes, if the file is shorter. No record can be
/// longer than its file except inside a compressed chunk; there the sink writes messages of
/// about a kilobyte and other writers chunks of a few MiB, so 64 MiB passes every real log
/// and bounds what a corrupt length can make the reader allocate.
const MAX_RECORD_BYTES: usize = 64 << 20;

/// The whole file at `path`; an unreadable file is a usage error naming it.
fn read_file(path: &Path) -> Result<Vec<u8>, CliError> {
    fs::read(path).map_err(|e| CliError::read(path, &e))
}

/// A usage error unless `bytes` starts like an MCAP file.
fn check_magic(bytes: &[u8], name: &str) -> Result<(), CliError> {
    if bytes.starts_with(mcap::MAGIC) {
        Ok(())
    } else {
        Err(CliError::usage(format!("`{name}` is not an MCAP file")))
    }
}

fn invalid(name: &str, e: McapError) -> CliError {
    CliError::usage(format!("`{name}` is not a complete MCAP file: {e}"))
}

/// Every message of an MCAP file written by [`McapSink`](super::McapSink), by topic (see
/// [`Topics`]). The file is read whole. A file that is not MCAP, is incomplete, or has a
/// message that is not JSON is a usage error naming it.
pub fn read_topics(path: &Path) -> Result<Topics, CliError> {
    topics_from_bytes(&read_file(path)?, &path.display().to_string())
}

/// [`read_topics`] of a log held in memory; `name` names it in errors. Any bytes are
/// accepted: what is not a complete MCAP file of JSON messages is an error, not a panic.
pub fn topics_from_bytes(bytes: &[u8], name: &str) -> Result<Topics, CliError> {
    check_magic(bytes, name)?;
    // mcap's `MessageStream` trusts the record lengths inside a chunk, and a corrupt one made
    // it allocate exabytes (an abort, not an error); the streaming reader takes a limit.
    let options =
        LinearReaderOptions::default().with_record_length_limit(bytes.len().max(MAX_RECORD_BYTES));
    let stream = mcap::io::MessageReader::new_with_options(Cursor::new(bytes), options);
    let mut out: BTreeMap<String, Vec<(u64, serde_json::Value)>> = BTreeMap::new();
    for m in stream {
        let m = m.map_err(|e| invalid(name, e))?;
        let topic = &m.channel.topic;
        if m.channel.message_encoding != MESSAGE_ENCODING {
            return Err(CliError::usage(format!(
                "`{name}`: topic `{topic}` has message encoding `{}`, expected `{MESSAGE_ENCODING}`",
                m.channel.message_encoding
            )));
        }
        let v: serde_json::Value = serde_json::from_slice(&m.data).map_err(|e| {
            CliError::usage(format!("`{name}`: a message on `{topic}` is not JSON: {e}"))
        })?;
        out.entry(topic.clone()).or_default().push((m.log_time, v));
    }
    Ok(out
        .into_iter()
        .map(|(topic, mut msgs)| {
            // The sink writes in time order; a stable sort keeps that and orders other files.
            msgs.sort_by_key(|(t, _)| *t);
            let msgs = msgs
                .into_iter()
                .map(|(ns, v)| (ns as f64 * 1e-9, v))
                .collect();
            (topic, msgs)
        })
        .collect())
}

/// The metadata records of an MCAP file (see [`MetadataRecords`]; a later record with the same name
/// replaces an earlier one). A file that is not MCAP is a usage error naming it.
pub fn read_metadata(path: &Path) -> Result<MetadataRecords, CliError> {
    metadata_from_bytes(&read_file(path)?, &path.display().to_string())
}

/// [`read_metadata`] of a log held in memory; `name` names it in errors. Any bytes are
/// accepted: what is not a complete MCAP file is an error, not a panic.
pub fn metadata_from_bytes(bytes: &[u8], name: &str) -> Result<MetadataRecords, CliError> {
    check_magic(bytes, name)?;
    let reader = mcap::read::LinearReader::new(bytes).map_err(|e| invalid(name, e))?;
    let mut out = BTreeMap::new();
    for r in reader {
        if let Record::Metadata(m) = r.map_err(|e| invalid(name, e))? {
            out.insert(m.name, m.metadata);
        }
    }
    Ok(out)
}
