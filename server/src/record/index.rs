//! The trial index (paper I, contribution 4): `trials.csv` beside the recordings, one row per
//! trial — scenario, seed, slope, object features, target and achieved base pose, strategy,
//! contact point, waypoint errors, max force, displacement, efficiency, outcome, file — the table a
//! paper table is built from. A field a run does not produce is left empty, never guessed. Appends
//! from the threads of one process (parallel experiment trials) and from several processes go one
//! at a time (a lock file), and each writes the whole new table beside the old one and renames it
//! over: a `kill -9` mid-append leaves the old table or the new one, never a half-written row
//! (issue 33 "recorder under kill").
//!
//! Plain CSV (RFC 4180 quoting), written by hand: no dependency. Parquet was left out: the `arrow`
//! and `parquet` crates cost minutes of compile time for a table of a few hundred rows.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::samples::TrialMetrics;
use super::RecordError;

/// The file name of the index inside a recording folder.
pub const INDEX_FILE: &str = "trials.csv";

/// The columns, in order.
pub const COLUMNS: [&str; 33] = [
    "file",
    "recorded",
    "dropped_samples",
    "scenario",
    "seed",
    "duration_s",
    "slope_deg",
    "perceived_slope_deg",
    "object_extent_x_m",
    "object_extent_y_m",
    "object_extent_z_m",
    "object_centroid_x_m",
    "object_centroid_y_m",
    "object_centroid_z_m",
    "object_points",
    "target_base_x_m",
    "target_base_y_m",
    "target_base_yaw_rad",
    "achieved_base_x_m",
    "achieved_base_y_m",
    "achieved_base_yaw_rad",
    "strategy",
    "contact_x_m",
    "contact_y_m",
    "contact_z_m",
    "waypoint_errors_m",
    "max_force_n",
    "displacement_m",
    "efficiency",
    "outcome",
    "failure",
    "unrecorded_reason",
    "schema_version",
];

/// One trial's row.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrialRow {
    /// The recording's file name (relative to the index), empty when unrecorded from the start.
    pub file: String,
    /// The recording is complete.
    pub recorded: bool,
    /// Samples the recorder dropped.
    pub dropped: u64,
    /// Why the trial is unrecorded.
    pub unrecorded_reason: Option<String>,
    /// The metrics.
    pub metrics: TrialMetrics,
}

fn num(v: Option<f64>) -> String {
    v.map(|x| if x.is_finite() { x.to_string() } else { String::new() }).unwrap_or_default()
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

impl TrialRow {
    /// The row's fields, in [`COLUMNS`] order.
    pub fn fields(&self) -> Vec<String> {
        let m = &self.metrics;
        let a3 = |v: Option<[f64; 3]>, k: usize| num(v.map(|a| a[k]));
        vec![
            self.file.clone(),
            self.recorded.to_string(),
            self.dropped.to_string(),
            m.scenario.clone(),
            m.seed.to_string(),
            num(m.duration_s),
            num(m.slope_deg),
            num(m.perceived_slope_deg),
            a3(m.object_extent_m, 0),
            a3(m.object_extent_m, 1),
            a3(m.object_extent_m, 2),
            a3(m.object_centroid_w, 0),
            a3(m.object_centroid_w, 1),
            a3(m.object_centroid_w, 2),
            m.object_points.map(|n| n.to_string()).unwrap_or_default(),
            a3(m.target_base_pose, 0),
            a3(m.target_base_pose, 1),
            a3(m.target_base_pose, 2),
            a3(m.achieved_base_pose, 0),
            a3(m.achieved_base_pose, 1),
            a3(m.achieved_base_pose, 2),
            m.strategy.clone().unwrap_or_default(),
            a3(m.contact_point_w, 0),
            a3(m.contact_point_w, 1),
            a3(m.contact_point_w, 2),
            m.waypoint_errors_m.map(|w| w.map(|e| num(Some(e))).join(";")).unwrap_or_default(),
            num(m.max_force_n),
            num(m.displacement_m),
            num(m.efficiency),
            m.outcome.clone().unwrap_or_default(),
            m.failure.clone().unwrap_or_default(),
            self.unrecorded_reason.clone().unwrap_or_default(),
            super::SCHEMA_VERSION.to_string(),
        ]
    }

    /// The row as one CSV line (with the newline).
    pub fn to_csv_line(&self) -> String {
        let mut line = self.fields().iter().map(|f| quote(f)).collect::<Vec<_>>().join(",");
        line.push('\n');
        line
    }
}

/// The records of a CSV text (RFC 4180: quoted fields may hold commas, quotes and newlines).
pub fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let (mut row, mut field, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        any = true;
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            ('"', true) => quoted = false,
            ('"', false) if field.is_empty() => quoted = true,
            (',', false) => row.push(std::mem::take(&mut field)),
            ('\r', false) if chars.peek() == Some(&'\n') => {}
            ('\n', false) => {
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
                any = false;
            }
            (c, _) => field.push(c),
        }
    }
    if any {
        row.push(field);
        rows.push(row);
    }
    rows
}

/// The header line.
pub fn header_line() -> String {
    let mut h = COLUMNS.join(",");
    h.push('\n');
    h
}

/// `trials.csv` of a recording folder.
#[derive(Debug, Clone)]
pub struct TrialIndex {
    path: PathBuf,
}

