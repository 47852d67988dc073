//! LeRobotDataset v2.1, for tools that still read v2: one parquet and one mp4 per episode.
//! ```text
//! meta/info.json              codebase_version "v2.1", total_chunks, total_videos, paths
//! meta/episodes.jsonl         {"episode_index", "tasks", "length", + pushbench's seed/success/...}
//! meta/episodes_stats.jsonl   {"episode_index", "stats": {feature: {min, max, mean, std, q.., count}}}
//! meta/tasks.jsonl            {"task_index", "task"}
//! meta/stats.json             dataset statistics (v2.0 style, kept for older readers)
//! data/chunk-000/episode_000000.parquet
//! videos/chunk-000/observation.image/episode_000000.mp4
//! ```
//! Timestamps restart at 0 in every episode; `index` is global.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{Map, Value, json};

use crate::DemosError;
use crate::config::task_text;
use crate::lerobot::{
    FPS, IMAGE_KEY, Placement, StatsAccumulator, episode_stats, features, frame_batch, write_info,
    write_table,
};
use crate::record::EpisodeRecord;
use crate::video::{EncodedVideo, write_mp4};

/// Episodes per chunk folder.
pub const CHUNKS_SIZE: usize = 1000;

/// Writes a v2.1 dataset episode by episode.
pub struct LeRobotV21Writer {
    root: PathBuf,
    environment_state: bool,
    episodes: std::io::BufWriter<std::fs::File>,
    episodes_stats: std::io::BufWriter<std::fs::File>,
    tasks: Vec<String>,
    stats: StatsAccumulator,
    n_episodes: usize,
    total_frames: i64,
}

impl LeRobotV21Writer {
    /// Starts a dataset in the (existing, empty) directory `root`.
    pub fn create(root: &Path, environment_state: bool) -> Result<LeRobotV21Writer, DemosError> {
        std::fs::create_dir_all(root.join("meta"))?;
        let open = |name: &str| -> Result<_, DemosError> {
            Ok(std::io::BufWriter::new(std::fs::File::create(
                root.join("meta").join(name),
            )?))
        };
        Ok(LeRobotV21Writer {
            root: root.to_path_buf(),
            environment_state,
            episodes: open("episodes.jsonl")?,
            episodes_stats: open("episodes_stats.jsonl")?,
            tasks: Vec::new(),
            stats: StatsAccumulator::default(),
            n_episodes: 0,
            total_frames: 0,
        })
    }

    /// Appends an episode and its encoded video.
    pub fn add(&mut self, ep: &EpisodeRecord, video: &EncodedVideo) -> Result<(), DemosError> {
        let text = task_text(ep.task);
        let task_index = match self.tasks.iter().position(|t| *t == text) {
            Some(i) => i,
            None => {
                self.tasks.push(text.clone());
                self.tasks.len() - 1
            }
        };
        let e = self.n_episodes;
        let at = Placement {
            episode_index: e as i64,
            first_index: self.total_frames,
            task_index: task_index as i64,
        };
        let chunk = e / CHUNKS_SIZE;
        let data = self
            .root
            .join(format!("data/chunk-{chunk:03}/episode_{e:06}.parquet"));
        std::fs::create_dir_all(data.parent().unwrap_or(&self.root))?;
        write_table(&data, &frame_batch(ep, at, self.environment_state)?)?;
        let vid = self.root.join(format!(
            "videos/chunk-{chunk:03}/{IMAGE_KEY}/episode_{e:06}.mp4"
        ));
        std::fs::create_dir_all(vid.parent().unwrap_or(&self.root))?;
        write_mp4(&vid, video, FPS)?;
        let line = json!({
            "episode_index": e, "tasks": [text], "length": ep.len(),
            "seed": ep.seed, "success": ep.success, "final_coverage": ep.final_coverage,
            "pushes": ep.pushes,
        });
        writeln!(self.episodes, "{line}")?;
        let mut st = Map::new();
        for (k, s) in episode_stats(ep, at, self.environment_state) {
            st.insert(k, s.to_json());
        }
        writeln!(
            self.episodes_stats,
            "{}",
            json!({"episode_index": e, "stats": Value::Object(st)})
        )?;
        self.stats.add(ep, at, self.environment_state);
        self.n_episodes += 1;
        self.total_frames += ep.len() as i64;
        Ok(())
    }

    /// Writes the remaining metadata. `extra` is merged into `info.json`.
    pub fn finish(mut self, extra: Value) -> Result<(), DemosError> {
        self.episodes.flush()?;
        self.episodes_stats.flush()?;
        let mut tasks =
            std::io::BufWriter::new(std::fs::File::create(self.root.join("meta/tasks.jsonl"))?);
        for (i, t) in self.tasks.iter().enumerate() {
            writeln!(tasks, "{}", json!({"task_index": i, "task": t}))?;
        }
        tasks.flush()?;
        std::fs::write(
            self.root.join("meta/stats.json"),
            serde_json::to_string_pretty(&self.stats.to_json())?,
        )?;
        let n = self.n_episodes;
        let info = json!({
            "codebase_version": "v2.1",
            "robot_type": null,
            "total_episodes": n,
            "total_frames": self.total_frames,
            "total_tasks": self.tasks.len(),
            "total_videos": n,
            "total_chunks": n.div_ceil(CHUNKS_SIZE).max(1),
            "chunks_size": CHUNKS_SIZE,
            "fps": FPS,
            "splits": {"train": format!("0:{n}")},
            "data_path": "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet",
            "video_path": "videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4",
            "features": features(self.environment_state, false),
        });
        write_info(&self.root, info, extra)
    }
}
