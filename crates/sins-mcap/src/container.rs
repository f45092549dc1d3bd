//! The MCAP container, written here rather than by the `mcap` crate's `Writer`.
//!
//! Why: a log is a quarter of a million small messages, and the crate's writer hands each
//! message to zstd's streaming compressor in seven small writes (opcode, length, four header
//! fields, data). In a profile of a 1 h run that per-write overhead, and the slower
//! streaming ("extDict") path it forces on zstd, cost more than the compression proper. Here
//! a chunk's records are appended to one buffer, the full chunk is compressed in one call,
//! and that call runs on a thread of the sink's own, overlapping the simulation (the
//! machine's other cores do it; with none free it costs what it would inline). The files
//! are what the crate writes — the same records, chunks, message indexes and summary, with
//! every CRC — and the crate's readers, Python's `mcap` and Foxglove read them (the tests
//! read every index back).
//!
//! Layout (MCAP specification, <https://mcap.dev/spec>): magic, header, the schemas, channels
//! and metadata, then the chunks, each followed by one message index per channel it holds,
//! data end, then the summary (schemas, channels, statistics, chunk indexes, metadata
//! indexes), its summary offsets, footer and magic.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

// Record opcodes.
const HEADER: u8 = 0x01;
const FOOTER: u8 = 0x02;
const SCHEMA: u8 = 0x03;
const CHANNEL: u8 = 0x04;
const MESSAGE: u8 = 0x05;
const CHUNK: u8 = 0x06;
const MESSAGE_INDEX: u8 = 0x07;
const CHUNK_INDEX: u8 = 0x08;
const STATISTICS: u8 = 0x0B;
const METADATA: u8 = 0x0C;
const METADATA_INDEX: u8 = 0x0D;
const SUMMARY_OFFSET: u8 = 0x0E;
const DATA_END: u8 = 0x0F;

/// What shapes the file: compression level and chunk size.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Options {
    /// zstd level of the chunks.
    pub(crate) level: i32,
    /// A chunk is closed once its uncompressed records reach this many bytes.
    pub(crate) chunk_bytes: usize,
}

/// Appends `s` as an MCAP string (u32 length, bytes).
fn put_str(b: &mut Vec<u8>, s: &str) {
    b.extend_from_slice(&(s.len() as u32).to_le_bytes());
    b.extend_from_slice(s.as_bytes());
}

/// Appends a record: opcode, u64 length, body.
fn put_record(b: &mut Vec<u8>, op: u8, body: &[u8]) {
    b.push(op);
    b.extend_from_slice(&(body.len() as u64).to_le_bytes());
    b.extend_from_slice(body);
}

/// Appends an MCAP map of strings (u32 byte length, then key and value of each entry).
fn put_str_map(b: &mut Vec<u8>, m: &BTreeMap<String, String>) {
    let mut body = Vec::new();
    for (k, v) in m {
        put_str(&mut body, k);
        put_str(&mut body, v);
    }
    b.extend_from_slice(&(body.len() as u32).to_le_bytes());
    b.extend_from_slice(&body);
}

/// A writer that counts the bytes it passes on and hashes them (CRC-32), for the offsets
/// and the data section's CRC.
struct Counting<W> {
    inner: W,
    pos: u64,
    crc: crc32fast::Hasher,
}

impl<W: Write> Counting<W> {
    fn put(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.inner.write_all(bytes)?;
        self.pos += bytes.len() as u64;
        self.crc.update(bytes);
        Ok(())
    }
}

/// A full chunk on its way to the compressor: its records and, per channel (in the order
/// of [`Channels::ids`]), the (log time, offset) of each of its messages.
struct Chunk {
    records: Vec<u8>,
    index: Vec<Vec<(u64, u64)>>,
    start: u64,
    end: u64,
}

/// The channels of a file in id order, with their message counts, and where each id is:
/// a message looks its channel up in a table indexed by id rather than in a map (a quarter
/// of a million lookups per run-hour).
#[derive(Default)]
struct Channels {
    /// Channel ids, ascending.
    ids: Vec<u16>,
    /// Messages per channel, in the order of `ids`.
    counts: Vec<u64>,
    /// The position in `ids` of each id (`u32::MAX`: none).
    slot_of: Vec<u32>,
}

