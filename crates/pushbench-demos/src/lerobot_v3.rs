//! LeRobotDataset v3.0, the layout lerobot ≥ 0.4 reads:
//! ```text
//! meta/info.json                                   codebase_version "v3.0", fps, features, paths
//! meta/stats.json                                  exact dataset statistics
//! meta/tasks.parquet                               task text (pandas index) -> task_index
//! meta/episodes/chunk-000/file-000.parquet         one row per episode (+ its stats)
//! data/chunk-000/file-000.parquet                  one row per frame, episodes one after another
//! videos/observation.image/chunk-000/file-000.mp4  the frames, episodes one after another
//! ```
//! A data file holds at most ~100 MB and a video file ~200 MB (LeRobot's defaults), then
//! the next `file-NNN` starts (and the next `chunk-NNN` after 1000 files). Episode `e`'s
//! frame `k` is at `videos/.../from_timestamp + k / fps` in its video file.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::builder::{ListBuilder, StringBuilder};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, UInt64Array};
use arrow_schema::{Field, Schema};
use parquet::arrow::ArrowWriter;
use serde_json::{Value, json};

use crate::DemosError;
use crate::config::task_text;
use crate::lerobot::{
    FPS, IMAGE_KEY, Placement, StatsAccumulator, episode_stats, features, frame_batch,
    stats_column, write_info, write_table, writer_props,
};
use crate::record::EpisodeRecord;
use crate::stats::{FeatureStats, QUANTILES};
use crate::video::{EncodedVideo, Mp4Sink};

/// Files per chunk folder.
pub const CHUNKS_SIZE: u64 = 1000;
/// Data file size limit, MB.
pub const DATA_FILE_MB: u64 = 100;
/// Video file size limit, MB.
pub const VIDEO_FILE_MB: u64 = 200;

fn data_path(chunk: u64, file: u64) -> String {
    format!("data/chunk-{chunk:03}/file-{file:03}.parquet")
}

fn video_path(chunk: u64, file: u64) -> String {
    format!("videos/{IMAGE_KEY}/chunk-{chunk:03}/file-{file:03}.mp4")
}

fn next_file(chunk: u64, file: u64) -> (u64, u64) {
    if file + 1 == CHUNKS_SIZE {
        (chunk + 1, 0)
    } else {
        (chunk, file + 1)
    }
}

struct EpisodeRow {
    index: i64,
    task: String,
    length: i64,
    data: (u64, u64),
    from_index: i64,
    video: (u64, u64),
    from_ts: f64,
    to_ts: f64,
    seed: u64,
    success: bool,
    coverage: f64,
    pushes: u64,
    stats: Vec<(String, FeatureStats)>,
}

/// Writes a v3.0 dataset episode by episode.
pub struct LeRobotV3Writer {
    root: PathBuf,
    environment_state: bool,
    data: Option<(ArrowWriter<File>, (u64, u64))>,
    data_loc: (u64, u64),
    video: Option<(Mp4Sink, (u64, u64), u64)>,
    video_loc: (u64, u64),
    tasks: Vec<String>,
    rows: Vec<EpisodeRow>,
    stats: StatsAccumulator,
    total_frames: i64,
}

impl LeRobotV3Writer {
    /// Starts a dataset in the (existing, empty) directory `root`.
    pub fn create(root: &Path, environment_state: bool) -> Result<LeRobotV3Writer, DemosError> {
        std::fs::create_dir_all(root.join("meta/episodes/chunk-000"))?;
        Ok(LeRobotV3Writer {
            root: root.to_path_buf(),
            environment_state,
            data: None,
            data_loc: (0, 0),
            video: None,
            video_loc: (0, 0),
            tasks: Vec::new(),
            rows: Vec::new(),
            stats: StatsAccumulator::default(),
            total_frames: 0,
        })
    }

    fn task_index(&mut self, text: String) -> i64 {
        match self.tasks.iter().position(|t| *t == text) {
            Some(i) => i as i64,
            None => {
                self.tasks.push(text);
                self.tasks.len() as i64 - 1
            }
        }
    }

