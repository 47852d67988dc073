//! What a demonstration run is asked to do: a plain (clap-free) configuration.

use pushbench_harness::Embodiment;
use pushbench_sim::perturb::WorldChoice;
use std::path::PathBuf;
use std::sync::Arc;

use pushbench_control::controller::{ControlError, Controller, ObsKind};
use pushbench_sim::env::Task;

use crate::DemosError;

/// Builds a fresh controller for one episode of a task (it is `reset` with the task spec
/// before its first action). Called from worker threads, hence `Send + Sync`.
pub type ControllerFactory =
    Arc<dyn Fn(Task) -> Result<Box<dyn Controller>, ControlError> + Send + Sync>;

/// A factory for a controller of pushbench-control's registry (state observations), e.g.
/// `contact` or `mpc` once registered. Errors at once on an unknown name.
pub fn registry_factory(name: &str) -> Result<ControllerFactory, DemosError> {
    pushbench_control::registry::make(name, ObsKind::State)
        .map_err(|e| DemosError::Config(format!("controller {name:?}: {e}")))?;
    let name = name.to_string();
    Ok(Arc::new(move |_task| {
        pushbench_control::registry::make(&name, ObsKind::State)
    }))
}

/// Which benchmark task the demonstrations are of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TaskKind {
    /// gym_pusht's Push-T.
    PushT,
    /// Push-Alphabet, one letter per [`DemosConfig::letters`] entry.
    Alphabet,
}

impl TaskKind {
    /// Parses `push-t` (also `pusht`) or `alphabet`.
    pub fn parse(s: &str) -> Result<TaskKind, DemosError> {
        match s {
            "push-t" | "pusht" => Ok(TaskKind::PushT),
            "alphabet" => Ok(TaskKind::Alphabet),
            other => Err(DemosError::Config(format!(
                "unknown task {other:?} (expected push-t or alphabet)"
            ))),
        }
    }

    /// `push-t` or `alphabet`.
    pub fn name(&self) -> &'static str {
        match self {
            TaskKind::PushT => "push-t",
            TaskKind::Alphabet => "alphabet",
        }
    }
}

/// The dataset layout to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// LeRobotDataset v3.0 (what lerobot ≥ 0.4 reads): chunked parquet files, one mp4 per file.
    LeRobotV3,
    /// LeRobotDataset v2.1: one parquet and one mp4 per episode, JSON-lines metadata.
    LeRobotV21,
    /// diffusion_policy's zarr v2 replay buffer (`data/*`, `meta/episode_ends`).
    Zarr,
}

impl Format {
    /// Parses `lerobot` (= v3.0), `lerobot-v3`, `lerobot-v2.1` or `zarr`.
    pub fn parse(s: &str) -> Result<Format, DemosError> {
        match s {
            "lerobot" | "lerobot-v3" | "lerobot-v3.0" => Ok(Format::LeRobotV3),
            "lerobot-v2.1" | "lerobot-v21" => Ok(Format::LeRobotV21),
            "zarr" => Ok(Format::Zarr),
            other => Err(DemosError::Config(format!(
                "unknown format {other:?} (expected lerobot, lerobot-v2.1 or zarr)"
            ))),
        }
    }

    /// The canonical name (`lerobot`, `lerobot-v2.1`, `zarr`).
    pub fn name(&self) -> &'static str {
        match self {
            Format::LeRobotV3 => "lerobot",
            Format::LeRobotV21 => "lerobot-v2.1",
            Format::Zarr => "zarr",
        }
    }
}

/// Which episodes end up in the dataset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Keep {
    /// Only episodes that reached the task's success criterion (the default).
    #[default]
    Successful,
    /// Every episode, each with its success flag in the episode metadata.
    All,
}

/// H.264 settings of the LeRobot videos.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VideoSettings {
    /// Constant quantiser, 0 (best) to 51. The default 12 is visually lossless at 96×96.
    pub qp: u8,
    /// Frames between key frames (IDR) within an episode; every episode starts with one.
    pub gop: u32,
}

impl Default for VideoSettings {
    fn default() -> Self {
        VideoSettings { qp: 12, gop: 10 }
    }
}

/// Everything `run_demos` needs. Build it with [`DemosConfig::new`] and adjust the fields.
#[derive(Clone)]
pub struct DemosConfig {
    /// Push-T or Push-Alphabet.
    pub task: TaskKind,
    /// Letters for the alphabet task (ignored for Push-T); empty means A–Z.
    pub letters: Vec<char>,
    /// Name of the controller, recorded in the dataset's metadata.
    pub controller_name: String,
    /// Builds the expert controller for each episode.
    pub controller: ControllerFactory,
    /// Episodes to keep per task variant (per letter for the alphabet): seeds are tried in
    /// order and the first `episodes` kept ones are written. `None` keeps every kept seed.
    pub episodes: Option<usize>,
    /// Seed range, both ends included (`0..=199` is 200 seeds).
    pub seeds: (u64, u64),
    /// Output layout.
    pub format: Format,
    /// Output directory (must not exist unless `overwrite`); written into a temporary
    /// sibling and renamed at the end, so nothing half-written is ever left at `out`.
    pub out: PathBuf,
    /// Replace `out` if it exists.
    pub overwrite: bool,
    /// Worker threads (rayon); 0 means all cores. The output does not depend on it.
    pub jobs: usize,
    /// Successful episodes only, or all of them.
    pub keep: Keep,
    /// Also record the 5-value state (`observation.environment_state` in LeRobot). Off by
    /// default: every `observation.*` key becomes a policy input in LeRobot.
    pub environment_state: bool,
    /// Step limit per episode; `None` uses the task's benchmark limit (300 / 720).
    pub max_steps: Option<u32>,
    /// Who pushes: the planar disc (gym_pusht's world) or an arm in 3-D (frames from the
    /// arm world's calibrated camera, `observation.state` the stick tip on the table).
    pub embodiment: Embodiment,
    /// The world of each episode (`--world`/`--perturb`; gym_pusht's by default). The
    /// dataset records the world's truth (its frames and true state) and, per episode, the
    /// drawn perturbation; the actions are the controller's, as it sent them (a perturbed
    /// world's latency delays them on the way to the world).
    pub world: WorldChoice,
    /// Video encoding (LeRobot formats).
    pub video: VideoSettings,
    /// Dataset name recorded in the metadata (e.g. `local/pusht_contact`).
    pub repo_id: String,
}

