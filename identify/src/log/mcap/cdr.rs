//! A reader of CDR, the encoding of ROS 2 messages in an MCAP (`message_encoding = "cdr"`).
//!
//! OMG DDS-XTypes 1.3, section 7.4.3 (XCDR version 1, "plain CDR"), as ROS 2's rmw
//! implementations write it: a 4-byte encapsulation header (`00 00` big endian, `00 01`
//! little endian, then two option bytes), then the fields in order, each primitive aligned
//! to its own size (at most 8) counted from the end of the header; a string is a `uint32`
//! length counting its terminating NUL, then the bytes; a sequence a `uint32` count, then
//! the elements; a fixed array its elements only. Other encapsulations (parameter lists,
//! XCDR2) are refused.

/// A cursor over one message's payload.
pub struct Cdr<'a> {
    /// The payload after the encapsulation header.
    body: &'a [u8],
    /// The next byte to read in `body`.
    at: usize,
    /// Whether numbers are big endian.
    big_endian: bool,
}

impl<'a> Cdr<'a> {
    /// A cursor at the first field of `payload`; refused (in words) for a payload too short
    /// for its header or an encapsulation other than plain CDR.
    pub fn new(payload: &'a [u8]) -> Result<Cdr<'a>, String> {
        let Some((header, body)) = payload.split_first_chunk::<4>() else {
            return Err(format!(
                "has {} bytes, too few for a CDR encapsulation header",
                payload.len()
            ));
        };
        let big_endian = match [header[0], header[1]] {
            [0, 0] => true,
            [0, 1] => false,
            kind => {
                return Err(format!(
                    "has the encapsulation {:#04x}{:02x}, not plain CDR (XCDR1, 0x0000 or \
                     0x0001); record the bag with ROS 2's default serialization",
                    kind[0], kind[1]
                ))
            }
        };
        Ok(Cdr {
            body,
            at: 0,
            big_endian,
        })
    }

    /// The next `N` bytes, aligned to `N` (`field` names what is read, for the message).
    fn bytes<const N: usize>(&mut self, field: &str) -> Result<[u8; N], String> {
        self.at = self.at.next_multiple_of(N);
        let out = self
            .body
            .get(self.at..self.at + N)
            .and_then(|b| <[u8; N]>::try_from(b).ok())
            .ok_or_else(|| self.short(field, N))?;
        self.at += N;
        Ok(if self.big_endian {
            out
        } else {
            let mut r = out;
            r.reverse();
            r
        })
    }

    /// The message for a payload that ends before `field`'s `n` bytes.
    fn short(&self, field: &str, n: usize) -> String {
        format!(
            "ends at byte {} where `{field}` needs {n} more; the payload does not match its \
             schema",
            self.body.len() + 4
        )
    }

    /// A `float64`.
    pub fn f64(&mut self, field: &str) -> Result<f64, String> {
        self.bytes::<8>(field).map(f64::from_be_bytes)
    }

    /// A `uint32`.
    pub fn u32(&mut self, field: &str) -> Result<u32, String> {
        self.bytes::<4>(field).map(u32::from_be_bytes)
    }

    /// An `int32`.
    pub fn i32(&mut self, field: &str) -> Result<i32, String> {
        self.bytes::<4>(field).map(i32::from_be_bytes)
    }

    /// A `string` (its bytes up to the NUL, invalid UTF-8 replaced).
    pub fn string(&mut self, field: &str) -> Result<String, String> {
        let n = self.u32(field)? as usize;
        let bytes = self
            .body
            .get(self.at..self.at.saturating_add(n))
            .ok_or_else(|| self.short(field, n))?;
        self.at += n;
        let text = bytes.strip_suffix(&[0]).unwrap_or(bytes);
        Ok(String::from_utf8_lossy(text).into_owned())
    }

    /// A sequence's element count, refused when the payload cannot hold `count * size`
    /// more bytes (a corrupt count would otherwise allocate without bound).
    fn count(&mut self, field: &str, size: usize) -> Result<usize, String> {
        let n = self.u32(field)? as usize;
        if n.saturating_mul(size) > self.body.len() - self.at {
            return Err(self.short(field, n.saturating_mul(size)));
        }
        Ok(n)
    }

    /// A `float64[]` sequence.
    pub fn f64_seq(&mut self, field: &str) -> Result<Vec<f64>, String> {
        let n = self.count(field, 8)?;
        (0..n).map(|_| self.f64(field)).collect()
    }

    /// A `string[]` sequence.
    pub fn string_seq(&mut self, field: &str) -> Result<Vec<String>, String> {
        let n = self.count(field, 4)?;
        (0..n).map(|_| self.string(field)).collect()
    }

    /// Skips a fixed array of `n` `float64` (a covariance).
    pub fn skip_f64s(&mut self, n: usize, field: &str) -> Result<(), String> {
        for _ in 0..n {
            self.f64(field)?;
        }
        Ok(())
    }
}
