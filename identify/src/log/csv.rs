//! CSV logs: `wmr`'s own `trace.csv` or any CSV with a header and a [`ColumnMap`].
//!
//! Line 1 is the header; every other line a sample (spaces around names and numbers are
//! dropped). The time is the column `t` (or the
//! one `--columns t=NAME` names). Each [`Signal`] is read from the column the map names
//! for it, else from the header name equal to its name (so `wmr`'s `trace.csv` needs no
//! map: `t, x, y, phi, v, w`, `voltage_r/l`, `i_r/l`, `omega_r/l` where the run has them),
//! except that `tau_r`, `tau_l` are read from `tau_applied_r`, `tau_applied_l` where the
//! header has them: a trace of an actuated plant writes there the torque the plant received
//! after saturation and delay, and in `tau_r`, `tau_l` the laws' command before them. Other
//! columns are not read (a trace's references, errors and diagnostics). Then
//! [`Log::from_samples`] checks and resamples the rows; messages give the file's line.

use crate::log::columns::{csv_keys, is_topic_key, TIME_KEY};
use crate::log::resample::{Column, Stream};
use crate::log::{ColumnMap, Log, LogError};
use crate::signal::Signal;
use std::path::Path;

/// Reads the CSV at `path`.
pub fn read(path: &Path, columns: &ColumnMap) -> Result<Log, LogError> {
    let source = wmr_core::error::printable(&path.display().to_string());
    let io = |message: String| LogError::Io {
        source_name: source.clone(),
        message,
    };
    let bytes =
        std::fs::read(path).map_err(|e| io(format!("cannot be read ({e}); check the path")))?;
    let mut lines = Lines::new(&bytes);
    let mut reader = ::csv::ReaderBuilder::new().from_reader(bytes.as_slice());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| io(format!("line 1, the header, cannot be read: {e}")))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    let (time, picked) = pick(&source, &header, columns)?;
    let mut stream = Stream {
        row_name: "line".into(),
        rows: Vec::new(),
        time: Vec::new(),
        columns: picked
            .iter()
            .map(|&(signal, j)| Column {
                signal,
                name: header[j].clone(),
                values: Vec::new(),
            })
            .collect(),
    };
    // One record reused, and only the fields read decoded: a trace has ~50 columns.
    let mut record = ::csv::ByteRecord::new();
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| io(record_error(&e, header.len(), &bytes)))?
    {
        let line = lines.at(record.position().map_or(0, |p| p.byte() as usize));
        let number = |j: usize| -> Result<f64, LogError> {
            let bytes = record.get(j).unwrap_or_default();
            let text = String::from_utf8_lossy(bytes);
            let text = text.trim();
            text.parse::<f64>().map_err(|_| LogError::Value {
                source_name: source.clone(),
                place: format!("line {line}"),
                column: wmr_core::error::printable(&header[j]),
                message: if text.is_empty() {
                    "is empty; give a number or remove the row".into()
                } else {
                    format!(
                        "is `{}`, not a number; write a decimal number (e.g. 0.25, -1e-3)",
                        wmr_core::error::printable(text)
                    )
                },
            })
        };
        stream.rows.push(line);
        stream.time.push(number(time)?);
        for (c, &(_, j)) in stream.columns.iter_mut().zip(&picked) {
            c.values.push(number(j)?);
        }
    }
    Log::from_samples(&source, vec![stream])
}

/// The header's index of the time, and of each signal read with the signal;
/// refused when the map names a column the header lacks, an MCAP topic, or a column the
/// header has twice. Public for logs of named columns held in memory (the Python package's
/// arrays), which are picked as a CSV's header is.
pub fn pick(
    source: &str,
    header: &[String],
    map: &ColumnMap,
) -> Result<(usize, Vec<(Signal, usize)>), LogError> {
    let refused = |message: String| LogError::Columns {
        source_name: source.into(),
        message,
    };
    let listed = || {
        header
            .iter()
            .map(|h| wmr_core::error::printable(h))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let find = |name: &str, key: &str| -> Result<Option<usize>, LogError> {
        let mut at = header.iter().enumerate().filter(|(_, h)| *h == name);
        match (at.next(), at.next()) {
            (Some((j, _)), None) => Ok(Some(j)),
            (None, _) => Ok(None),
            (Some(_), Some(_)) => Err(refused(format!(
                "the header has the column `{}` (for `{key}`) twice; rename one",
                wmr_core::error::printable(name)
            ))),
        }
    };
    if let Some((key, _)) = map.entries().iter().find(|(k, _)| is_topic_key(k)) {
        return Err(refused(format!(
            "--columns key `{key}` names an MCAP topic, but this is a CSV file; its keys are \
             {}",
            csv_keys()
        )));
    }
    for (key, name) in map.entries() {
        if find(name, key)?.is_none() {
            return Err(refused(format!(
                "--columns {key}={} names a column the header lacks; the header has: {}",
                wmr_core::error::printable(name),
                listed()
            )));
        }
    }
    let mapped = |name: &str| map.entries().iter().any(|(_, n)| n == name);
    let time_name = map.get(TIME_KEY).unwrap_or(TIME_KEY);
    let Some(time) = find(time_name, TIME_KEY)? else {
        return Err(refused(format!(
            "has no time column `{TIME_KEY}`; name it with --columns t=NAME (the header has: \
             {})",
            listed()
        )));
    };
    let mut picked = Vec::new();
    for signal in Signal::ALL {
        let column = match map.get(signal.name()) {
            Some(name) => find(name, signal.name())?,
            None => {
                let applied = match signal {
                    Signal::TauR => Some("tau_applied_r"),
                    Signal::TauL => Some("tau_applied_l"),
                    _ => None,
                };
                let own = match applied.map(|a| find(a, signal.name())).transpose()? {
                    Some(Some(j)) => Some(j),
                    _ => find(signal.name(), signal.name())?,
                };
                own.filter(|&j| !mapped(&header[j]))
            }
        };
        if let Some(j) = column {
            picked.push((signal, j));
        }
    }
    Ok((time, picked))
}

/// The file's line of a byte offset: 1 + the newlines before it, counted forward from the
/// last offset asked (records come in order). The csv crate's own line count misses one
/// line in a file with `\r\n` endings (so does its byte offset, by one byte: see
/// [`Lines::at`]), so lines are counted here.
struct Lines<'a> {
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

impl<'a> Lines<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            at: 0,
            line: 1,
        }
    }

    /// The line of the record whose position is the byte `offset` (at or after the last
    /// offset asked). After a `\r\n` the csv crate's offset is the `\n`'s: a record starts
    /// at its first byte that ends no line.
    fn at(&mut self, offset: usize) -> usize {
        let mut end = offset.clamp(self.at, self.bytes.len());
        while end < self.bytes.len() && matches!(self.bytes[end], b'\r' | b'\n') {
            end += 1;
        }
        self.line += self.bytes[self.at..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.at = end;
        self.line
    }
}

/// A record that cannot be read, in words: its line, and for a row of the wrong length the
/// fields it has and the header's.
fn record_error(e: &::csv::Error, fields: usize, bytes: &[u8]) -> String {
    match e.kind() {
        ::csv::ErrorKind::UnequalLengths { pos, len, .. } => format!(
            "line {} has {len} fields where the header has {fields}; give every row the \
             header's columns",
            Lines::new(bytes).at(pos.as_ref().map_or(0, |p| p.byte() as usize))
        ),
        _ => format!("{e}; repair the file"),
    }
}