    /// Appends an episode and its encoded video.
    pub fn add(&mut self, ep: &EpisodeRecord, video: &EncodedVideo) -> Result<(), DemosError> {
        if video.frames.len() != ep.len() {
            return Err(DemosError::Internal(format!(
                "{} video frames for {} data frames",
                video.frames.len(),
                ep.len()
            )));
        }
        let text = task_text(ep.task);
        let at = Placement {
            episode_index: self.rows.len() as i64,
            first_index: self.total_frames,
            task_index: self.task_index(text.clone()),
        };
        // Data file (roll over at the size limit, as LeRobot does).
        let batch = frame_batch(ep, at, self.environment_state)?;
        if let Some((w, _)) = &self.data {
            let size = w.bytes_written() + w.in_progress_size();
            if size as u64 >= DATA_FILE_MB * 1_000_000 {
                let (w, _) = self.data.take().expect("checked above");
                w.close()?;
                self.data_loc = next_file(self.data_loc.0, self.data_loc.1);
            }
        }
        if self.data.is_none() {
            let rel = data_path(self.data_loc.0, self.data_loc.1);
            let path = self.root.join(&rel);
            std::fs::create_dir_all(path.parent().unwrap_or(&self.root))?;
            let w =
                ArrowWriter::try_new(File::create(&path)?, batch.schema(), Some(writer_props()))?;
            self.data = Some((w, self.data_loc));
        }
        let (w, data_loc) = self.data.as_mut().expect("opened above");
        let data_loc = *data_loc;
        w.write(&batch)?;
        // Video file.
        let ep_bytes: u64 = video.frames.iter().map(|f| f.data.len() as u64).sum();
        if let Some((_, _, bytes)) = &self.video
            && bytes + ep_bytes >= VIDEO_FILE_MB * 1_000_000
        {
            let (sink, _, _) = self.video.take().expect("checked above");
            sink.finish()?;
            self.video_loc = next_file(self.video_loc.0, self.video_loc.1);
        }
        if self.video.is_none() {
            let path = self
                .root
                .join(video_path(self.video_loc.0, self.video_loc.1));
            std::fs::create_dir_all(path.parent().unwrap_or(&self.root))?;
            self.video = Some((Mp4Sink::create(&path, video, FPS)?, self.video_loc, 0));
        }
        let (sink, video_loc, bytes) = self.video.as_mut().expect("opened above");
        let from_ts = sink.duration_s();
        sink.append(video)?;
        *bytes += ep_bytes;
        let to_ts = sink.duration_s();
        let video_loc = *video_loc;

        self.stats.add(ep, at, self.environment_state);
        self.rows.push(EpisodeRow {
            index: at.episode_index,
            task: text,
            length: ep.len() as i64,
            data: data_loc,
            from_index: at.first_index,
            video: video_loc,
            from_ts,
            to_ts,
            seed: ep.seed,
            success: ep.success,
            coverage: ep.final_coverage,
            pushes: u64::from(ep.pushes),
            stats: episode_stats(ep, at, self.environment_state),
        });
        self.total_frames += ep.len() as i64;
        Ok(())
    }

