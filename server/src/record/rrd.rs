//! `felis export-rrd` with the `rerun` feature (issue 9 "Rerun: `felis export-rrd FILE.mcap` … so
//! `rerun FILE.rrd` shows the trial"): the items of `record::rrd_map` as Rerun archetypes, on one
//! `sim_time` timeline, written to an `.rrd` file with the `rerun` SDK's file sink. Behind a
//! non-default cargo feature: the SDK is hundreds of crates (docs/recording.md has the build time).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rerun::{AsComponents, RecordingStream};

use super::reader::Recording;
use super::rrd_map::{Item, MapState, Rgba, message_items, static_items};

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum RrdError {
    /// The Rerun SDK refused (the file cannot be created, a write failed).
    #[error("cannot write {path}: {reason}")]
    Write {
        /// The `.rrd` file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// What an export did.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ExportReport {
    /// The `.rrd` file.
    pub out: PathBuf,
    /// Its size, bytes.
    pub bytes: u64,
    /// Messages read from the recording.
    pub messages: u64,
    /// Rerun log calls made.
    pub logged: u64,
    /// Messages that did not decode, per topic (skipped).
    pub skipped: BTreeMap<String, u64>,
    /// The reader's warnings (cut file, foreign channels, …).
    pub warnings: Vec<String>,
}

fn color(c: &Rgba) -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
}

fn archetype(item: &Item) -> Box<dyn AsComponents> {
    match item {
        Item::Transform { translation, rotation_xyzw, .. } => {
            Box::new(rerun::Transform3D::from_translation_rotation(*translation, rerun::Quaternion::from_xyzw(*rotation_xyzw)))
        }
        Item::Points { positions, colors, radii, labels, .. } => {
            let mut p = rerun::Points3D::new(positions.iter().copied()).with_colors(colors.iter().map(color));
            if !radii.is_empty() {
                p = p.with_radii(radii.iter().copied());
            }
            if !labels.is_empty() {
                p = p.with_labels(labels.iter().cloned());
            }
            Box::new(p)
        }
        Item::Boxes { centers, half_sizes, rotations_xyzw, colors, .. } => Box::new(
            rerun::Boxes3D::from_centers_and_half_sizes(centers.iter().copied(), half_sizes.iter().copied())
                .with_quaternions(rotations_xyzw.iter().map(|q| rerun::Quaternion::from_xyzw(*q)))
                .with_colors(colors.iter().map(color)),
        ),
        Item::Arrows { origins, vectors, colors, .. } => {
            Box::new(rerun::Arrows3D::from_vectors(vectors.iter().copied()).with_origins(origins.iter().copied()).with_colors(colors.iter().map(color)))
        }
        Item::Lines { strips, colors, .. } => Box::new(rerun::LineStrips3D::new(strips.iter().cloned()).with_colors(colors.iter().map(color))),
        Item::Scalars { values, .. } => Box::new(rerun::Scalars::new(values.iter().copied())),
        Item::SeriesNames { names, .. } => Box::new(rerun::SeriesLines::new().with_names(names.iter().cloned())),
        Item::Text { text, level, .. } => Box::new(rerun::TextLog::new(text.clone()).with_level(*level)),
        Item::Document { markdown, .. } => Box::new(rerun::TextDocument::from_markdown(markdown.clone())),
        Item::Clear { .. } => Box::new(rerun::Clear::recursive()),
    }
}

fn log(s: &RecordingStream, item: &Item, is_static: bool, out: &Path) -> Result<(), RrdError> {
    let a = archetype(item);
    let r = if is_static { s.log_static(item.path(), a.as_ref()) } else { s.log(item.path(), a.as_ref()) };
    r.map_err(|e| RrdError::Write { path: out.to_path_buf(), reason: e.to_string() })
}

/// Exports `rec` (every message the reader could read: a cut file exports up to the cut) to `out`.
pub fn export(rec: &Recording, out: &Path) -> Result<ExportReport, RrdError> {
    let write_err = |e: &dyn std::fmt::Display| RrdError::Write { path: out.to_path_buf(), reason: e.to_string() };
    let scan = rec.scan(true);
    let stream = rerun::RecordingStreamBuilder::new("felis").save(out).map_err(|e| write_err(&e))?;
    stream.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(|e| write_err(&e))?;
    let mut logged = 1u64;
    for item in static_items() {
        log(&stream, &item, true, out)?;
        logged += 1;
    }
    let mut st = MapState::default();
    for m in &scan.messages {
        stream.set_duration_secs("sim_time", m.log_time_ns as f64 * 1e-9);
        for item in message_items(m, &mut st) {
            log(&stream, &item, false, out)?;
            logged += 1;
        }
    }
    stream.flush_blocking().map_err(|e| write_err(&e))?;
    drop(stream);
    Ok(ExportReport {
        out: out.to_path_buf(),
        bytes: std::fs::metadata(out).map(|m| m.len()).unwrap_or(0),
        messages: scan.messages.len() as u64,
        logged,
        skipped: st.skipped,
        warnings: scan.summary.warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::samples::{Cloud, Frames, PerceptionSnapshot, PhaseChange, PolicyVector, Sample, TrialMeta, WorldPose};
    use crate::record::{Recorder, RecorderOptions};

    #[test]
    fn a_recording_exports_to_an_rrd_file() {
        let dir = std::env::temp_dir().join(format!("felis-rrd-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mcap = dir.join("t.mcap");
        let rec = Recorder::start_file(&mcap, TrialMeta { scenario: "unit".into(), ..TrialMeta::default() }, RecorderOptions::blocking()).unwrap();
        let spec = crate::perception::synthetic::SceneSpec::rock_on_slope(6_000, 1);
        let cloud = crate::perception::synthetic::generate(&spec).points;
        let run = crate::affordance::pipeline::run(&cloud, &crate::affordance::RobotPose::default(), &crate::affordance::PipelineConfig::default()).unwrap();
        for k in 0..20 {
            let t = k as f64 * 0.02;
            let base = WorldPose { p_w: [0.01 * k as f64, 0.0, 0.3], q_wxyz: [1.0, 0.0, 0.0, 0.0] };
            rec.record(t, Sample::Frames(Frames { base, feet_w: [[0.2, 0.1, 0.0]; 4], rock: None }));
            rec.record(t, Sample::Observation(PolicyVector::new("pedipulation", &[0.1; 53])));
        }
        rec.record(0.1, Sample::Lidar(Cloud { frame: "world".into(), points: vec![[1.0, 0.0, 0.0]; 100], hits: vec![1; 100] }));
        rec.record(0.2, Sample::Perception(Box::new(PerceptionSnapshot::from_run(&run, "world"))));
        rec.record(0.3, Sample::Mission(PhaseChange { phase: felis_shared::mission::Phase::Push, detail: String::new() }));
        assert!(rec.finish(None).is_recorded());
        let out = dir.join("t.rrd");
        let r = export(&Recording::open(&mcap).unwrap(), &out).unwrap();
        assert_eq!(r.messages, 20 + 20 + 1 + 5 + 1);
        assert!(r.skipped.is_empty() && r.warnings.is_empty(), "{r:?}");
        let bytes = std::fs::read(&out).unwrap();
        assert_eq!(&bytes[..4], b"RRF2", "a Rerun file");
        assert!(bytes.len() as u64 == r.bytes && r.bytes > 10_000, "{} bytes", r.bytes);
        assert!(export(&Recording::open(&mcap).unwrap(), &dir.join("no/such/dir/t.rrd")).is_err(), "an unwritable output is an error");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