impl Channels {
    /// Adds channel `id` (a repeated id is counted once).
    fn add(&mut self, id: u16) {
        if let Err(at) = self.ids.binary_search(&id) {
            self.ids.insert(at, id);
            self.counts.insert(at, 0);
        }
        let top = usize::from(*self.ids.last().unwrap_or(&0));
        self.slot_of = vec![u32::MAX; top + 1];
        for (slot, &i) in self.ids.iter().enumerate() {
            self.slot_of[usize::from(i)] = slot as u32;
        }
    }

    /// Where channel `id` is in `ids`, if it was added.
    #[inline]
    fn slot(&self, id: u16) -> Option<usize> {
        match self.slot_of.get(usize::from(id)) {
            Some(&s) if s != u32::MAX => Some(s as usize),
            _ => None,
        }
    }
}

/// What the compressor thread hands back when the data section is complete.
struct Written<W> {
    out: Counting<W>,
    chunk_indexes: Vec<Vec<u8>>,
}

/// Compresses and writes chunks as they come, in order; hands back each emptied chunk
/// for reuse. Ends when the sender is dropped.
fn compress_chunks<W: Write>(
    mut out: Counting<W>,
    level: i32,
    ids: Vec<u16>,
    jobs: Receiver<Chunk>,
    done: SyncSender<Chunk>,
) -> io::Result<Written<W>> {
    let mut z = zstd::bulk::Compressor::new(level)?;
    let mut compressed = Vec::new();
    let mut chunk_indexes = Vec::new();
    let mut rec = Vec::new();
    while let Ok(mut c) = jobs.recv() {
        compressed.clear();
        compressed.reserve(zstd::zstd_safe::compress_bound(c.records.len()));
        z.compress_to_buffer(&c.records[..], &mut compressed)?;
        let chunk_start = out.pos;
        rec.clear();
        rec.push(CHUNK);
        let body_len = 8 + 8 + 8 + 4 + (4 + 4) + 8 + compressed.len();
        rec.extend_from_slice(&(body_len as u64).to_le_bytes());
        rec.extend_from_slice(&c.start.to_le_bytes());
        rec.extend_from_slice(&c.end.to_le_bytes());
        rec.extend_from_slice(&(c.records.len() as u64).to_le_bytes());
        rec.extend_from_slice(&crc32fast::hash(&c.records).to_le_bytes());
        put_str(&mut rec, "zstd");
        rec.extend_from_slice(&(compressed.len() as u64).to_le_bytes());
        out.put(&rec)?;
        out.put(&compressed)?;
        let chunk_length = out.pos - chunk_start;
        // One message index per channel, in channel order.
        let index_start = out.pos;
        let mut offsets = Vec::new();
        for (&channel, entries) in ids.iter().zip(&c.index).filter(|(_, e)| !e.is_empty()) {
            offsets.push((channel, out.pos));
            rec.clear();
            rec.push(MESSAGE_INDEX);
            rec.extend_from_slice(&((2 + 4 + 16 * entries.len()) as u64).to_le_bytes());
            rec.extend_from_slice(&channel.to_le_bytes());
            rec.extend_from_slice(&((16 * entries.len()) as u32).to_le_bytes());
            for (t, off) in entries {
                rec.extend_from_slice(&t.to_le_bytes());
                rec.extend_from_slice(&off.to_le_bytes());
            }
            out.put(&rec)?;
        }
        let mut ci = Vec::new();
        ci.extend_from_slice(&c.start.to_le_bytes());
        ci.extend_from_slice(&c.end.to_le_bytes());
        ci.extend_from_slice(&chunk_start.to_le_bytes());
        ci.extend_from_slice(&chunk_length.to_le_bytes());
        ci.extend_from_slice(&((offsets.len() * 10) as u32).to_le_bytes());
        for (channel, off) in offsets {
            ci.extend_from_slice(&channel.to_le_bytes());
            ci.extend_from_slice(&off.to_le_bytes());
        }
        ci.extend_from_slice(&(out.pos - index_start).to_le_bytes());
        put_str(&mut ci, "zstd");
        ci.extend_from_slice(&(compressed.len() as u64).to_le_bytes());
        ci.extend_from_slice(&(c.records.len() as u64).to_le_bytes());
        chunk_indexes.push(ci);
        c.records.clear();
        for v in c.index.iter_mut() {
            v.clear();
        }
        // The writer may be gone (dropped unfinished): nothing to hand back to.
        let _ = done.try_send(c);
    }
    Ok(Written { out, chunk_indexes })
}

