//! Recording finished episodes into datasets that grow across sessions.
//!
//! A dataset is a folder `ROOT/NAME` written by `pushbench-demos`' writers (LeRobot v3.0,
//! v2.1 or zarr, exactly as `pushbench demos` writes them) plus `pushbench_recording.jsonl`:
//! a header line, then one line per episode with its task, seed and every action (f64, exact).
//! The world is deterministic, so those actions replay into the very same frames; appending
//! replays every recorded episode through `pushbench_demos::record::record_episode`, checks
//! each ends exactly as recorded, writes the dataset into a hidden sibling and swaps it into
//! place (the folder is always a complete dataset). Encoded videos are kept in memory, so an
//! append re-encodes only the new episode.
//!
//! One recorder thread does all writing, so tabs recording into the same dataset never race;
//! a folder that exists without the sidecar (not made here) is never touched.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};

use pushbench_control::{Action, ControlError, Controller, Observation};
use pushbench_demos::lerobot::FPS;
use pushbench_demos::record::{EpisodeRecord, IMAGE_SIZE, record_episode};
use pushbench_demos::video::{EncodedVideo, encode_episode};
use pushbench_demos::{
    ControllerFactory, DatasetWriter, DemosError, Format, VideoSettings, swap_into_place,
    temp_dir_for,
};
use pushbench_harness::Embodiment;
use pushbench_sim::env::Task;
use pushbench_sim::spec::TaskSpec;
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::protocol::ServerMsg;

/// The sidecar that makes a dataset appendable.
pub const SIDECAR: &str = "pushbench_recording.jsonl";
/// Longest dataset name, characters.
pub const MAX_NAME_LEN: usize = 64;
/// Recorded episodes listed in a status message (the newest ones).
pub const STATUS_ENTRIES: usize = 100;
/// Encoded videos kept in memory across appends.
const VIDEO_CACHE_ENTRIES: usize = 4096;

/// Which finished episodes a session submits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// Only those that reached the success rule (the default, as `pushbench demos`).
    Successful,
    /// Every finished episode (its success flag is in the metadata).
    All,
}

impl Keep {
    /// Parses `successful` or `all`.
    pub fn parse(s: &str) -> Result<Keep, String> {
        match s {
            "successful" => Ok(Keep::Successful),
            "all" => Ok(Keep::All),
            other => Err(format!(
                "unknown keep {other:?} (expected successful or all)"
            )),
        }
    }

    /// `successful` or `all`.
    pub fn name(&self) -> &'static str {
        match self {
            Keep::Successful => "successful",
            Keep::All => "all",
        }
    }
}

/// The first line of the sidecar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SidecarHeader {
    /// Sidecar version (1).
    pub pushbench_recording: u32,
    /// Dataset format (`lerobot`, `lerobot-v2.1`, `zarr`).
    pub format: String,
    /// `push-t` or `alphabet`: one task kind per dataset.
    pub task: String,
    /// Whether `observation.environment_state` is written.
    pub environment_state: bool,
}

/// One recorded episode, enough to replay it exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordedEpisode {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letter of an alphabet task.
    pub letter: Option<char>,
    /// Reset seed.
    pub seed: u64,
    /// `human` or the controller's name.
    pub source: String,
    /// `nominal`.
    pub world: String,
    /// Who pushed (`planar` for recordings made before the arms came to the web app).
    #[serde(default)]
    pub embodiment: Embodiment,
    /// Every action, px, in order.
    pub actions: Vec<[f64; 2]>,
    /// Reached the success rule.
    pub success: bool,
    /// Outcome kind (`success`, `timeout`, `escaped`).
    pub outcome: String,
    /// Coverage after the last action.
    pub final_coverage: f64,
    /// Pushes counted by the simulator.
    pub pushes: u32,
}

impl RecordedEpisode {
    /// The task variant.
    pub fn task_variant(&self) -> Result<Task, String> {
        match (self.task.as_str(), self.letter) {
            ("push-t", None) => Ok(Task::PushT),
            ("alphabet", Some(c)) if c.is_ascii_uppercase() => Ok(Task::Alphabet(c)),
            (t, l) => Err(format!("bad task {t:?} / letter {l:?}")),
        }
    }
}

