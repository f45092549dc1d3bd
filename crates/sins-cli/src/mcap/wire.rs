//! The protobuf wire format, written and read by hand.
//!
//! Why not `prost` or the `foxglove` crate: the messages of a log are a few flat records of
//! doubles, a timestamp and short strings, and their encoding is varint tags, fixed64
//! doubles and length prefixes. Written here, a message goes straight into the writer's one
//! reusable buffer with no per-message allocation (generated types own a `String` for every
//! `frame_id`), the field list stays in one place for both encodings (`messages`), and the
//! build needs neither `protoc` nor a code generator. The README's "MCAP encoding" section
//! has the measurements behind the choice; the tests check the bytes against `prost`'s
//! decoder of the descriptors and against Foxglove's published descriptors.

/// Wire type of varints (integers, enums, bools).
pub(super) const VARINT: u8 = 0;
/// Wire type of fixed 64-bit values (doubles).
pub(super) const I64: u8 = 1;
/// Wire type of length-delimited values (strings, bytes, messages, packed repeated fields).
pub(super) const LEN: u8 = 2;
/// Wire type of fixed 32-bit values (floats).
pub(super) const I32: u8 = 5;

/// Appends `v` as a base-128 varint.
#[inline]
pub(super) fn put_varint(buf: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        buf.push((v as u8) | 0x80);
        v >>= 7;
    }
    buf.push(v as u8);
}

/// Appends the tag of field `number` with wire type `wire`.
/// Writes `v` as a varint at the start of `out` (at least 5 bytes long); returns its length.
#[inline]
pub(super) fn put_varint_u32(out: &mut [u8], mut v: u32) -> usize {
    let mut n = 0;
    while v >= 0x80 {
        out[n] = (v as u8) | 0x80;
        v >>= 7;
        n += 1;
    }
    out[n] = v as u8;
    n + 1
}

#[inline]
pub(super) fn put_tag(buf: &mut Vec<u8>, number: u32, wire: u8) {
    put_varint(buf, (u64::from(number) << 3) | u64::from(wire));
}

/// Starts a length-delimited field `number` whose content follows; returns where its
/// length goes, for [`finish_len_delimited`] once the content is written.
///
/// The length is not known until the content is written, so one byte is reserved for it
/// (every nested message of a log is shorter than 128 bytes) and the content moved on in the
/// rare case that it needs more.
#[inline]
pub(super) fn start_len_delimited(buf: &mut Vec<u8>, number: u32) -> usize {
    put_tag(buf, number, LEN);
    buf.push(0);
    buf.len() - 1
}

/// Writes the length of the field started at `at` by [`start_len_delimited`]: everything
/// appended since.
// Inlined: a log writes a million of these per run-hour, nearly all of them under 128 bytes.
#[inline]
pub(super) fn finish_len_delimited(buf: &mut Vec<u8>, at: usize) {
    let len = buf.len() - at - 1;
    if len < 0x80 {
        buf[at] = len as u8;
    } else {
        widen_len_prefix(buf, at, len);
    }
}

/// The rare long field: its one-byte length placeholder becomes a varint of `len`.
#[cold]
fn widen_len_prefix(buf: &mut Vec<u8>, at: usize, len: usize) {
    let mut prefix = Vec::with_capacity(10);
    put_varint(&mut prefix, len as u64);
    buf.splice(at..at + 1, prefix);
}

/// Appends a length-delimited field whose content `body` writes.
#[cfg(test)]
pub(super) fn put_len_delimited(buf: &mut Vec<u8>, number: u32, body: impl FnOnce(&mut Vec<u8>)) {
    let at = start_len_delimited(buf, number);
    body(buf);
    finish_len_delimited(buf, at);
}

/// A protobuf-encoded message being read: a cursor over its bytes. Every read checks the
/// bounds; a malformed message is an error, never a panic.
pub(super) struct Reader<'a> {
    rest: &'a [u8],
}

/// The value of one field as it is on the wire.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum WireValue<'a> {
    /// A varint.
    Varint(u64),
    /// Eight bytes, little-endian.
    I64(u64),
    /// Four bytes, little-endian.
    I32(u32),
    /// A length-delimited value.
    Len(&'a [u8]),
}

impl<'a> Reader<'a> {
    /// A reader of `bytes`.
    pub(super) fn new(bytes: &'a [u8]) -> Self {
        Self { rest: bytes }
    }

    /// Whether every byte has been read.
    pub(super) fn is_empty(&self) -> bool {
        self.rest.is_empty()
    }

