//! What LeRobot v3.0 and v2.1 share: features, frame tables, statistics, task tables.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::builder::{FixedSizeListBuilder, Float32Builder, Float64Builder, ListBuilder};
use arrow_array::{ArrayRef, BooleanArray, Float32Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use serde_json::{Map, Value, json};

use crate::DemosError;
use crate::record::{EpisodeRecord, IMAGE_SIZE};
use crate::stats::{FeatureStats, ImageHistogram};

/// Frames per second of every pushbench dataset (gym_pusht's control rate).
pub const FPS: u32 = 10;
/// The camera feature.
pub const IMAGE_KEY: &str = "observation.image";

/// Names of the 5-value state.
pub const ENV_STATE_NAMES: [&str; 5] = ["agent_x", "agent_y", "block_x", "block_y", "block_angle"];

/// Writes `meta/info.json` under `root`: `info` with the keys of `extra` (an object) merged
/// in, pretty-printed (both LeRobot versions).
pub fn write_info(root: &Path, mut info: Value, extra: Value) -> Result<(), DemosError> {
    if let (Value::Object(m), Value::Object(e)) = (&mut info, extra) {
        m.extend(e);
    }
    std::fs::write(
        root.join("meta/info.json"),
        serde_json::to_string_pretty(&info)?,
    )?;
    Ok(())
}

/// The `features` object of `info.json` (the video feature's `info` is filled in by
/// [`video_feature_info`]). Order: image, state, [environment state], action, then the
/// bookkeeping columns.
pub fn features(environment_state: bool, codebase_v3: bool) -> Value {
    let mut f = Map::new();
    let channel = if codebase_v3 { "channels" } else { "channel" };
    f.insert(
        IMAGE_KEY.into(),
        json!({"dtype": "video", "shape": [IMAGE_SIZE, IMAGE_SIZE, 3],
               "names": ["height", "width", channel], "info": video_feature_info()}),
    );
    f.insert(
        "observation.state".into(),
        json!({"dtype": "float32", "shape": [2], "names": {"motors": ["motor_0", "motor_1"]}}),
    );
    if environment_state {
        f.insert(
            "observation.environment_state".into(),
            json!({"dtype": "float32", "shape": [5], "names": ENV_STATE_NAMES}),
        );
    }
    f.insert(
        "action".into(),
        json!({"dtype": "float32", "shape": [2], "names": {"motors": ["motor_0", "motor_1"]}}),
    );
    for (k, dt) in [
        ("episode_index", "int64"),
        ("frame_index", "int64"),
        ("timestamp", "float32"),
        ("next.reward", "float32"),
        ("next.done", "bool"),
        ("next.success", "bool"),
        ("index", "int64"),
        ("task_index", "int64"),
    ] {
        f.insert(k.into(), json!({"dtype": dt, "shape": [1], "names": null}));
    }
    Value::Object(f)
}

/// The video stream description LeRobot stores under the video feature's `info`.
pub fn video_feature_info() -> Value {
    json!({
        "video.height": IMAGE_SIZE, "video.width": IMAGE_SIZE, "video.codec": "h264",
        "video.pix_fmt": "yuv420p", "video.is_depth_map": false, "video.fps": FPS,
        "video.channels": 3, "has_audio": false
    })
}

fn vec_field(name: &str, n: i32) -> Field {
    Field::new(
        name,
        DataType::FixedSizeList(Arc::new(Field::new("item", DataType::Float32, true)), n),
        true,
    )
}

/// The Arrow schema of the frame table.
pub fn frame_schema(environment_state: bool) -> Arc<Schema> {
    let mut fields = vec![vec_field("observation.state", 2)];
    if environment_state {
        fields.push(vec_field("observation.environment_state", 5));
    }
    fields.push(vec_field("action", 2));
    for (k, dt) in [
        ("episode_index", DataType::Int64),
        ("frame_index", DataType::Int64),
        ("timestamp", DataType::Float32),
        ("next.reward", DataType::Float32),
        ("next.done", DataType::Boolean),
        ("next.success", DataType::Boolean),
        ("index", DataType::Int64),
        ("task_index", DataType::Int64),
    ] {
        fields.push(Field::new(k, dt, true));
    }
    Arc::new(Schema::new(fields))
}

/// Where an episode sits in the dataset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Placement {
    /// Episode index in the dataset.
    pub episode_index: i64,
    /// Global index of its first frame.
    pub first_index: i64,
    /// Its task's index in the task table.
    pub task_index: i64,
}