/// A recorded episode as the page lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Entry {
    /// Episode index in the dataset.
    pub index: usize,
    /// Task variant name (`push-t`, `alphabet`).
    pub task: String,
    /// Letter.
    pub letter: Option<char>,
    /// Seed.
    pub seed: u64,
    /// Frames (= actions).
    pub steps: usize,
    /// Success flag.
    pub success: bool,
    /// Final coverage.
    pub coverage: f64,
    /// Pushes.
    pub pushes: u32,
    /// `human` or a controller.
    pub source: String,
}

/// What the page shows about its recording.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct RecordStatus {
    /// Recording is on.
    pub on: bool,
    /// Dataset name.
    pub dataset: Option<String>,
    /// Its folder.
    pub path: Option<String>,
    /// Its format.
    pub format: Option<String>,
    /// `successful` or `all`.
    pub keep: String,
    /// Episodes in the dataset.
    pub episodes: usize,
    /// Frames in the dataset.
    pub frames: usize,
    /// The newest episodes (at most [`STATUS_ENTRIES`]).
    pub entries: Vec<Entry>,
    /// An episode is being written.
    pub pending: bool,
    /// What just happened (`recorded episode 3`, `not recorded: timeout`, an error).
    pub message: Option<String>,
}

/// Where a session records.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Dataset name.
    pub name: String,
    /// `ROOT/NAME`.
    pub dir: PathBuf,
    /// Format of a new dataset (an existing one keeps its own).
    pub format: Format,
    /// Which episodes the session submits.
    pub keep: Keep,
}

/// Checks a dataset name: 1–64 of `A–Z a–z 0–9 - _ .`, not starting with `.` (so never a
/// path, never `..`, never hidden).
pub fn validate_name(name: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.len() <= MAX_NAME_LEN
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(())
    } else {
        Err(format!(
            "dataset name {name:?}: use 1–{MAX_NAME_LEN} letters, digits, '-', '_' or '.', not starting with '.'"
        ))
    }
}

/// The sidecar of `dir`, if it is a recording made here; an error if the folder exists but
/// is something else (never written to).
pub fn read_sidecar(dir: &Path) -> Result<Option<(SidecarHeader, Vec<RecordedEpisode>)>, String> {
    match std::fs::symlink_metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: {e}", dir.display())),
        Ok(m) if !m.is_dir() => {
            return Err(format!(
                "{} exists and is not a folder (a symlink is not followed)",
                dir.display()
            ));
        }
        Ok(_) => {}
    }
    let path = dir.join(SIDECAR);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(format!(
                "{} exists but is not a pushbench serve recording (no {SIDECAR}); pick another name",
                dir.display()
            ));
        }
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: SidecarHeader = serde_json::from_str(lines.next().unwrap_or(""))
        .map_err(|e| format!("{}: header: {e}", path.display()))?;
    if header.pushbench_recording != 1 {
        return Err(format!(
            "{}: sidecar version {} (expected 1)",
            path.display(),
            header.pushbench_recording
        ));
    }
    let episodes = lines
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| format!("{}: line {}: {e}", path.display(), i + 2))
        })
        .collect::<Result<Vec<RecordedEpisode>, String>>()?;
    Ok(Some((header, episodes)))
}

fn write_sidecar(
    dir: &Path,
    header: &SidecarHeader,
    episodes: &[RecordedEpisode],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("writing {SIDECAR}: {e}");
    let mut text = serde_json::to_string(header).map_err(|e| err(&e))? + "\n";
    for ep in episodes {
        text += &(serde_json::to_string(ep).map_err(|e| err(&e))? + "\n");
    }
    let mut f = std::fs::File::create(dir.join(SIDECAR)).map_err(|e| err(&e))?;
    f.write_all(text.as_bytes()).map_err(|e| err(&e))?;
    f.sync_all().map_err(|e| err(&e))
}

/// Plays back recorded actions (the "controller" of a replayed episode).
struct Playback {
    actions: Arc<Vec<Action>>,
    next: usize,
}

impl Controller for Playback {
    fn reset(&mut self, _spec: &TaskSpec) -> Result<(), ControlError> {
        self.next = 0;
        Ok(())
    }

    fn act(&mut self, _obs: &Observation) -> Result<Action, ControlError> {
        let a = self
            .actions
            .get(self.next)
            .copied()
            .ok_or_else(|| ControlError::Invalid("the recorded actions ran out".into()))?;
        self.next += 1;
        Ok(a)
    }
}

