//! `pushbench_manifest.json` and `pushbench_reference/`: what pushbench recorded, beside the
//! dataset, so a reader (tools/validate_dataset.py) can check it got the same thing back.
//!
//! The manifest lists the episodes (index, task, seed, length, success, coverage, pushes,
//! first global frame index). The reference folder holds `.npy` files: every frame's action
//! (`actions.npy`, float32 (N, 2)) and gym_pusht observation (`obs.npy`, float32 (N, 5)),
//! every frame's per-channel mean (`frame_mean.npy`, float32 (N, 3), 0–255), and a sample of
//! raw frames (`frames.npy`, uint8 (M, 96, 96, 3), global indices in `frame_index.npy`):
//! the first, middle and last frame of the first episodes, at most [`MAX_SAMPLED_FRAMES`].

use std::io::Write;
use std::path::Path;

use serde_json::{Value, json};

use crate::DemosError;
use crate::config::task_text;
use crate::record::{EpisodeRecord, FRAME_BYTES, IMAGE_SIZE};

/// Cap on the raw frames kept in `frames.npy`.
pub const MAX_SAMPLED_FRAMES: usize = 240;

/// Collects the manifest while episodes are written.
#[derive(Debug, Default)]
pub struct Manifest {
    episodes: Vec<Value>,
    actions: Vec<f32>,
    obs: Vec<f32>,
    means: Vec<f32>,
    frames: Vec<u8>,
    frame_index: Vec<i64>,
    total: i64,
}

impl Manifest {
    /// Records an episode written as `episode_index`.
    pub fn add(&mut self, ep: &EpisodeRecord, episode_index: i64) {
        let first = self.total;
        let mut entry = json!({
            "episode_index": episode_index,
            "task": ep.task.kind_name(),
            "letter": ep.task.letter().map(|c| c.to_string()),
            "task_text": task_text(ep.task),
            "seed": ep.seed,
            "length": ep.len(),
            "success": ep.success,
            "final_coverage": ep.final_coverage,
            "pushes": ep.pushes,
            "dataset_from_index": first,
            "dataset_to_index": first + ep.len() as i64,
        });
        if let Some(p) = &ep.perturbation {
            entry["perturbation"] = json!(p);
        }
        self.episodes.push(entry);
        for a in &ep.actions {
            self.actions.extend(a.map(|v| v as f32));
        }
        for o in &ep.obs {
            self.obs.extend(o.map(|v| v as f32));
        }
        for m in &ep.frame_means {
            self.means.extend_from_slice(m);
        }
        let mut picks = vec![0, ep.len() / 2, ep.len().saturating_sub(1)];
        picks.dedup();
        for k in picks {
            if self.frame_index.len() < MAX_SAMPLED_FRAMES && k < ep.len() {
                self.frames.extend_from_slice(ep.frame(k));
                self.frame_index.push(first + k as i64);
            }
        }
        self.total += ep.len() as i64;
    }

    /// Writes `pushbench_manifest.json` and `pushbench_reference/` into `root`.
    pub fn write(&self, root: &Path, header: Value) -> Result<(), DemosError> {
        let mut doc = header;
        if let Value::Object(m) = &mut doc {
            m.insert("total_frames".into(), json!(self.total));
            m.insert("total_episodes".into(), json!(self.episodes.len()));
            m.insert("episodes".into(), Value::Array(self.episodes.clone()));
            m.insert(
                "reference".into(),
                json!({"dir": "pushbench_reference", "actions": "actions.npy", "obs": "obs.npy",
                       "frame_mean": "frame_mean.npy", "frames": "frames.npy",
                       "frame_index": "frame_index.npy"}),
            );
        }
        std::fs::write(
            root.join("pushbench_manifest.json"),
            serde_json::to_string_pretty(&doc)?,
        )?;
        let dir = root.join("pushbench_reference");
        std::fs::create_dir_all(&dir)?;
        let n = self.total as usize;
        write_npy(
            &dir.join("actions.npy"),
            "<f4",
            &[n, 2],
            &f32_bytes(&self.actions),
        )?;
        write_npy(&dir.join("obs.npy"), "<f4", &[n, 5], &f32_bytes(&self.obs))?;
        write_npy(
            &dir.join("frame_mean.npy"),
            "<f4",
            &[n, 3],
            &f32_bytes(&self.means),
        )?;
        let m = self.frame_index.len();
        debug_assert_eq!(self.frames.len(), m * FRAME_BYTES);
        write_npy(
            &dir.join("frames.npy"),
            "|u1",
            &[m, IMAGE_SIZE, IMAGE_SIZE, 3],
            &self.frames,
        )?;
        let idx: Vec<u8> = self
            .frame_index
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        write_npy(&dir.join("frame_index.npy"), "<i8", &[m], &idx)?;
        Ok(())
    }
}

fn f32_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// Writes a `.npy` (format 1.0) file.
pub fn write_npy(path: &Path, descr: &str, shape: &[usize], data: &[u8]) -> Result<(), DemosError> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_txt = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header =
        format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_txt}, }}");
    let total = 10 + header.len() + 1;
    let pad = (64 - total % 64) % 64;
    header.push_str(&" ".repeat(pad));
    header.push('\n');
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(b"\x93NUMPY\x01\x00")?;
    f.write_all(&(header.len() as u16).to_le_bytes())?;
    f.write_all(header.as_bytes())?;
    f.write_all(data)?;
    f.flush()?;
    Ok(())
}