    fn episodes_batch(&self) -> Result<RecordBatch, DemosError> {
        let rows = &self.rows;
        let i64s = |f: &dyn Fn(&EpisodeRow) -> i64| -> ArrayRef {
            Arc::new(Int64Array::from_iter_values(rows.iter().map(f)))
        };
        let f64s = |f: &dyn Fn(&EpisodeRow) -> f64| -> ArrayRef {
            Arc::new(Float64Array::from_iter_values(rows.iter().map(f)))
        };
        let mut tasks = ListBuilder::new(StringBuilder::new());
        for r in rows {
            tasks.values().append_value(&r.task);
            tasks.append(true);
        }
        let vk = format!("videos/{IMAGE_KEY}");
        let mut cols: Vec<(String, ArrayRef)> = vec![
            ("episode_index".into(), i64s(&|r| r.index)),
            ("tasks".into(), Arc::new(tasks.finish()) as ArrayRef),
            ("length".into(), i64s(&|r| r.length)),
            ("data/chunk_index".into(), i64s(&|r| r.data.0 as i64)),
            ("data/file_index".into(), i64s(&|r| r.data.1 as i64)),
            ("dataset_from_index".into(), i64s(&|r| r.from_index)),
            (
                "dataset_to_index".into(),
                i64s(&|r| r.from_index + r.length),
            ),
            (format!("{vk}/chunk_index"), i64s(&|r| r.video.0 as i64)),
            (format!("{vk}/file_index"), i64s(&|r| r.video.1 as i64)),
            (format!("{vk}/from_timestamp"), f64s(&|r| r.from_ts)),
            (format!("{vk}/to_timestamp"), f64s(&|r| r.to_ts)),
            ("meta/episodes/chunk_index".into(), i64s(&|_| 0)),
            ("meta/episodes/file_index".into(), i64s(&|_| 0)),
            (
                "pushbench/seed".into(),
                Arc::new(UInt64Array::from_iter_values(rows.iter().map(|r| r.seed))) as ArrayRef,
            ),
            (
                "pushbench/success".into(),
                Arc::new(BooleanArray::from(
                    rows.iter().map(|r| Some(r.success)).collect::<Vec<_>>(),
                )) as ArrayRef,
            ),
            ("pushbench/final_coverage".into(), f64s(&|r| r.coverage)),
            ("pushbench/pushes".into(), i64s(&|r| r.pushes as i64)),
        ];
        if let Some(first) = rows.first() {
            for (fi, (key, fs)) in first.stats.iter().enumerate() {
                let pick = |name: &str, r: &EpisodeRow| -> Vec<f64> {
                    let s = &r.stats[fi].1;
                    match name {
                        "min" => s.min.clone(),
                        "max" => s.max.clone(),
                        "mean" => s.mean.clone(),
                        "std" => s.std.clone(),
                        q => {
                            let qi = QUANTILES.iter().position(|(_, k)| *k == q).unwrap_or(0);
                            s.quantiles[qi].clone()
                        }
                    }
                };
                let mut names = vec!["min", "max", "mean", "std"];
                names.extend(QUANTILES.iter().map(|(_, k)| *k));
                for name in names {
                    let vals: Vec<Vec<f64>> = rows.iter().map(|r| pick(name, r)).collect();
                    let refs: Vec<&[f64]> = vals.iter().map(|v| v.as_slice()).collect();
                    cols.push((format!("stats/{key}/{name}"), stats_column(&refs, fs.image)));
                }
                let mut counts = ListBuilder::new(arrow_array::builder::Int64Builder::new());
                for r in rows {
                    counts.values().append_value(r.stats[fi].1.count as i64);
                    counts.append(true);
                }
                cols.push((
                    format!("stats/{key}/count"),
                    Arc::new(counts.finish()) as ArrayRef,
                ));
            }
        }
        let schema = Schema::new(
            cols.iter()
                .map(|(k, a)| Field::new(k, a.data_type().clone(), true))
                .collect::<Vec<_>>(),
        );
        Ok(RecordBatch::try_new(
            Arc::new(schema),
            cols.into_iter().map(|(_, a)| a).collect(),
        )?)
    }

    /// Closes the files and writes the metadata. `extra` is merged into `info.json`.
    pub fn finish(mut self, extra: Value) -> Result<(), DemosError> {
        if let Some((w, _)) = self.data.take() {
            w.close()?;
        }
        if let Some((sink, _, _)) = self.video.take() {
            sink.finish()?;
        }
        if self.rows.is_empty() {
            // An empty but valid dataset: an empty frame table.
            let path = self.root.join(data_path(0, 0));
            std::fs::create_dir_all(path.parent().unwrap_or(&self.root))?;
            let schema = crate::lerobot::frame_schema(self.environment_state);
            write_table(&path, &RecordBatch::new_empty(schema))?;
        }
        write_table(
            &self.root.join("meta/tasks.parquet"),
            &crate::lerobot::tasks_batch(&self.tasks)?,
        )?;
        write_table(
            &self.root.join("meta/episodes/chunk-000/file-000.parquet"),
            &self.episodes_batch()?,
        )?;
        std::fs::write(
            self.root.join("meta/stats.json"),
            serde_json::to_string_pretty(&self.stats.to_json())?,
        )?;
        let info = json!({
            "codebase_version": "v3.0",
            "robot_type": null,
            "total_episodes": self.rows.len(),
            "total_frames": self.total_frames,
            "total_tasks": self.tasks.len(),
            "chunks_size": CHUNKS_SIZE,
            "data_files_size_in_mb": DATA_FILE_MB,
            "video_files_size_in_mb": VIDEO_FILE_MB,
            "fps": FPS,
            "splits": {"train": format!("0:{}", self.rows.len())},
            "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
            "video_path": "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4",
            "features": features(self.environment_state, true),
        });
        write_info(&self.root, info, extra)
    }
}
