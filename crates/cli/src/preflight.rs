//! The pre-flight of `splash check` and `splash run`: how many rows a study makes, about how
//! many bytes they take on disk (and at the peak of the join, when the parts and the joined
//! table are both there), about how long they take from the models' cost hints, and the free
//! space under the output directory. `splash run` refuses a study that would not fit.

use std::path::Path;

use splash_study::Study;

/// What a study will cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preflight {
    /// Rows of runs.parquet.
    pub runs: u64,
    /// About the bytes of runs.parquet: 8 bytes per value of every column a row fills,
    /// before compression (zstd makes the file smaller; 77 bytes a row were measured on a
    /// rigid sphere study where this gives 136).
    pub bytes: u64,
    /// At the peak of the join: the parts and the joined table side by side; the table alone
    /// when the run is one part, which becomes the table without a join.
    pub peak_bytes: u64,
    /// About the wall time on `threads` workers, s, from the models' cost hints at the first
    /// point.
    pub seconds: f64,
    /// Free bytes where the output goes, if known.
    pub free: Option<u64>,
}

impl Preflight {
    /// The estimate for `study` written under `out` on `threads` workers, in parts of
    /// `part_runs` runs (`--part-runs`; by default the sweep's own choice).
    pub fn of(study: &Study, out: &Path, threads: usize, part_runs: Option<u64>) -> Preflight {
        let runs = study.n_points().saturating_mul(study.models().len() as u64);
        let filled = study
            .models()
            .iter()
            .filter_map(|m| splash_registry::find(m))
            .map(|m| m.outputs.len())
            .max()
            .unwrap_or(0);
        // run_id, point_id, elapsed_s, the varied inputs and the outputs; study, model and
        // status are dictionary-encoded, a byte or so each, and so is a fixed input's column
        // (one value repeated).
        let per_row = 8 * (3 + study.varied().len() + filled) as u64 + 2;
        let bytes = runs.saturating_mul(per_row);
        let per_point: f64 = if study.n_points() == 0 {
            0.0
        } else {
            let case = study.point(0);
            study
                .built_models()
                .iter()
                .map(|m| m.cost_hint_s(&case))
                .sum()
        };
        let n_models = study.models().len().max(1) as f64;
        let part = part_runs.unwrap_or_else(|| splash_sweep::part_runs(per_point / n_models));
        Preflight {
            runs,
            bytes,
            peak_bytes: if runs <= part {
                bytes
            } else {
                bytes.saturating_mul(2)
            },
            seconds: per_point * study.n_points() as f64 / threads.max(1) as f64,
            free: free_space(out),
        }
    }

    /// The line `splash check` and `splash run` print.
    pub fn line(&self) -> String {
        let free = self.free.map_or("free space unknown".to_owned(), |f| {
            format!("{} free", size(f))
        });
        let time = match duration(self.seconds) {
            t if self.seconds < 1.0 => t,
            t => format!("about {t}"),
        };
        let peak = if self.peak_bytes > self.bytes {
            format!("{} at the peak of the join", size(self.peak_bytes))
        } else {
            "one part, no join".to_owned()
        };
        format!(
            "{} runs, about {} on disk ({peak}; {free}), {time}",
            self.runs,
            size(self.bytes),
        )
    }

    /// Whether the peak would not fit in the free space.
    pub fn too_big(&self) -> bool {
        self.free.is_some_and(|f| self.peak_bytes > f)
    }
}

/// Free bytes on the file system of `path`, or of its nearest existing ancestor.
fn free_space(path: &Path) -> Option<u64> {
    let mut p = Some(path);
    while let Some(dir) = p {
        if dir.exists() {
            return fs4::available_space(dir).ok();
        }
        p = dir.parent().filter(|d| !d.as_os_str().is_empty());
    }
    fs4::available_space(".").ok()
}

/// Bytes as B, kB, MB, GB, TB (powers of 1000).
pub fn size(b: u64) -> String {
    let units = ["B", "kB", "MB", "GB", "TB", "PB"];
    let mut v = b as f64;
    let mut k = 0;
    while v >= 1000.0 && k + 1 < units.len() {
        v /= 1000.0;
        k += 1;
    }
    if k == 0 {
        format!("{b} B")
    } else {
        format!("{v:.1} {}", units[k])
    }
}

/// Seconds as s, min or h.
fn duration(s: f64) -> String {
    if s < 1.0 {
        "under a second".to_owned()
    } else if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_durations_read_as_a_person_would_write_them() {
        assert_eq!(size(999), "999 B");
        assert_eq!(size(77_000_000), "77.0 MB");
        assert_eq!(duration(0.84), "under a second");
        assert_eq!(duration(8.4), "8.4 s");
        assert_eq!(duration(600.0), "10 min");
        assert_eq!(duration(36_000.0), "10.0 h");
    }

    #[test]
    fn a_study_bigger_than_the_disk_is_too_big() {
        let p = Preflight {
            runs: 10,
            bytes: 600,
            peak_bytes: 1200,
            seconds: 1.0,
            free: Some(1000),
        };
        assert!(p.too_big());
        assert!(
            !Preflight { free: None, ..p }.too_big(),
            "unknown free space refuses nothing"
        );
        assert!(
            p.line()
                .contains("1.2 kB at the peak of the join; 1.0 kB free"),
            "{}",
            p.line()
        );
        let one_part = Preflight {
            peak_bytes: 600,
            ..p
        };
        assert!(!one_part.too_big());
        assert!(
            one_part
                .line()
                .contains("600 B on disk (one part, no join; 1.0 kB free)")
        );
    }
}