impl std::fmt::Debug for DemosConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DemosConfig")
            .field("task", &self.task)
            .field("letters", &self.letters)
            .field("controller_name", &self.controller_name)
            .field("episodes", &self.episodes)
            .field("seeds", &self.seeds)
            .field("format", &self.format)
            .field("out", &self.out)
            .field("overwrite", &self.overwrite)
            .field("jobs", &self.jobs)
            .field("keep", &self.keep)
            .field("environment_state", &self.environment_state)
            .field("max_steps", &self.max_steps)
            .field("embodiment", &self.embodiment)
            .field("world", &self.world)
            .field("video", &self.video)
            .field("repo_id", &self.repo_id)
            .finish()
    }
}

impl DemosConfig {
    /// A configuration with the defaults: successful episodes only, seeds 0..=999, LeRobot
    /// v3.0, benchmark step limit, no environment state, all cores.
    pub fn new(
        task: TaskKind,
        controller_name: impl Into<String>,
        controller: ControllerFactory,
        out: impl Into<PathBuf>,
    ) -> DemosConfig {
        let controller_name = controller_name.into();
        let repo_id = format!("local/{}_{}", task.name().replace('-', ""), controller_name);
        DemosConfig {
            task,
            letters: Vec::new(),
            controller_name,
            controller,
            episodes: None,
            seeds: (0, 999),
            format: Format::LeRobotV3,
            out: out.into(),
            overwrite: false,
            jobs: 0,
            keep: Keep::Successful,
            environment_state: false,
            max_steps: None,
            embodiment: Embodiment::Planar,
            world: WorldChoice::nominal(),
            video: VideoSettings::default(),
            repo_id,
        }
    }

    /// The task variants in order: `[PushT]`, or one alphabet task per letter.
    pub fn tasks(&self) -> Result<Vec<Task>, DemosError> {
        match self.task {
            TaskKind::PushT => Ok(vec![Task::PushT]),
            TaskKind::Alphabet => {
                let letters: Vec<char> = if self.letters.is_empty() {
                    ('A'..='Z').collect()
                } else {
                    self.letters.clone()
                };
                let mut out = Vec::with_capacity(letters.len());
                for ch in letters {
                    let up = ch.to_ascii_uppercase();
                    if !up.is_ascii_uppercase() {
                        return Err(DemosError::Config(format!(
                            "letter {ch:?} is not one of A–Z"
                        )));
                    }
                    let task = Task::Alphabet(up);
                    if out.contains(&task) {
                        return Err(DemosError::Config(format!("letter {up} given twice")));
                    }
                    out.push(task);
                }
                Ok(out)
            }
        }
    }

    /// Checks the values that do not depend on the file system.
    pub fn validate(&self) -> Result<(), DemosError> {
        let (a, b) = self.seeds;
        if a > b {
            return Err(DemosError::Config(format!(
                "empty seed range {a}..{b} (both ends are included; the first must not exceed the second)"
            )));
        }
        if self.episodes == Some(0) {
            return Err(DemosError::Config("episodes must be at least 1".into()));
        }
        if self.max_steps == Some(0) {
            return Err(DemosError::Config("max_steps must be at least 1".into()));
        }
        if self.video.qp > 51 {
            return Err(DemosError::Config(format!(
                "video qp {} is out of range 0..=51",
                self.video.qp
            )));
        }
        if self.video.gop == 0 {
            return Err(DemosError::Config("video gop must be at least 1".into()));
        }
        if self.out.as_os_str().is_empty() {
            return Err(DemosError::Config("no output directory given".into()));
        }
        if !self.world.is_nominal() && self.embodiment != Embodiment::Planar {
            return Err(DemosError::Config(
                "perturbed worlds are planar only so far (embodiment planar)".into(),
            ));
        }
        self.tasks()?;
        Ok(())
    }
}

/// The task text of a task variant, as LeRobot's `task` string.
pub fn task_text(task: Task) -> String {
    match task {
        Task::PushT => "Push the T-shaped block onto the T-shaped target.".to_string(),
        Task::Alphabet(ch) => format!("Push the {ch}-shaped block onto the {ch}-shaped target."),
    }
}