/// Replays a recorded episode into the record the dataset writers take, and checks that
/// it ends exactly as it did live.
pub fn replay(ep: &RecordedEpisode) -> Result<EpisodeRecord, String> {
    let task = ep.task_variant()?;
    if ep.actions.is_empty() {
        return Err("an episode without actions".into());
    }
    let actions = Arc::new(ep.actions.clone());
    let factory: ControllerFactory = Arc::new(move |_task| {
        Ok(Box::new(Playback {
            actions: actions.clone(),
            next: 0,
        }) as Box<dyn Controller>)
    });
    // The live episode ended at its last action (success, escape, an arm's block tipped or
    // off the table, or the step limit).
    let rec = record_episode(
        task,
        ep.seed,
        Some(ep.actions.len() as u32),
        ep.embodiment,
        &pushbench_sim::perturb::WorldChoice::nominal(),
        &factory,
    )
    .map_err(|e| e.to_string())?;
    let same = rec.len() == ep.actions.len()
        && rec.success == ep.success
        && rec.final_coverage.to_bits() == ep.final_coverage.to_bits()
        && rec.pushes == ep.pushes;
    if same {
        Ok(rec)
    } else {
        Err(format!(
            "{} seed {}: replaying its {} actions gave {} frames, success {}, coverage {} \
             (recorded: success {}, coverage {}); this pushbench's world differs from the one \
             that recorded it",
            ep.task,
            ep.seed,
            ep.actions.len(),
            rec.len(),
            rec.success,
            rec.final_coverage,
            ep.success,
            ep.final_coverage
        ))
    }
}

type VideoKey = (String, Option<char>, u64, Vec<[u64; 2]>);

fn video_key(ep: &RecordedEpisode) -> VideoKey {
    (
        ep.task.clone(),
        ep.letter,
        ep.seed,
        ep.actions
            .iter()
            .map(|a| [a[0].to_bits(), a[1].to_bits()])
            .collect(),
    )
}

/// Where the writing happens: dataset rebuilds and the video cache.
struct Writer {
    videos: HashMap<VideoKey, EncodedVideo>,
    video: VideoSettings,
}

impl Writer {
    fn video_for(
        &mut self,
        ep: &RecordedEpisode,
        rec: &EpisodeRecord,
    ) -> Result<EncodedVideo, DemosError> {
        let key = video_key(ep);
        if let Some(v) = self.videos.get(&key) {
            return Ok(v.clone());
        }
        let v = encode_episode(&rec.frames, IMAGE_SIZE, IMAGE_SIZE, FPS, &self.video)?;
        if self.videos.len() >= VIDEO_CACHE_ENTRIES {
            self.videos.clear();
        }
        self.videos.insert(key, v.clone());
        Ok(v)
    }

    /// Appends `new` to the dataset at `target.dir` (creating it), returning its episodes.
    fn append(
        &mut self,
        target: &Target,
        new: &[RecordedEpisode],
    ) -> Result<(SidecarHeader, Vec<RecordedEpisode>), String> {
        let (header, mut episodes) = match read_sidecar(&target.dir)? {
            Some(existing) => existing,
            None => (
                SidecarHeader {
                    pushbench_recording: 1,
                    format: target.format.name().to_string(),
                    task: new.first().map(|e| e.task.clone()).unwrap_or_default(),
                    environment_state: false,
                },
                Vec::new(),
            ),
        };
        let format = Format::parse(&header.format).map_err(|e| e.to_string())?;
        let held = episodes.first().or(new.first()).map(|e| e.embodiment);
        for ep in new {
            if ep.task != header.task {
                return Err(format!(
                    "dataset {} holds {} episodes; record {} into another dataset",
                    target.name, header.task, ep.task
                ));
            }
            if let Some(held) = held.filter(|&h| h != ep.embodiment) {
                return Err(format!(
                    "dataset {} holds {held} episodes; record {} ones into another dataset",
                    target.name, ep.embodiment
                ));
            }
        }
        episodes.extend(new.iter().cloned());
        self.rebuild(&target.dir, &target.name, &header, format, &episodes)?;
        Ok((header, episodes))
    }