impl TrialIndex {
    /// The index of folder `dir`.
    pub fn in_dir(dir: &Path) -> Self {
        Self { path: dir.join(INDEX_FILE) }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Every row, as column → field (an empty map list for a missing file).
    pub fn read(&self) -> Result<Vec<std::collections::BTreeMap<String, String>>, RecordError> {
        let text = match std::fs::read_to_string(&self.path) {
            Ok(s) => s,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(source) => return Err(RecordError::Io { path: self.path.clone(), source }),
        };
        let mut rows = parse_csv(&text).into_iter();
        let header = rows.next().unwrap_or_default();
        Ok(rows.map(|r| header.iter().cloned().zip(r).collect()).collect())
    }

    /// Appends a row, writing the header first into a new file. A file whose header differs (an
    /// older column set) is refused rather than mixed. The new table is written to
    /// `trials.csv.tmp`, synced and renamed over `trials.csv`, under an exclusive lock on
    /// `trials.csv.lock` (released by the OS if the process dies).
    pub fn append(&self, row: &TrialRow) -> Result<(), RecordError> {
        // One append at a time in this process (the file lock is per open file, not per thread,
        // on some systems), then across processes.
        static APPEND: std::sync::Mutex<()> = std::sync::Mutex::new(());
        let _one_at_a_time = APPEND.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let io = |source| RecordError::Io { path: self.path.clone(), source };
        if let Some(dir) = self.path.parent() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let lock = OpenOptions::new().create(true).truncate(false).write(true).open(self.path.with_extension("csv.lock")).map_err(io)?;
        lock.lock().map_err(io)?;
        let existing = match std::fs::read_to_string(&self.path) {
            Ok(s) => Some(s),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io(e)),
        };
        let mut out = String::new();
        match existing.as_deref() {
            None | Some("") => out.push_str(&header_line()),
            Some(text) => {
                let first = text.lines().next().unwrap_or("");
                if first != header_line().trim_end() {
                    return Err(io(std::io::Error::other(format!(
                        "its header is not this build's ({} columns expected): start a new folder or move the old index away",
                        COLUMNS.len()
                    ))));
                }
                if !text.ends_with('\n') {
                    out.push('\n');
                }
            }
        }
        out.push_str(&row.to_csv_line());
        let tmp = self.path.with_extension("csv.tmp");
        let mut f = std::fs::File::create(&tmp).map_err(io)?;
        f.write_all(existing.as_deref().unwrap_or("").as_bytes()).map_err(io)?;
        f.write_all(out.as_bytes()).map_err(io)?;
        f.sync_all().map_err(io)?;
        drop(f);
        std::fs::rename(&tmp, &self.path).map_err(io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_have_every_column_and_empty_unknowns() {
        let row = TrialRow { file: "a,b.mcap".into(), recorded: true, metrics: TrialMetrics { scenario: "default".into(), seed: 4, max_force_n: Some(0.0), ..Default::default() }, ..Default::default() };
        let f = row.fields();
        assert_eq!(f.len(), COLUMNS.len());
        let col = |name: &str| f[COLUMNS.iter().position(|c| *c == name).unwrap()].clone();
        assert_eq!(col("seed"), "4");
        assert_eq!(col("max_force_n"), "0");
        assert_eq!(col("efficiency"), "");
        assert_eq!(col("achieved_base_x_m"), "");
        assert!(row.to_csv_line().starts_with("\"a,b.mcap\",true,0,default,4,"));
    }

    #[test]
    fn append_writes_the_header_once_and_refuses_a_foreign_header() {
        let dir = std::env::temp_dir().join(format!("felis-index-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let idx = TrialIndex::in_dir(&dir);
        let row = TrialRow { file: "x.mcap".into(), ..Default::default() };
        idx.append(&row).unwrap();
        idx.append(&row).unwrap();
        let text = std::fs::read_to_string(idx.path()).unwrap();
        assert_eq!(text.lines().count(), 3);
        assert_eq!(text.lines().next().unwrap(), COLUMNS.join(","));
        std::fs::write(idx.path(), "a,b\n1,2\n").unwrap();
        assert!(idx.append(&row).unwrap_err().to_string().contains("header"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn rows_read_back_with_commas_quotes_and_newlines() {
        let row = TrialRow {
            file: "a,b.mcap".into(),
            metrics: TrialMetrics { failure: Some("navigate: said \"no\",\nthen stopped".into()), ..Default::default() },
            ..Default::default()
        };
        let text = format!("{}{}", header_line(), row.to_csv_line());
        let rows = parse_csv(&text);
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1], row.fields());
        assert_eq!(parse_csv("a,\"\"\r\nb"), vec![vec!["a".to_string(), String::new()], vec!["b".to_string()]]);
    }

    #[test]
    fn parallel_appends_write_one_header_and_every_row() {
        let dir = std::env::temp_dir().join(format!("felis-index-par-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let idx = TrialIndex::in_dir(&dir);
        std::thread::scope(|s| {
            for i in 0..8 {
                let idx = idx.clone();
                s.spawn(move || idx.append(&TrialRow { file: format!("{i}.mcap"), ..Default::default() }).unwrap());
            }
        });
        let text = std::fs::read_to_string(idx.path()).unwrap();
        assert_eq!(text.lines().filter(|l| *l == COLUMNS.join(",")).count(), 1, "{text}");
        let rows = idx.read().unwrap();
        assert_eq!(rows.len(), 8);
        assert!((0..8).all(|i| rows.iter().any(|r| r["file"] == format!("{i}.mcap"))));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