/// An MCAP file being written to `W`: schemas, channels and metadata first, then messages.
pub(crate) struct Container<W: Write + Send + 'static> {
    options: Options,
    /// The data section before the first chunk, while it is written here.
    out: Option<Counting<W>>,
    /// The compressor thread (once the first chunk is sent) and its channels.
    jobs: Option<SyncSender<Chunk>>,
    done: Option<Receiver<Chunk>>,
    thread: Option<JoinHandle<io::Result<Written<W>>>>,
    /// The chunk being filled.
    chunk: Chunk,
    /// Schema and channel records, repeated in the summary.
    schemas: Vec<Vec<u8>>,
    channels: Vec<Vec<u8>>,
    /// (offset, length, name) of each metadata record.
    metadata: Vec<(u64, u64, String)>,
    /// The channels and their message counts.
    channels_seen: Channels,
    /// First and last log time of the file.
    bounds: Option<(u64, u64)>,
    chunk_count: u32,
}

impl<W: Write + Send + 'static> Container<W> {
    /// Starts a file: magic and header (`library` names the writer).
    pub(crate) fn new(inner: W, library: &str, options: Options) -> io::Result<Self> {
        let mut out = Counting {
            inner,
            pos: 0,
            crc: crc32fast::Hasher::new(),
        };
        out.put(mcap::MAGIC)?;
        let mut body = Vec::new();
        put_str(&mut body, ""); // profile
        put_str(&mut body, library);
        let mut rec = Vec::new();
        put_record(&mut rec, HEADER, &body);
        out.put(&rec)?;
        Ok(Self {
            options,
            out: Some(out),
            jobs: None,
            done: None,
            thread: None,
            chunk: Chunk {
                records: Vec::with_capacity(options.chunk_bytes + 4096),
                index: Vec::new(),
                start: 0,
                end: 0,
            },
            schemas: Vec::new(),
            channels: Vec::new(),
            metadata: Vec::new(),
            channels_seen: Channels::default(),
            bounds: None,
            chunk_count: 0,
        })
    }

    /// The writer before the first chunk; an error after it (schemas, channels and metadata
    /// all come first).
    fn head(&mut self) -> io::Result<&mut Counting<W>> {
        self.out.as_mut().ok_or_else(|| {
            io::Error::other("a schema, channel or metadata record after the first message")
        })
    }

    /// Writes schema `id`.
    pub(crate) fn schema(
        &mut self,
        id: u16,
        name: &str,
        encoding: &str,
        data: &[u8],
    ) -> io::Result<()> {
        let mut body = id.to_le_bytes().to_vec();
        put_str(&mut body, name);
        put_str(&mut body, encoding);
        body.extend_from_slice(&(data.len() as u32).to_le_bytes());
        body.extend_from_slice(data);
        let mut rec = Vec::new();
        put_record(&mut rec, SCHEMA, &body);
        self.head()?.put(&rec)?;
        self.schemas.push(rec);
        Ok(())
    }

    /// Writes channel `id` of `topic` with schema `schema_id`.
    pub(crate) fn channel(
        &mut self,
        id: u16,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
    ) -> io::Result<()> {
        let mut body = id.to_le_bytes().to_vec();
        body.extend_from_slice(&schema_id.to_le_bytes());
        put_str(&mut body, topic);
        put_str(&mut body, message_encoding);
        put_str_map(&mut body, &BTreeMap::new());
        let mut rec = Vec::new();
        put_record(&mut rec, CHANNEL, &body);
        self.head()?.put(&rec)?;
        self.channels.push(rec);
        self.channels_seen.add(id);
        Ok(())
    }

    /// Writes a metadata record.
    pub(crate) fn metadata(
        &mut self,
        name: &str,
        entries: &BTreeMap<String, String>,
    ) -> io::Result<()> {
        let mut body = Vec::new();
        put_str(&mut body, name);
        put_str_map(&mut body, entries);
        let mut rec = Vec::new();
        put_record(&mut rec, METADATA, &body);
        let out = self.head()?;
        let offset = out.pos;
        out.put(&rec)?;
        self.metadata
            .push((offset, rec.len() as u64, name.to_string()));
        Ok(())
    }

    /// Appends a message on `channel` (one written by [`channel`](Self::channel)) whose data
    /// `encode` appends to the buffer it is given, the chunk's own: the message is encoded
    /// in place, not into a buffer of its own and copied (a copy per message was 3% of a
    /// logged run's time).
    pub(crate) fn message_with(
        &mut self,
        channel: u16,
        sequence: u32,
        log_time: u64,
        publish_time: u64,
        encode: impl FnOnce(&mut Vec<u8>),
    ) -> io::Result<()> {
        let Some(slot) = self.channels_seen.slot(channel) else {
            return Err(io::Error::other(format!(
                "a message on unknown channel {channel}"
            )));
        };
        self.channels_seen.counts[slot] += 1;
        let c = &mut self.chunk;
        if c.index.len() < self.channels_seen.ids.len() {
            c.index.resize_with(self.channels_seen.ids.len(), Vec::new);
        }
        if c.records.is_empty() {
            (c.start, c.end) = (log_time, log_time);
        } else {
            c.start = c.start.min(log_time);
            c.end = c.end.max(log_time);
        }
        c.index[slot].push((log_time, c.records.len() as u64));
        let r = &mut c.records;
        let start = r.len();
        r.push(MESSAGE);
        r.extend_from_slice(&0u64.to_le_bytes()); // the length, once the data is in
        r.extend_from_slice(&channel.to_le_bytes());
        r.extend_from_slice(&sequence.to_le_bytes());
        r.extend_from_slice(&log_time.to_le_bytes());
        r.extend_from_slice(&publish_time.to_le_bytes());
        encode(r);
        let len = (r.len() - start - 9) as u64;
        r[start + 1..start + 9].copy_from_slice(&len.to_le_bytes());
        self.bounds = Some(match self.bounds {
            None => (log_time, log_time),
            Some((a, b)) => (a.min(log_time), b.max(log_time)),
        });
        if self.chunk.records.len() >= self.options.chunk_bytes {
            self.send_chunk()?;
        }
        Ok(())
    }

    /// Hands the current chunk to the compressor thread (started on the first call).
    fn send_chunk(&mut self) -> io::Result<()> {
        if self.jobs.is_none() {
            let out = self
                .out
                .take()
                .ok_or_else(|| io::Error::other("the MCAP writer has no file"))?;
            // One chunk compressing, one queued, one filling: memory stays at three chunks.
            let (jobs, rx) = sync_channel::<Chunk>(1);
            let (done_tx, done) = sync_channel::<Chunk>(2);
            let level = self.options.level;
            let ids = self.channels_seen.ids.clone();
            let thread = std::thread::Builder::new()
                .name("mcap-zstd".into())
                .spawn(move || compress_chunks(out, level, ids, rx, done_tx))?;
            (self.jobs, self.done, self.thread) = (Some(jobs), Some(done), Some(thread));
        }
        let empty = self
            .done
            .as_ref()
            .and_then(|d| d.try_recv().ok())
            .unwrap_or_else(|| Chunk {
                records: Vec::with_capacity(self.options.chunk_bytes + 4096),
                index: Vec::new(),
                start: 0,
                end: 0,
            });
        let full = std::mem::replace(&mut self.chunk, empty);
        self.chunk_count += 1;
        let sent = self.jobs.as_ref().map(|j| j.send(full));
        if !matches!(sent, Some(Ok(()))) {
            // The thread has stopped: its error comes with the join.
            return Err(self
                .join()
                .err()
                .unwrap_or_else(|| io::Error::other("the MCAP compressor stopped")));
        }
        Ok(())
    }

    /// Stops the compressor thread and takes the file back with the chunk indexes.
    fn join(&mut self) -> io::Result<(Counting<W>, Vec<Vec<u8>>)> {
        self.jobs = None; // ends the thread's loop
        self.done = None;
        match self.thread.take() {
            None => {
                let out = self
                    .out
                    .take()
                    .ok_or_else(|| io::Error::other("the MCAP writer has no file"))?;
                Ok((out, Vec::new()))
            }
            Some(t) => match t.join() {
                Ok(Ok(w)) => Ok((w.out, w.chunk_indexes)),
                Ok(Err(e)) => Err(e),
                Err(_) => Err(io::Error::other("the MCAP compressor thread panicked")),
            },
        }
    }

    /// Writes the last chunk, data end and the summary; returns the writer.
    pub(crate) fn finish(mut self) -> io::Result<W> {
        if !self.chunk.records.is_empty() {
            self.send_chunk()?;
        }
        let (mut out, chunk_indexes) = self.join()?;
        let crc = std::mem::replace(&mut out.crc, crc32fast::Hasher::new()).finalize();
        let mut rec = Vec::new();
        put_record(&mut rec, DATA_END, &crc.to_le_bytes());
        out.put(&rec)?;

        // The summary, its CRC running from here through the footer's offsets.
        out.crc = crc32fast::Hasher::new();
        let summary_start = out.pos;
        let mut groups: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |out: &mut Counting<W>, op: u8, records: &[Vec<u8>]| -> io::Result<()> {
            if records.is_empty() {
                return Ok(());
            }
            let start = out.pos;
            for r in records {
                out.put(r)?;
            }
            groups.push((op, start, out.pos - start));
            Ok(())
        };
        group(&mut out, SCHEMA, &self.schemas)?;
        group(&mut out, CHANNEL, &self.channels)?;
        let (first, last) = self.bounds.unwrap_or((0, 0));
        let mut st = Vec::new();
        let seen = &self.channels_seen;
        st.extend_from_slice(&seen.counts.iter().sum::<u64>().to_le_bytes());
        st.extend_from_slice(&(self.schemas.len() as u16).to_le_bytes());
        st.extend_from_slice(&(self.channels.len() as u32).to_le_bytes());
        st.extend_from_slice(&0u32.to_le_bytes()); // attachments
        st.extend_from_slice(&(self.metadata.len() as u32).to_le_bytes());
        st.extend_from_slice(&self.chunk_count.to_le_bytes());
        st.extend_from_slice(&first.to_le_bytes());
        st.extend_from_slice(&last.to_le_bytes());
        st.extend_from_slice(&((seen.ids.len() * 10) as u32).to_le_bytes());
        for (id, n) in seen.ids.iter().zip(&seen.counts) {
            st.extend_from_slice(&id.to_le_bytes());
            st.extend_from_slice(&n.to_le_bytes());
        }
        let mut stats = Vec::new();
        put_record(&mut stats, STATISTICS, &st);
        group(&mut out, STATISTICS, &[stats])?;
        let chunk_records: Vec<Vec<u8>> = chunk_indexes
            .iter()
            .map(|body| {
                let mut r = Vec::new();
                put_record(&mut r, CHUNK_INDEX, body);
                r
            })
            .collect();
        group(&mut out, CHUNK_INDEX, &chunk_records)?;
        let metadata_records: Vec<Vec<u8>> = self
            .metadata
            .iter()
            .map(|(offset, length, name)| {
                let mut body = Vec::new();
                body.extend_from_slice(&offset.to_le_bytes());
                body.extend_from_slice(&length.to_le_bytes());
                put_str(&mut body, name);
                let mut r = Vec::new();
                put_record(&mut r, METADATA_INDEX, &body);
                r
            })
            .collect();
        group(&mut out, METADATA_INDEX, &metadata_records)?;
        let summary_offset_start = out.pos;
        for (op, start, len) in groups {
            let mut body = vec![op];
            body.extend_from_slice(&start.to_le_bytes());
            body.extend_from_slice(&len.to_le_bytes());
            let mut r = Vec::new();
            put_record(&mut r, SUMMARY_OFFSET, &body);
            out.put(&r)?;
        }
        let mut footer = vec![FOOTER];
        footer.extend_from_slice(&20u64.to_le_bytes());
        footer.extend_from_slice(&summary_start.to_le_bytes());
        footer.extend_from_slice(&summary_offset_start.to_le_bytes());
        out.put(&footer)?;
        let summary_crc = out.crc.clone().finalize();
        out.put(&summary_crc.to_le_bytes())?;
        out.put(mcap::MAGIC)?;
        Ok(out.inner)
    }
}

impl<W: Write + Send + 'static> Drop for Container<W> {
    /// An unfinished file is left as it is (its owner removes it): the thread is stopped.
    fn drop(&mut self) {
        let _ = self.join();
    }
}
