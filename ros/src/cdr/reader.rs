//! The [`Reader`]: the encapsulation header checked, then bounds-checked aligned reads.

use super::error::CdrError;

/// Reads aligned primitives after the encapsulation header; every read is bounds-checked.
#[derive(Debug)]
pub struct Reader<'a> {
    body: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// Checks the encapsulation header (little-endian CDR; the option bytes are ignored).
    pub fn new(sample: &'a [u8]) -> Result<Self, CdrError> {
        match sample {
            [0x00, 0x01, _, _, ..] => Ok(Self {
                body: &sample[4..],
                pos: 0,
            }),
            [a @ 0x00, b @ 0x00, _, _, ..] => Err(CdrError::BigEndian(*a, *b)),
            [a, b, _, _, ..] => Err(CdrError::UnknownEncapsulation(*a, *b)),
            _ => Err(CdrError::NoHeader { len: sample.len() }),
        }
    }

    fn take(&mut self, field: &'static str, align: usize, n: usize) -> Result<&'a [u8], CdrError> {
        let start = self.pos.div_ceil(align) * align;
        let end = start.checked_add(n).filter(|&e| e <= self.body.len());
        match end {
            Some(end) => {
                self.pos = end;
                Ok(&self.body[start..end])
            }
            None => Err(CdrError::Truncated {
                field,
                offset: start + 4,
                needed: n,
                len: self.body.len() + 4,
            }),
        }
    }

    /// Reads a `u32` aligned to 4 bytes; `field` names it in an error.
    pub fn u32(&mut self, field: &'static str) -> Result<u32, CdrError> {
        let b = self.take(field, 4, 4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// Reads an `i32` aligned to 4 bytes; `field` names it in an error.
    pub fn i32(&mut self, field: &'static str) -> Result<i32, CdrError> {
        Ok(self.u32(field)? as i32)
    }

    /// Reads an `f32` aligned to 4 bytes; `field` names it in an error.
    pub fn f32(&mut self, field: &'static str) -> Result<f32, CdrError> {
        Ok(f32::from_bits(self.u32(field)?))
    }

    /// Reads an `f64` aligned to 8 bytes; `field` names it in an error.
    pub fn f64(&mut self, field: &'static str) -> Result<f64, CdrError> {
        let b = self.take(field, 8, 8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    /// Reads a byte; `field` names it in an error.
    pub fn u8(&mut self, field: &'static str) -> Result<u8, CdrError> {
        Ok(self.take(field, 1, 1)?[0])
    }

    /// Reads a `bool` byte (any nonzero byte is true); `field` names it in an error.
    pub fn bool(&mut self, field: &'static str) -> Result<bool, CdrError> {
        Ok(self.u8(field)? != 0)
    }

    /// Reads an `i64` aligned to 8 bytes; `field` names it in an error.
    pub fn i64(&mut self, field: &'static str) -> Result<i64, CdrError> {
        Ok(self.u64(field)? as i64)
    }

    /// Reads a `u64` aligned to 8 bytes; `field` names it in an error.
    pub fn u64(&mut self, field: &'static str) -> Result<u64, CdrError> {
        let b = self.take(field, 8, 8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }

    /// A sequence: its length (at most what the rest of the sample could hold), then each
    /// element.
    pub fn sequence<T>(
        &mut self,
        field: &'static str,
        mut each: impl FnMut(&mut Self) -> Result<T, CdrError>,
    ) -> Result<Vec<T>, CdrError> {
        let n = self.u32(field)? as usize;
        if n > self.body.len() - self.pos {
            return Err(CdrError::Truncated {
                field,
                offset: self.pos + 4,
                needed: n,
                len: self.body.len() + 4,
            });
        }
        (0..n).map(|_| each(self)).collect()
    }

    /// Succeeds when nothing but up to 3 zero bytes (the padding to a 4-byte boundary) is left.
    pub fn finish(self) -> Result<(), CdrError> {
        let rest = &self.body[self.pos.min(self.body.len())..];
        if rest.len() <= 3 && rest.iter().all(|&b| b == 0) {
            Ok(())
        } else {
            Err(CdrError::TrailingBytes { extra: rest.len() })
        }
    }

    /// Reads a string: a length that counts the NUL (at least 1), UTF-8 bytes and the NUL.
    pub fn string(&mut self, field: &'static str) -> Result<String, CdrError> {
        let length = self.u32(field)?;
        if length == 0 {
            return Err(CdrError::EmptyStringLength { field, length });
        }
        let bytes = self.take(field, 1, length as usize)?;
        let (nul, text) = bytes.split_last().expect("length ≥ 1");
        if *nul != 0 {
            return Err(CdrError::MissingNul { field });
        }
        String::from_utf8(text.to_vec()).map_err(|_| CdrError::NotUtf8 { field })
    }
}
