//! An MCAP file that a standard reader opens at any moment of its writing, even after the
//! process was killed with `kill -9`.
//!
//! The `mcap` crate writes the data section (chunks and their message indexes) into memory;
//! about once a second (see [`McapFile::checkpoint_if_due`]) that data is written to the
//! file *together with* a provisional tail — Data End, a summary section of every schema,
//! channel, the statistics and a chunk index per chunk, and the footer — in one write at the
//! end of the data written so far. The next checkpoint writes its data over that tail, with
//! a new tail after it. So the file on disk always ends in a footer whose summary indexes
//! every complete chunk: a kill loses at most the last second of messages. [`McapFile::finish`]
//! replaces the provisional tail with the `mcap` crate's own summary (with its CRCs and
//! summary offsets).
//!
//! What is not covered: a kill that lands inside the one `write` of a checkpoint (tens of
//! microseconds a second) leaves a torn tail; the chunks before it are intact and
//! `mcap recover` reads them. The data reach the operating system, not the disk: a power
//! cut may lose what the kernel had not yet written.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, Cursor, Seek, SeekFrom, Write};
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use binrw::BinWrite;
use mcap::records::{self, Record, op};

use super::RecordingError;

/// The shortest time between two checkpoints.
const MIN_PERIOD: Duration = Duration::from_secs(1);
/// A checkpoint may take at most this share of the wall time (the tail grows with the
/// number of chunks, so a very long recording checkpoints less often).
const MAX_OVERHEAD: u32 = 20;

/// Bytes of the data section not yet in the file, from file offset `base`. The `mcap`
/// writer seeks back into them to complete each chunk's header.
#[derive(Debug, Default)]
struct Pending {
    base: u64,
    bytes: Vec<u8>,
    position: u64,
}

/// The `mcap` writer's stream: a handle on the shared [`Pending`] bytes.
#[derive(Debug, Clone, Default)]
struct PendingStream(Arc<Mutex<Pending>>);

impl PendingStream {
    fn lock(&self) -> std::sync::MutexGuard<'_, Pending> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl Write for PendingStream {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut p = self.lock();
        let at = match p.position.checked_sub(p.base) {
            Some(at) if at as usize <= p.bytes.len() => at as usize,
            _ => {
                return Err(io::Error::other(
                    "write outside the data not yet written to the file",
                ));
            }
        };
        let overlap = buf.len().min(p.bytes.len() - at);
        p.bytes[at..at + overlap].copy_from_slice(&buf[..overlap]);
        p.bytes.extend_from_slice(&buf[overlap..]);
        p.position += buf.len() as u64;
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Seek for PendingStream {
    fn seek(&mut self, to: SeekFrom) -> io::Result<u64> {
        let mut p = self.lock();
        let end = p.base + p.bytes.len() as u64;
        let target = match to {
            SeekFrom::Start(n) => Some(n),
            SeekFrom::End(d) => end.checked_add_signed(d),
            SeekFrom::Current(d) => p.position.checked_add_signed(d),
        };
        match target {
            Some(t) if (p.base..=end).contains(&t) => {
                p.position = t;
                Ok(t)
            }
            _ => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "seek outside the data not yet written to the file",
            )),
        }
    }
}

/// A schema or channel record as registered, repeated in every provisional summary.
#[derive(Debug)]
struct Registered {
    record: Vec<u8>,
}

/// An MCAP file being written; see the module's documentation.
pub struct McapFile {
    path: String,
    file: File,
    writer: Option<mcap::Writer<PendingStream>>,
    pending: PendingStream,
    schemas: Vec<Registered>,
    channels: Vec<Registered>,
    sequence: u32,
    counts: BTreeMap<u16, u64>,
    times: Option<(u64, u64)>,
    chunks: Vec<records::ChunkIndex>,
    /// The provisional tail now at the end of the file, to put back if a write fails.
    tail: Vec<u8>,
    last_checkpoint: Instant,
    period: Duration,
    failed: Option<String>,
}

impl std::fmt::Debug for McapFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapFile")
            .field("path", &self.path)
            .field("chunks", &self.chunks.len())
            .finish_non_exhaustive()
    }
}