    fn rebuild(
        &mut self,
        dir: &Path,
        name: &str,
        header: &SidecarHeader,
        format: Format,
        episodes: &[RecordedEpisode],
    ) -> Result<(), String> {
        if let Some(parent) = dir.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
        }
        let tmp = temp_dir_for(dir).map_err(|e| e.to_string())?;
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).map_err(|e| e.to_string())?;
        }
        std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        let result = self.write_into(&tmp, name, header, format, episodes);
        match result.and_then(|()| swap_into_place(&tmp, dir).map_err(|e| e.to_string())) {
            Ok(()) => Ok(()),
            Err(e) => {
                let _ = std::fs::remove_dir_all(&tmp);
                Err(e)
            }
        }
    }

    fn write_into(
        &mut self,
        root: &Path,
        name: &str,
        header: &SidecarHeader,
        format: Format,
        episodes: &[RecordedEpisode],
    ) -> Result<(), String> {
        let mut writer = DatasetWriter::create(root, format, header.environment_state)
            .map_err(|e| e.to_string())?;
        for (i, ep) in episodes.iter().enumerate() {
            let rec = replay(ep).map_err(|e| format!("episode {i}: {e}"))?;
            let video = if DatasetWriter::needs_video(format) {
                Some(self.video_for(ep, &rec).map_err(|e| e.to_string())?)
            } else {
                None
            };
            writer
                .add(&rec, video.as_ref())
                .map_err(|e| e.to_string())?;
        }
        let mut letters: Vec<String> = episodes
            .iter()
            .filter_map(|e| e.letter.map(String::from))
            .collect();
        letters.sort();
        letters.dedup();
        let mut sources: Vec<&str> = episodes.iter().map(|e| e.source.as_str()).collect();
        sources.sort();
        sources.dedup();
        let all_successful = episodes.iter().all(|e| e.success);
        let max_steps = episodes
            .first()
            .and_then(|e| e.task_variant().ok())
            .map(|t| t.default_max_steps());
        let head = json!({"pushbench": {
            "generator": format!("pushbench-serve {}", env!("CARGO_PKG_VERSION")),
            "repo_id": format!("local/{name}"),
            "task": header.task,
            "embodiment": episodes.first().map(|e| e.embodiment.name()),
            "letters": letters,
            "controller": sources.join(","),
            "sources": sources,
            "seeds": episodes.iter().map(|e| e.seed).collect::<Vec<_>>(),
            "episodes_per_variant": null,
            "keep": if all_successful { "successful" } else { "all" },
            "max_steps": max_steps,
            "environment_state": header.environment_state,
            "format": format.name(),
            "video": {"codec": "h264", "encoder": "openh264", "qp": self.video.qp, "gop": self.video.gop, "pix_fmt": "yuv420p"},
            "recording": SIDECAR,
        }});
        writer.finish(head).map_err(|e| e.to_string())?;
        write_sidecar(root, header, episodes)
    }
}

/// A reply channel to a session (never waited on: a tab that stopped reading must not
/// hold up everyone's recordings).
pub type Reply = tokio::sync::mpsc::Sender<ServerMsg>;

enum Job {
    Append {
        target: Target,
        episode: Box<RecordedEpisode>,
        reply: Reply,
    },
    Status {
        target: Target,
        message: Option<String>,
        reply: Reply,
    },
}

/// The recorder: a handle to its thread.
#[derive(Clone)]
pub struct Recorder {
    tx: Sender<Job>,
    root: PathBuf,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("root", &self.root)
            .finish()
    }
}

impl Recorder {
    /// Starts the recorder thread for datasets under `root`.
    pub fn start(root: PathBuf) -> Recorder {
        let (tx, rx) = channel();
        std::thread::Builder::new()
            .name("pb-recorder".into())
            .spawn(move || {
                run(
                    rx,
                    Writer {
                        videos: HashMap::new(),
                        video: VideoSettings::default(),
                    },
                )
            })
            .expect("spawning the recorder thread");
        Recorder { tx, root }
    }

    /// The folder datasets are made under.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// A target for dataset `name` (checked) in `format`, keeping `keep`; refuses a name
    /// that is not a valid dataset name or a folder that is not a recording, and a format
    /// other than an existing dataset's.
    pub fn target(&self, name: &str, format: &str, keep: Keep) -> Result<Target, String> {
        validate_name(name)?;
        let format = Format::parse(format).map_err(|e| e.to_string())?;
        let dir = self.root.join(name);
        if let Some((header, _)) = read_sidecar(&dir)?
            && header.format != format.name()
        {
            return Err(format!(
                "dataset {name} is {}; choose that format or another name",
                header.format
            ));
        }
        Ok(Target {
            name: name.to_string(),
            dir,
            format,
            keep,
        })
    }

