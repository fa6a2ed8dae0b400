//! `trace.csv` written while the run goes on ([`stream_csv`]): the same bytes as the trace
//! written after the run, every number reading back to the recorded `f64`, and a failing
//! writer reported without stopping the run.

use std::io::{self, Write};
use wmr::core::trace::stream_csv;
use wmr::studies::builtin;
use wmr::{Scenario, Trace};

/// The trace written while running, and the in-memory trace of the same run.
fn both(s: &Scenario) -> (Vec<u8>, Trace) {
    let (result, out) = stream_csv(Vec::new(), |stream| s.run(stream));
    let mut trace = Trace::new();
    assert_eq!(result.is_ok(), s.run(&mut trace).is_ok());
    (out.unwrap(), trace)
}

/// Every cell of `csv` parsed back with the standard library, against the trace's values.
fn assert_reads_back(csv: &[u8], trace: &Trace) {
    let text = std::str::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), trace.columns().join(","));
    let mut rows = 0;
    for (i, line) in lines.enumerate() {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let want = trace.row(i);
        assert_eq!(cells.len(), want.len(), "row {i}");
        for (j, (got, want)) in cells.iter().zip(want).enumerate() {
            assert_eq!(got.to_bits(), want.to_bits(), "row {i}, column {j}");
        }
        rows += 1;
    }
    assert_eq!(rows, trace.len());
}

#[test]
fn a_streamed_trace_is_the_trace_written_after_the_run() {
    for name in builtin::NAMES {
        let s = builtin::builtin(name).unwrap();
        let (streamed, trace) = both(&s);
        let mut after = Vec::new();
        trace.write_csv(&mut after).unwrap();
        assert!(streamed == after, "{name}: the bytes differ");
        assert_reads_back(&streamed, &trace);
    }
}

#[test]
fn a_diverged_run_streams_its_rows_up_to_the_divergence() {
    // A bias of 2000 m/s^2 from t = 10 s pushes the robot past the divergence bound.
    let text = builtin::builtin("paper-asmdc").unwrap().to_toml();
    assert!(text.contains("bias = [0.0, 0.0]"));
    let text = text.replace("bias = [0.0, 0.0]", "bias = [2000.0, 0.0]");
    let s = Scenario::from_toml(&text, "pushed.toml").unwrap();
    let (streamed, trace) = both(&s);
    assert!(s.run(&mut Trace::new()).is_err(), "the run must diverge");
    // Cut after t = 10 s, mid-block: the last block is partial.
    assert!(
        trace.len() > 10_000 && trace.len() % 1024 != 0 && trace.len() < 30_001,
        "{} rows",
        trace.len()
    );
    assert_reads_back(&streamed, &trace);
}

#[test]
fn a_refused_scenario_writes_nothing() {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.sim.dt = -1.0;
    let (result, out) = stream_csv(Vec::new(), |stream| s.run(stream));
    assert!(result.is_err());
    assert!(out.unwrap().is_empty());
}

/// A writer that takes `room` bytes, then fails like a full disk.
struct Full {
    room: usize,
}

impl Write for Full {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.room == 0 {
            return Err(io::Error::new(io::ErrorKind::StorageFull, "disk full"));
        }
        let n = buf.len().min(self.room);
        self.room -= n;
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_failing_writer_is_reported_and_the_run_still_completes() {
    let s = builtin::builtin("paper-asmdc").unwrap();
    let (result, out) = stream_csv(Full { room: 100_000 }, |stream| s.run(stream));
    assert!(result.is_ok(), "the run itself completes");
    let e = out.err().expect("the write error is reported");
    assert_eq!(e.kind(), io::ErrorKind::StorageFull);
}