impl McapFile {
    /// Creates (or truncates) `path` and writes an empty, valid recording to it at once, so
    /// that a path that cannot be written fails here with the operating system's reason.
    pub fn create(path: &Path) -> Result<Self, RecordingError> {
        let name = path.display().to_string();
        let file = File::create(path).map_err(|e| RecordingError::io(&name, &e))?;
        let pending = PendingStream::default();
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Lz4))
            .profile("")
            .library(concat!("aeolus ", env!("CARGO_PKG_VERSION")));
        let writer = options
            .create(pending.clone())
            .map_err(|e| RecordingError::io(&name, &e))?;
        let mut mcap = Self {
            path: name,
            file,
            writer: Some(writer),
            pending,
            schemas: Vec::new(),
            channels: Vec::new(),
            sequence: 0,
            counts: BTreeMap::new(),
            times: None,
            chunks: Vec::new(),
            tail: Vec::new(),
            last_checkpoint: Instant::now(),
            period: MIN_PERIOD,
            failed: None,
        };
        mcap.checkpoint()?;
        Ok(mcap)
    }

    /// The file's path, as given.
    pub fn path(&self) -> &str {
        &self.path
    }

    fn writer(&mut self) -> Result<&mut mcap::Writer<PendingStream>, RecordingError> {
        if let Some(reason) = &self.failed {
            return Err(RecordingError::Io {
                path: self.path.clone(),
                reason: reason.clone(),
            });
        }
        self.writer.as_mut().ok_or_else(|| RecordingError::Io {
            path: self.path.clone(),
            reason: "the recording is finished".into(),
        })
    }

    /// Keeps the first failure: every later call reports it again.
    fn fail(&mut self, reason: String) -> RecordingError {
        self.failed.get_or_insert(reason.clone());
        RecordingError::Io {
            path: self.path.clone(),
            reason,
        }
    }

    /// Registers a schema; returns its id.
    pub fn add_schema(
        &mut self,
        name: &str,
        encoding: &str,
        data: &[u8],
    ) -> Result<u16, RecordingError> {
        let id = self
            .writer()?
            .add_schema(name, encoding, data)
            .map_err(|e| self.fail(e.to_string()))?;
        let header = records::SchemaHeader {
            id,
            name: name.into(),
            encoding: encoding.into(),
        };
        let mut body = encode(&header);
        body.extend_from_slice(&(data.len() as u32).to_le_bytes());
        body.extend_from_slice(data);
        self.schemas.push(Registered {
            record: framed(op::SCHEMA, &body),
        });
        Ok(id)
    }

    /// Registers a channel on `topic` (schema 0: none); returns its id.
    pub fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
    ) -> Result<u16, RecordingError> {
        let metadata = BTreeMap::new();
        let id = self
            .writer()?
            .add_channel(schema_id, topic, message_encoding, &metadata)
            .map_err(|e| self.fail(e.to_string()))?;
        let channel = records::Channel {
            id,
            schema_id,
            topic: topic.into(),
            message_encoding: message_encoding.into(),
            metadata,
        };
        self.channels.push(Registered {
            record: framed(op::CHANNEL, &encode(&channel)),
        });
        Ok(id)
    }

    /// Writes one message on `channel` at `log_time`, ns.
    pub fn write(
        &mut self,
        channel: u16,
        log_time: u64,
        data: &[u8],
    ) -> Result<(), RecordingError> {
        let header = records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        self.writer()?
            .write_to_known_channel(&header, data)
            .map_err(|e| self.fail(e.to_string()))?;
        self.sequence = self.sequence.wrapping_add(1);
        *self.counts.entry(channel).or_default() += 1;
        self.times = Some(match self.times {
            None => (log_time, log_time),
            Some((a, b)) => (a.min(log_time), b.max(log_time)),
        });
        Ok(())
    }

    /// A checkpoint when one is due: a second (or twenty times the last one's duration)
    /// after the previous one. Returns whether it made one.
    pub fn checkpoint_if_due(&mut self) -> Result<bool, RecordingError> {
        let due = self.last_checkpoint.elapsed() >= self.period;
        if due {
            self.checkpoint()?;
        }
        Ok(due)
    }

    /// Closes the chunk in progress and writes the data since the last checkpoint, with a
    /// provisional tail, to the file.
    pub fn checkpoint(&mut self) -> Result<(), RecordingError> {
        let began = Instant::now();
        self.writer()?
            .flush()
            .map_err(|e| self.fail(e.to_string()))?;
        let (base, mut bytes) = {
            let mut p = self.pending.lock();
            (p.base, std::mem::take(&mut p.bytes))
        };
        let data = bytes.len();
        self.index_chunks(base, &bytes)
            .map_err(|e| self.fail(e.to_string()))?;
        let tail = self.provisional_tail(base + data as u64);
        bytes.extend_from_slice(&tail);
        if let Err(e) = self.write_at(base, &bytes) {
            self.restore_tail(base);
            return Err(e);
        }
        self.tail = tail;
        {
            let mut p = self.pending.lock();
            p.base = base + data as u64;
            // The writer's flush left it at the data's end, where it goes on writing.
            p.position = p.base;
            bytes.truncate(0);
            p.bytes = bytes;
        }
        let took = began.elapsed();
        self.period = MIN_PERIOD.max(took * MAX_OVERHEAD);
        self.last_checkpoint = Instant::now();
        Ok(())
    }

    /// After a failed write (a full disk, a file-size limit), which may have overwritten
    /// part of the last tail: the last tail again at `base` and nothing after it. It fits
    /// in the space the file already had, so the file is again the last checkpoint's.
    fn restore_tail(&mut self, base: u64) {
        let tail = std::mem::take(&mut self.tail);
        let _ = self
            .file
            .seek(SeekFrom::Start(base))
            .and_then(|_| self.file.write_all(&tail))
            .and_then(|()| self.file.set_len(base + tail.len() as u64));
        self.tail = tail;
    }

    fn write_at(&mut self, offset: u64, bytes: &[u8]) -> Result<(), RecordingError> {
        let result = self
            .file
            .seek(SeekFrom::Start(offset))
            .and_then(|_| self.file.write_all(bytes));
        result.map_err(|e| self.fail(e.to_string()))
    }

    /// Adds a chunk index for every chunk in `bytes` (file offset `base`), with the offsets
    /// of the message indexes that follow it.
    fn index_chunks(&mut self, base: u64, bytes: &[u8]) -> mcap::McapResult<()> {
        let mut at = if base == 0 { mcap::MAGIC.len() } else { 0 };
        while at + 9 <= bytes.len() {
            let opcode = bytes[at];
            let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap_or_default());
            let end = at + 9 + len as usize;
            let body = bytes
                .get(at + 9..end)
                .ok_or(mcap::McapError::UnexpectedEof)?;
            match opcode {
                op::CHUNK => {
                    if let Record::Chunk { header, .. } = mcap::parse_record(opcode, body)? {
                        self.chunks.push(records::ChunkIndex {
                            message_start_time: header.message_start_time,
                            message_end_time: header.message_end_time,
                            chunk_start_offset: base + at as u64,
                            chunk_length: (end - at) as u64,
                            message_index_offsets: BTreeMap::new(),
                            message_index_length: 0,
                            compression: header.compression,
                            compressed_size: header.compressed_size,
                            uncompressed_size: header.uncompressed_size,
                        });
                    }
                }
                op::MESSAGE_INDEX => {
                    if let (Some(chunk), Some(id)) = (self.chunks.last_mut(), body.get(..2)) {
                        let channel = u16::from_le_bytes([id[0], id[1]]);
                        chunk
                            .message_index_offsets
                            .insert(channel, base + at as u64);
                        chunk.message_index_length += (end - at) as u64;
                    }
                }
                _ => {}
            }
            at = end;
        }
        Ok(())
    }

    /// Data End, the summary (schemas, channels, statistics, chunk indexes) and the footer,
    /// for a data section that ends at `data_end`.
    fn provisional_tail(&self, data_end: u64) -> Vec<u8> {
        let mut tail = framed(op::DATA_END, &encode(&records::DataEnd::default()));
        let summary_start = data_end + tail.len() as u64;
        for r in self.schemas.iter().chain(&self.channels) {
            tail.extend_from_slice(&r.record);
        }
        let (start, end) = self.times.unwrap_or((0, 0));
        let statistics = records::Statistics {
            message_count: self.counts.values().sum(),
            schema_count: self.schemas.len() as u16,
            channel_count: self.channels.len() as u32,
            attachment_count: 0,
            metadata_count: 0,
            chunk_count: self.chunks.len() as u32,
            message_start_time: start,
            message_end_time: end,
            channel_message_counts: self.counts.clone(),
        };
        tail.extend(framed(op::STATISTICS, &encode(&statistics)));
        for chunk in &self.chunks {
            tail.extend(framed(op::CHUNK_INDEX, &encode(chunk)));
        }
        // No summary offsets and no summary CRC (0: not computed), as the format allows.
        let footer = records::Footer {
            summary_start,
            summary_offset_start: 0,
            summary_crc: 0,
        };
        tail.extend(framed(op::FOOTER, &encode(&footer)));
        tail.extend_from_slice(mcap::MAGIC);
        tail
    }

    /// Writes the `mcap` crate's own summary in place of the provisional tail and closes
    /// the file.
    pub fn finish(mut self) -> Result<(), RecordingError> {
        let mut writer = match self.writer.take() {
            Some(w) if self.failed.is_none() => w,
            _ => return self.writer().map(|_| ()),
        };
        writer.finish().map_err(|e| self.fail(e.to_string()))?;
        drop(writer);
        let (base, bytes) = {
            let mut p = self.pending.lock();
            (p.base, std::mem::take(&mut p.bytes))
        };
        if let Err(e) = self.write_at(base, &bytes) {
            self.restore_tail(base);
            return Err(e);
        }
        let end = base + bytes.len() as u64;
        // A regular file may hold a longer provisional tail past the end: cut it off.
        let regular = self.file.metadata().is_ok_and(|m| m.is_file());
        if regular {
            self.file
                .set_len(end)
                .map_err(|e| RecordingError::io(&self.path, &e))?;
        }
        Ok(())
    }
}

/// A record's body in MCAP's little-endian layout.
fn encode<T>(body: &T) -> Vec<u8>
where
    T: for<'a> BinWrite<Args<'a> = ()>,
{
    let mut out = Cursor::new(Vec::new());
    // Writing to memory cannot fail.
    let _ = body.write_le(&mut out);
    out.into_inner()
}

/// A record: its opcode, its body's length and its body.
fn framed(opcode: u8, body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(9 + body.len());
    out.push(opcode);
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
    out
}