    /// Queues an episode for `target`; the reply is a `record` status (or an `error`).
    pub fn append(&self, target: Target, episode: RecordedEpisode, reply: Reply) {
        let _ = self.tx.send(Job::Append {
            target,
            episode: Box::new(episode),
            reply,
        });
    }

    /// Asks for `target`'s status (with `message` attached).
    pub fn status(&self, target: Target, message: Option<String>, reply: Reply) {
        let _ = self.tx.send(Job::Status {
            target,
            message,
            reply,
        });
    }
}

/// The status of a dataset with `episodes`.
pub fn status_of(
    target: &Target,
    format: &str,
    episodes: &[RecordedEpisode],
    message: Option<String>,
) -> RecordStatus {
    let first = episodes.len().saturating_sub(STATUS_ENTRIES);
    RecordStatus {
        on: true,
        dataset: Some(target.name.clone()),
        path: Some(target.dir.display().to_string()),
        format: Some(format.to_string()),
        keep: target.keep.name().to_string(),
        episodes: episodes.len(),
        frames: episodes.iter().map(|e| e.actions.len()).sum(),
        entries: episodes[first..]
            .iter()
            .enumerate()
            .map(|(i, e)| Entry {
                index: first + i,
                task: e.task.clone(),
                letter: e.letter,
                seed: e.seed,
                steps: e.actions.len(),
                success: e.success,
                coverage: e.final_coverage,
                pushes: e.pushes,
                source: e.source.clone(),
            })
            .collect(),
        pending: false,
        message,
    }
}

fn run(rx: Receiver<Job>, mut writer: Writer) {
    while let Ok(first) = rx.recv() {
        // Appends queued meanwhile for the same dataset share one rebuild.
        let mut jobs = vec![first];
        jobs.extend(rx.try_iter());
        let mut i = 0;
        while i < jobs.len() {
            match &jobs[i] {
                Job::Status {
                    target,
                    message,
                    reply,
                } => {
                    let msg = match read_sidecar(&target.dir) {
                        Ok(Some((h, eps))) => {
                            ServerMsg::Record(status_of(target, &h.format, &eps, message.clone()))
                        }
                        Ok(None) => ServerMsg::Record(status_of(
                            target,
                            target.format.name(),
                            &[],
                            message.clone(),
                        )),
                        Err(e) => ServerMsg::error(e),
                    };
                    let _ = reply.try_send(msg);
                    i += 1;
                }
                Job::Append { target, .. } => {
                    let dir = target.dir.clone();
                    let mut batch = Vec::new();
                    let mut replies = Vec::new();
                    let mut rest = Vec::new();
                    for job in jobs.drain(i..) {
                        match job {
                            Job::Append {
                                target,
                                episode,
                                reply,
                            } if target.dir == dir => {
                                batch.push(*episode);
                                replies.push((target, reply));
                            }
                            other => rest.push(other),
                        }
                    }
                    jobs.extend(rest);
                    let result = writer.append(&replies[0].0, &batch);
                    let total = result.as_ref().map(|(_, e)| e.len()).unwrap_or(0);
                    for (k, (target, reply)) in replies.iter().enumerate() {
                        let msg = match &result {
                            Ok((h, eps)) => ServerMsg::Record(status_of(
                                target,
                                &h.format,
                                eps,
                                Some(format!(
                                    "recorded episode {} of {}",
                                    total - batch.len() + k,
                                    target.name
                                )),
                            )),
                            Err(e) => ServerMsg::error(format!("recording failed: {e}")),
                        };
                        let _ = reply.try_send(msg);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dataset_names_are_never_paths() {
        for ok in ["demos", "pusht_human-2", "a.b"] {
            validate_name(ok).unwrap();
        }
        for bad in [
            "",
            ".",
            "..",
            ".hidden",
            "a/b",
            "../x",
            "a\\b",
            "a b",
            "é",
            &"x".repeat(65),
        ] {
            assert!(validate_name(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn a_folder_that_is_not_a_recording_is_refused() {
        let base = std::env::temp_dir().join(format!("pbserve-rec-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        std::fs::create_dir_all(base.join("other")).unwrap();
        let rec = Recorder::start(base.clone());
        let e = rec.target("other", "lerobot", Keep::All).unwrap_err();
        assert!(e.contains("not a pushbench serve recording"), "{e}");
        assert!(rec.target("fresh", "lerobot", Keep::All).is_ok());
        assert!(rec.target("fresh", "parquet", Keep::All).is_err());
        let _ = std::fs::remove_dir_all(&base);
    }
}