fn fixed_list<const N: usize>(rows: impl Iterator<Item = [f32; N]>) -> ArrayRef {
    let mut b = FixedSizeListBuilder::new(Float32Builder::new(), N as i32)
        .with_field(Arc::new(Field::new("item", DataType::Float32, true)));
    for row in rows {
        for v in row {
            b.values().append_value(v);
        }
        b.append(true);
    }
    Arc::new(b.finish())
}

/// The frame rows of one episode.
pub fn frame_batch(
    ep: &EpisodeRecord,
    at: Placement,
    environment_state: bool,
) -> Result<RecordBatch, DemosError> {
    let n = ep.len();
    let mut cols: Vec<ArrayRef> = vec![fixed_list(
        ep.obs.iter().map(|o| [o[0] as f32, o[1] as f32]),
    )];
    if environment_state {
        cols.push(fixed_list(ep.obs.iter().map(|o| o.map(|v| v as f32))));
    }
    cols.push(fixed_list(ep.actions.iter().map(|a| a.map(|v| v as f32))));
    cols.push(Arc::new(Int64Array::from(vec![at.episode_index; n])));
    cols.push(Arc::new(Int64Array::from_iter_values(0..n as i64)));
    cols.push(Arc::new(Float32Array::from_iter_values(
        (0..n).map(timestamp),
    )));
    cols.push(Arc::new(Float32Array::from_iter_values(
        ep.rewards.iter().map(|&r| r as f32),
    )));
    cols.push(Arc::new(BooleanArray::from(ep.dones.clone())));
    cols.push(Arc::new(BooleanArray::from(ep.successes.clone())));
    cols.push(Arc::new(Int64Array::from_iter_values(
        (0..n as i64).map(|k| at.first_index + k),
    )));
    cols.push(Arc::new(Int64Array::from(vec![at.task_index; n])));
    Ok(RecordBatch::try_new(frame_schema(environment_state), cols)?)
}

/// Frame `k`'s timestamp within its episode, s (float32, as LeRobot stores it).
pub fn timestamp(k: usize) -> f32 {
    (k as f64 / f64::from(FPS)) as f32
}

/// Parquet writer properties: snappy, like LeRobot's files.
pub fn writer_props() -> WriterProperties {
    WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by("pushbench-demos".to_string())
        .build()
}

/// Writes one table to a parquet file. Arrow schema metadata (e.g. `pandas`) is also put in
/// the file's key-value metadata, as pyarrow does.
pub fn write_table(path: &Path, batch: &RecordBatch) -> Result<(), DemosError> {
    let file = File::create(path)?;
    let kv: Vec<KeyValue> = batch
        .schema()
        .metadata()
        .iter()
        .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
        .collect();
    let props = if kv.is_empty() {
        writer_props()
    } else {
        WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_created_by("pushbench-demos".to_string())
            .set_key_value_metadata(Some(kv))
            .build()
    };
    let mut w = ArrowWriter::try_new(file, batch.schema(), Some(props))?;
    w.write(batch)?;
    w.close()?;
    Ok(())
}

/// `meta/tasks.parquet`: a pandas frame indexed by the task text with a `task_index`
/// column, including the `pandas` schema metadata that makes `pd.read_parquet` restore the
/// index (without it the text reads back as a plain column and `.name` gives 0).
pub fn tasks_batch(tasks: &[String]) -> Result<RecordBatch, DemosError> {
    let pandas = json!({
        "index_columns": ["__index_level_0__"],
        "column_indexes": [{"name": null, "field_name": null, "pandas_type": "unicode",
                            "numpy_type": "object", "metadata": {"encoding": "UTF-8"}}],
        "columns": [
            {"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
             "numpy_type": "int64", "metadata": null},
            {"name": null, "field_name": "__index_level_0__", "pandas_type": "unicode",
             "numpy_type": "object", "metadata": null}
        ],
        "creator": {"library": "pyarrow", "version": "21.0.0"},
        "pandas_version": "2.2.3"
    });
    let schema = Schema::new(vec![
        Field::new("task_index", DataType::Int64, true),
        Field::new("__index_level_0__", DataType::Utf8, true),
    ])
    .with_metadata([("pandas".to_string(), pandas.to_string())]);
    Ok(RecordBatch::try_new(
        Arc::new(schema),
        vec![
            Arc::new(Int64Array::from_iter_values(0..tasks.len() as i64)) as ArrayRef,
            Arc::new(StringArray::from_iter_values(tasks.iter())) as ArrayRef,
        ],
    )?)
}

