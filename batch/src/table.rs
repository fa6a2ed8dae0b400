//! The per-run table of a study (`runs.csv`): one row per run with its drawn values, status
//! and metrics.

use crate::study::Study;
use std::io::Write;

impl Study {
    /// The per-run CSV: run, the drawn values, status and metrics.
    pub fn write_csv<W: Write>(&self, out: W) -> std::io::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let mut header = vec!["run".to_string()];
        header.extend(self.columns.iter().cloned());
        header.extend(
            [
                "status",
                "success",
                "post_rms_position",
                "post_max_position",
                "post_max_heading",
                "max_position",
                "applied_torque_tv",
                "applied_peak_torque",
                "applied_energy",
            ]
            .map(String::from),
        );
        w.write_record(&header)?;
        for r in &self.runs {
            let mut row = vec![r.run.to_string()];
            row.extend(r.values.iter().map(|v| v.to_string()));
            row.push(
                if r.diverged.is_some() {
                    "diverged"
                } else {
                    "complete"
                }
                .to_string(),
            );
            row.push(r.success(self.spec.threshold).to_string());
            // A metric without samples (a run that diverged before the transient ended) is
            // an empty cell, never a 0.
            row.extend(
                [
                    r.post.position.rms,
                    r.post.position.max,
                    r.post.heading.max,
                    r.all.position.max,
                    r.all.applied.tv,
                    r.all.applied.peak,
                    r.all.applied.energy,
                ]
                .map(|v| {
                    if v.is_nan() {
                        String::new()
                    } else {
                        v.to_string()
                    }
                }),
            );
            w.write_record(&row)?;
        }
        w.flush()
    }
}