    /// The next varint.
    pub(super) fn varint(&mut self) -> Result<u64, String> {
        let mut v = 0u64;
        for (i, &b) in self.rest.iter().enumerate().take(10) {
            // The tenth byte may only hold the top bit of a u64.
            if i == 9 && b > 1 {
                return Err("a varint overflows 64 bits".into());
            }
            v |= u64::from(b & 0x7f) << (7 * i);
            if b < 0x80 {
                self.rest = &self.rest[i + 1..];
                return Ok(v);
            }
        }
        Err("a varint runs past the end of its message".into())
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.rest.len() {
            return Err(format!(
                "a field of {n} bytes runs past the end of its message ({} left)",
                self.rest.len()
            ));
        }
        let (head, tail) = self.rest.split_at(n);
        self.rest = tail;
        Ok(head)
    }

    /// The next eight bytes, little-endian.
    pub(super) fn fixed64(&mut self) -> Result<u64, String> {
        let b = self.take(8)?;
        Ok(u64::from_le_bytes(
            b.try_into().map_err(|_| "short fixed64")?,
        ))
    }

    /// The next four bytes, little-endian.
    pub(super) fn fixed32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes(
            b.try_into().map_err(|_| "short fixed32")?,
        ))
    }

    /// The next field: its number and value.
    pub(super) fn field(&mut self) -> Result<(u32, WireValue<'a>), String> {
        let tag = self.varint()?;
        let number = u32::try_from(tag >> 3)
            .ok()
            .filter(|&n| n != 0)
            .ok_or_else(|| format!("invalid field number {}", tag >> 3))?;
        let value = match (tag & 7) as u8 {
            VARINT => WireValue::Varint(self.varint()?),
            I64 => WireValue::I64(self.fixed64()?),
            LEN => {
                let n = usize::try_from(self.varint()?).map_err(|_| "a length overflows")?;
                WireValue::Len(self.take(n)?)
            }
            I32 => WireValue::I32(self.fixed32()?),
            w => {
                return Err(format!(
                    "field {number} has wire type {w}, which is not supported"
                ))
            }
        };
        Ok((number, value))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stack_varint_writes_the_bytes_of_the_vec_one() {
        for v in [0, 1, 127, 128, 300, 16_383, 16_384, 999_999_999, u32::MAX] {
            let mut b = Vec::new();
            put_varint(&mut b, u64::from(v));
            let mut out = [0xaa_u8; 6];
            let n = put_varint_u32(&mut out, v);
            assert_eq!(&out[..n], &b[..], "{v}");
            assert_eq!(out[n], 0xaa, "{v}: nothing written past its length");
        }
    }

    #[test]
    fn varints_round_trip_and_bad_ones_are_errors() {
        for v in [0, 1, 127, 128, 300, u64::from(u32::MAX), u64::MAX] {
            let mut b = Vec::new();
            put_varint(&mut b, v);
            // ⌈bits / 7⌉ bytes, one at least.
            let bits = 64 - v.leading_zeros() as usize;
            assert_eq!(b.len(), bits.div_ceil(7).max(1), "{v}");
            let mut r = Reader::new(&b);
            assert_eq!(r.varint(), Ok(v));
            assert!(r.is_empty());
        }
        assert!(Reader::new(&[0x80, 0x80]).varint().is_err(), "unterminated");
        assert!(Reader::new(&[0xff; 10]).varint().is_err(), "beyond 64 bits");
        assert!(
            Reader::new(&[0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x02])
                .varint()
                .is_err()
        );
    }

    #[test]
    fn a_long_nested_field_gets_a_longer_length_prefix() {
        for n in [0usize, 1, 127, 128, 300, 20_000] {
            let mut b = vec![0xAA];
            put_len_delimited(&mut b, 3, |b| b.extend(std::iter::repeat_n(7u8, n)));
            let mut r = Reader::new(&b[1..]);
            match r.field() {
                Ok((3, WireValue::Len(body))) => {
                    assert_eq!(body.len(), n);
                    assert!(body.iter().all(|&x| x == 7));
                }
                other => panic!("{n}: {other:?}"),
            }
            assert!(r.is_empty());
            assert_eq!(b[0], 0xAA);
        }
    }

    #[test]
    fn fields_past_the_end_or_of_unknown_wire_types_are_errors() {
        // Field 1, fixed64, only 3 bytes of it.
        assert!(Reader::new(&[0x09, 1, 2, 3]).field().is_err());
        // Field 1, length 5, 2 bytes.
        assert!(Reader::new(&[0x0a, 5, 1, 2]).field().is_err());
        // Field 1, wire type 3 (start group).
        assert!(Reader::new(&[0x0b]).field().is_err());
        // Field number 0.
        assert!(Reader::new(&[0x00, 0]).field().is_err());
        let mut r = Reader::new(&[0x0d, 1, 0, 0, 0, 0x10, 0x96, 0x01]);
        assert_eq!(r.field(), Ok((1, WireValue::I32(1))));
        assert_eq!(r.field(), Ok((2, WireValue::Varint(150))));
        assert!(r.is_empty());
    }
}