/// Exact statistics of every feature over a set of episodes.
#[derive(Debug, Clone, Default)]
pub struct StatsAccumulator {
    image: ImageHistogram,
    columns: Vec<(String, Vec<Vec<f64>>)>,
}

impl StatsAccumulator {
    /// Adds an episode placed at `at`.
    pub fn add(&mut self, ep: &EpisodeRecord, at: Placement, environment_state: bool) {
        self.image.merge(&ep.image_hist);
        let n = ep.len();
        let f32v = |v: f64| f64::from(v as f32);
        let mut feats: Vec<(&str, Vec<Vec<f64>>)> = vec![(
            "observation.state",
            (0..2)
                .map(|d| ep.obs.iter().map(|o| f32v(o[d])).collect())
                .collect(),
        )];
        if environment_state {
            feats.push((
                "observation.environment_state",
                (0..5)
                    .map(|d| ep.obs.iter().map(|o| f32v(o[d])).collect())
                    .collect(),
            ));
        }
        feats.push((
            "action",
            (0..2)
                .map(|d| ep.actions.iter().map(|a| f32v(a[d])).collect())
                .collect(),
        ));
        let one = |v: Vec<f64>| vec![v];
        feats.push(("episode_index", one(vec![at.episode_index as f64; n])));
        feats.push(("frame_index", one((0..n).map(|k| k as f64).collect())));
        feats.push((
            "timestamp",
            one((0..n).map(|k| f64::from(timestamp(k))).collect()),
        ));
        feats.push((
            "next.reward",
            one(ep.rewards.iter().map(|&r| f32v(r)).collect()),
        ));
        feats.push((
            "next.done",
            one(ep.dones.iter().map(|&b| f64::from(u8::from(b))).collect()),
        ));
        feats.push((
            "next.success",
            one(ep
                .successes
                .iter()
                .map(|&b| f64::from(u8::from(b)))
                .collect()),
        ));
        feats.push((
            "index",
            one((0..n).map(|k| (at.first_index + k as i64) as f64).collect()),
        ));
        feats.push(("task_index", one(vec![at.task_index as f64; n])));
        if self.columns.is_empty() {
            self.columns = feats
                .iter()
                .map(|(k, c)| (k.to_string(), vec![Vec::new(); c.len()]))
                .collect();
        }
        for ((_, acc), (_, cols)) in self.columns.iter_mut().zip(feats) {
            for (a, c) in acc.iter_mut().zip(cols) {
                a.extend(c);
            }
        }
    }

    /// Adds another accumulator's data (same feature set).
    pub fn merge(&mut self, other: StatsAccumulator) {
        self.image.merge(&other.image);
        if self.columns.is_empty() {
            self.columns = other.columns;
            return;
        }
        for ((_, acc), (_, cols)) in self.columns.iter_mut().zip(other.columns) {
            for (a, c) in acc.iter_mut().zip(cols) {
                a.extend(c);
            }
        }
    }

    /// Per-feature statistics, image first.
    pub fn finish(&self) -> Vec<(String, FeatureStats)> {
        let mut out = vec![(IMAGE_KEY.to_string(), self.image.stats())];
        for (k, cols) in &self.columns {
            out.push((k.clone(), FeatureStats::of_columns(cols)));
        }
        out
    }

    /// The `stats.json` object.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        for (k, s) in self.finish() {
            m.insert(k, s.to_json());
        }
        Value::Object(m)
    }
}

/// Statistics of one episode (for `episodes_stats.jsonl` and the v3 episode table).
pub fn episode_stats(
    ep: &EpisodeRecord,
    at: Placement,
    environment_state: bool,
) -> Vec<(String, FeatureStats)> {
    let mut acc = StatsAccumulator::default();
    acc.add(ep, at, environment_state);
    acc.finish()
}

/// Builds a `list<double>` (vector stats) or `list<list<list<double>>>` (image stats)
/// column from per-episode values.
pub fn stats_column(values: &[&[f64]], image: bool) -> ArrayRef {
    if image {
        let mut b = ListBuilder::new(ListBuilder::new(ListBuilder::new(Float64Builder::new())));
        for v in values {
            for &x in v.iter() {
                b.values().values().values().append_value(x);
                b.values().values().append(true);
                b.values().append(true);
            }
            b.append(true);
        }
        Arc::new(b.finish())
    } else {
        let mut b = ListBuilder::new(Float64Builder::new());
        for v in values {
            for &x in v.iter() {
                b.values().append_value(x);
            }
            b.append(true);
        }
        Arc::new(b.finish())
    }
}
