//! Writing finished episodes into a dataset folder, whatever produced them: the expert runs
//! of [`crate::run_demos`] and the episodes people play in `pushbench serve` go through the
//! same [`DatasetWriter`] (format writer + manifest) and the same atomic folder swap.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::config::Format;
use crate::manifest::Manifest;
use crate::record::EpisodeRecord;
use crate::video::EncodedVideo;
use crate::{DemosError, lerobot_v3, lerobot_v21, zarr};

enum Sink {
    V3(Box<lerobot_v3::LeRobotV3Writer>),
    V21(Box<lerobot_v21::LeRobotV21Writer>),
    Zarr(Box<zarr::ZarrWriter>),
}

/// One dataset being written, episode by episode, into an (existing, empty) folder: the
/// format's files plus `pushbench_manifest.json` / `pushbench_reference/`.
pub struct DatasetWriter {
    sink: Sink,
    manifest: Manifest,
    root: PathBuf,
    episodes: usize,
}

impl DatasetWriter {
    /// Starts a dataset of `format` in `root`; `environment_state` adds the 5-value state
    /// as `observation.environment_state` (LeRobot formats).
    pub fn create(
        root: &Path,
        format: Format,
        environment_state: bool,
    ) -> Result<DatasetWriter, DemosError> {
        let sink = match format {
            Format::LeRobotV3 => Sink::V3(Box::new(lerobot_v3::LeRobotV3Writer::create(
                root,
                environment_state,
            )?)),
            Format::LeRobotV21 => Sink::V21(Box::new(lerobot_v21::LeRobotV21Writer::create(
                root,
                environment_state,
            )?)),
            Format::Zarr => Sink::Zarr(Box::new(zarr::ZarrWriter::create(root)?)),
        };
        Ok(DatasetWriter {
            sink,
            manifest: Manifest::default(),
            root: root.to_path_buf(),
            episodes: 0,
        })
    }

    /// Whether this format stores H.264 video (so [`DatasetWriter::add`] needs one).
    pub fn needs_video(format: Format) -> bool {
        matches!(format, Format::LeRobotV3 | Format::LeRobotV21)
    }

    /// Appends an episode (with its encoded video for the LeRobot formats).
    pub fn add(
        &mut self,
        ep: &EpisodeRecord,
        video: Option<&EncodedVideo>,
    ) -> Result<(), DemosError> {
        let need = || DemosError::Internal("no video for a LeRobot episode".into());
        match &mut self.sink {
            Sink::V3(w) => w.add(ep, video.ok_or_else(need)?)?,
            Sink::V21(w) => w.add(ep, video.ok_or_else(need)?)?,
            Sink::Zarr(w) => w.add(ep)?,
        }
        self.manifest.add(ep, self.episodes as i64);
        self.episodes += 1;
        Ok(())
    }

    /// Episodes added so far.
    pub fn episodes(&self) -> usize {
        self.episodes
    }

    /// Writes the manifest and the format's metadata; `header` is `{"pushbench": {...}}`,
    /// merged into LeRobot's `info.json` (zarr: `.zattrs`) and heading the manifest.
    pub fn finish(self, header: Value) -> Result<(), DemosError> {
        self.manifest.write(&self.root, header.clone())?;
        match self.sink {
            Sink::V3(w) => w.finish(header),
            Sink::V21(w) => w.finish(header),
            Sink::Zarr(w) => {
                let root = w.finish()?;
                let attrs = json!({"pushbench": header["pushbench"].clone()});
                std::fs::write(root.join(".zattrs"), serde_json::to_string_pretty(&attrs)?)?;
                Ok(())
            }
        }
    }
}

/// The hidden sibling a dataset for `out` is written into first: `.NAME.partial-PID`.
pub fn temp_dir_for(out: &Path) -> Result<PathBuf, DemosError> {
    sibling(out, "partial")
}

fn sibling(out: &Path, what: &str) -> Result<PathBuf, DemosError> {
    let name = out
        .file_name()
        .ok_or_else(|| DemosError::Config(format!("{} has no final component", out.display())))?
        .to_string_lossy()
        .into_owned();
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok(parent.join(format!(".{name}.{what}-{}", std::process::id())))
}

/// Puts the finished folder `tmp` at `out`, replacing what was there: the old folder is
/// first renamed aside and removed only once `tmp` is in place, so `out` is at every moment
/// either the old dataset or the new one (or, after a crash between the two renames, the
/// old one is still complete beside it as `.NAME.old-PID`).
pub fn swap_into_place(tmp: &Path, out: &Path) -> Result<(), DemosError> {
    if out.exists() {
        let old = sibling(out, "old")?;
        if old.exists() {
            std::fs::remove_dir_all(&old)?;
        }
        std::fs::rename(out, &old)?;
        std::fs::rename(tmp, out)?;
        std::fs::remove_dir_all(&old)?;
    } else {
        std::fs::rename(tmp, out)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swap_replaces_an_existing_folder_and_leaves_no_sibling() {
        let base = std::env::temp_dir().join(format!("pbdemos-swap-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let out = base.join("ds");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("a"), "old").unwrap();
        let tmp = temp_dir_for(&out).unwrap();
        std::fs::create_dir_all(&tmp).unwrap();
        std::fs::write(tmp.join("a"), "new").unwrap();
        swap_into_place(&tmp, &out).unwrap();
        assert_eq!(std::fs::read_to_string(out.join("a")).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(&base)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("ds")]);
        let _ = std::fs::remove_dir_all(&base);
    }
}
