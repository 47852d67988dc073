//! Evaluation: runs a benchmark through the harness's episode runner and reports the
//! paper's metrics (`pushbench eval`, and the curriculum's practice and exam runs, all go
//! through [`evaluate`]).
//!
//! Module map: [`selection`] (seeds, letters), [`pool`] (the parallel pool of episodes, with
//! videos), [`metrics`] (the metric definitions), [`summary`] (the summary object),
//! [`table`] (the text report), [`files`] (the files of `--out`). One episode is
//! `pushbench_harness::run_episode`.

pub mod files;
pub mod lerobot;
pub mod metrics;
pub mod pool;
pub mod selection;
pub mod summary;
pub mod table;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use pushbench_control::registry;
use pushbench_harness::{Embodiment, EpisodeOptions, World};
use pushbench_sim::env::{EnvConfig, Task};

use self::pool::{RunPlan, VideoMode, VideoPlan};
use self::selection::SeedRange;
use self::summary::{RunConfig, Summary};
use crate::args::{EmbodimentArg, ObsArg, VisibilityArg, WorldArgs};
use crate::figures;
use crate::output::gif::DEFAULT_VIDEO_SIZE_PX;

/// Most episodes one run accepts (each result is kept in memory until the end).
pub const MAX_EPISODES: u64 = 1_000_000;

/// Options shared by `eval`, `practice` and `exam`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Controller: a built-in name, ext:"CMD ARGS" (a program speaking the JSON-lines
    /// policy protocol) or lerobot:PATH (a LeRobot pretrained policy folder or hub id, run in
    /// $PUSHBENCH_PYTHON) [default: the best registered state controller].
    #[arg(long)]
    pub controller: Option<String>,
    /// What the controller observes.
    #[arg(long, value_enum, default_value = "state")]
    pub obs: ObsArg,
    /// How much of the world the task specification reveals.
    #[arg(long, value_enum, default_value = "full")]
    pub visibility: VisibilityArg,
    /// Camera frame side for --obs vision, px (96 is gym_pusht's pixel observation).
    #[arg(long, default_value_t = 96, value_parser = clap::value_parser!(u32).range(8..=2048))]
    pub camera_size: u32,
    /// Draw each episode's goal from its seed instead of gym_pusht's fixed (256, 256, π/4).
    #[arg(long)]
    pub random_goal: bool,
    /// Step limit per episode [default: the task's, 300 for Push-T and 720 for the alphabet].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub max_steps: Option<u32>,
    /// Worker threads [default: available cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// Write summary.json, episodes.csv, final_states.json and figures into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record GIF videos into OUT/videos/ (needs --out).
    #[arg(long, value_enum, default_value = "none")]
    pub video: VideoMode,
    /// Video frame side, px.
    #[arg(long, default_value_t = DEFAULT_VIDEO_SIZE_PX as u32, value_parser = clap::value_parser!(u32).range(16..=2048))]
    pub video_size: u32,
    /// Per-reply timeout of an external controller, ms.
    #[arg(long, default_value_t = pushbench_control::external::DEFAULT_TIMEOUT_MS, value_parser = clap::value_parser!(u64).range(1..))]
    pub ext_timeout_ms: u64,
    /// Print only the summary JSON object.
    #[arg(long)]
    pub json: bool,
    /// Who pushes: the planar disc (gym_pusht's world), or a Franka Panda or UR5e with a
    /// stick on a table in 3-D (MuJoCo; docs/arms.md).
    #[arg(long, value_enum, default_value = "planar")]
    pub embodiment: EmbodimentArg,
    /// `--world` and `--perturb`.
    #[command(flatten)]
    pub world: WorldArgs,
    /// lerobot:PATH only: environments per inference batch (lerobot-eval's
    /// --eval.batch_size) [default: min(50, seeds)].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub batch_size: Option<u32>,
    /// lerobot:PATH only: torch device (lerobot-eval's --policy.device) [default: the
    /// policy config's].
    #[arg(long)]
    pub device: Option<String>,
}

/// What [`evaluate`] runs: the task side of a run.
#[derive(Debug, Clone)]
pub struct Selection {
    /// None for Push-T, else the alphabet letters.
    pub letters: Option<Vec<char>>,
    /// The seeds (per letter).
    pub seeds: SeedRange,
}

impl Selection {
    /// `push-t` or `alphabet`.
    pub fn task_name(&self) -> &'static str {
        if self.letters.is_some() {
            "alphabet"
        } else {
            "push-t"
        }
    }

    /// The letters as text (none for Push-T).
    pub fn letter_names(&self) -> Vec<String> {
        self.letters
            .iter()
            .flatten()
            .map(|c| c.to_string())
            .collect()
    }
}

/// A finished evaluation.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The summary.
    pub summary: Summary,
    /// Files written under `--out`.
    pub written: Vec<PathBuf>,
    /// Non-fatal problems.
    pub warnings: Vec<String>,
}

/// The first task of a selection (what the default controller is chosen for).
fn first_task(sel: &Selection) -> Task {
    sel.letters
        .as_ref()
        .and_then(|l| l.first())
        .map_or(Task::PushT, |&c| Task::Alphabet(c))
}

/// Runs a selection with the shared options, writing `--out` files if asked.
pub fn evaluate(sel: &Selection, args: &RunArgs) -> anyhow::Result<Evaluation> {
    let controller = args
        .controller
        .clone()
        .unwrap_or_else(|| registry::best_state_controller(first_task(sel)).to_string());
    let lerobot_policy = controller.strip_prefix(lerobot::PREFIX).map(str::to_string);
    if lerobot_policy.is_none() {
        registry::validate_name(&controller).context("--controller")?;
        if args.batch_size.is_some() || args.device.is_some() {
            bail!("--batch-size and --device apply to --controller lerobot:PATH only");
        }
    }
    let per_letter = (sel.seeds.last - sel.seeds.first).saturating_add(1);
    let letters = sel.letters.as_ref().map_or(1, |l| l.len() as u64);
    if per_letter.saturating_mul(letters) > MAX_EPISODES {
        bail!(
            "--seeds {} on {letters} task(s) is more than {MAX_EPISODES} episodes; split the run",
            sel.seeds
        );
    }
    let keys = selection::episodes(sel.letters.as_deref(), sel.seeds);
    if keys.is_empty() {
        bail!("nothing to run: no letters selected");
    }
    let tasks: Vec<Task> = match &sel.letters {
        None => vec![Task::PushT],
        Some(ls) => ls.iter().map(|&c| Task::Alphabet(c)).collect(),
    };
    for &task in &tasks {
        World::new(args.embodiment.embodiment(), EnvConfig::benchmark(task))
            .with_context(|| format!("building the {} world", task_name(task)))?;
    }
    let world = args.world.choice(args.embodiment.embodiment())?;
    if args.video != VideoMode::None && args.out.is_none() {
        bail!(
            "--video {} needs --out DIR (videos go to DIR/videos/)",
            args.video
                .to_possible_value()
                .map_or_else(String::new, |v| v.get_name().to_string())
        );
    }
    let video = match &args.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            if args.video != VideoMode::None {
                let vdir = dir.join("videos");
                std::fs::create_dir_all(&vdir)
                    .with_context(|| format!("creating {}", vdir.display()))?;
                Some(VideoPlan {
                    mode: args.video,
                    dir: vdir,
                    size_px: args.video_size as usize,
                })
            } else {
                None
            }
        }
        None => None,
    };
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let opts = EpisodeOptions {
        obs: args.obs.kind(),
        visibility: args.visibility.visibility(),
        camera_size_px: args.camera_size as usize,
        random_goal: args.random_goal,
        max_steps: args.max_steps,
        embodiment: args.embodiment.embodiment(),
    };
    let plan = RunPlan {
        keys,
        opts,
        controller: controller.clone(),
        ext_timeout: Duration::from_millis(args.ext_timeout_ms),
        jobs,
        video,
        progress: !args.json && std::io::stdout().is_terminal(),
        world: world.clone(),
    };
    let (outcome, lerobot_run) = match &lerobot_policy {
        Some(policy) => {
            let options = lerobot::LerobotOptions {
                batch_size: args.batch_size,
                device: args.device.clone(),
            };
            let lr = lerobot::run(policy, sel, &plan, &options)?;
            (lr.outcome, Some((lr.obs, lr.eval_info)))
        }
        None => (pool::run(&plan)?, None),
    };
    let task_kind = sel.task_name();
    let config = RunConfig {
        task: task_kind.to_string(),
        letters: sel.letter_names(),
        seeds: sel.seeds.to_string(),
        controller,
        obs: lerobot_run
            .as_ref()
            .map_or_else(|| opts.obs.name().to_string(), |(obs, _)| obs.clone()),
        visibility: opts.visibility.name().to_string(),
        camera_size_px: opts.camera_size_px,
        random_goal: opts.random_goal,
        max_steps: args
            .max_steps
            .unwrap_or(first_task(sel).default_max_steps()),
        jobs,
        world: world.kind,
        perturb: world.overrides.to_string(),
    };
    let mut summary = Summary::build(config, &outcome.results, outcome.wall_s);
    summary.embodiment = opts.embodiment.name().to_string();
    let mut written = Vec::new();
    let mut warnings = outcome.warnings;
    if let Some(dir) = &args.out {
        let rows = files::rows(task_kind, &outcome.results);
        let states = files::final_states(task_kind, opts.random_goal, &outcome.results);
        files::write_all(dir, &summary, &rows, &states)?;
        written.extend(["summary.json", "episodes.csv", "final_states.json"].map(|f| dir.join(f)));
        if let Some((_, info)) = &lerobot_run {
            let path = dir.join("eval_info.json");
            crate::output::atomic::write(&path, &serde_json::to_vec_pretty(info)?)?;
            written.push(path);
        }
        let tiles = tiles_of(&rows, &states);
        written.extend(write_figures(dir, &summary, &tiles, &mut warnings)?);
        if let Some(v) = &plan.video {
            written.push(v.dir.clone());
        }
    }
    Ok(Evaluation {
        summary,
        written,
        warnings,
    })
}

fn task_name(task: Task) -> String {
    match task.letter() {
        Some(l) => format!("letter {l}"),
        None => "Push-T".into(),
    }
}

/// Joins episode rows with their final states into figure tiles.
pub fn tiles_of(
    rows: &[files::EpisodeRow],
    states: &files::FinalStates,
) -> Vec<figures::tiles::Tile> {
    let by_key: std::collections::HashMap<(Option<char>, u64), &files::FinalState> = states
        .episodes
        .iter()
        .map(|s| ((s.letter, s.seed), s))
        .collect();
    rows.iter()
        .filter_map(|r| {
            let s = by_key.get(&(r.letter, r.seed))?;
            Some(figures::tiles::Tile {
                letter: r.letter,
                seed: r.seed,
                success: r.success,
                coverage: r.final_coverage,
                state: s.state,
            })
        })
        .collect()
}

/// Draws `tiles.png` and `letters.png` into `dir`; returns the paths written.
pub fn write_figures(
    dir: &Path,
    summary: &Summary,
    tiles: &[figures::tiles::Tile],
    warnings: &mut Vec<String>,
) -> anyhow::Result<Vec<PathBuf>> {
    let c = &summary.config;
    let mut written = Vec::new();
    let what = if c.task == "alphabet" {
        "Push-Alphabet"
    } else {
        "Push-T"
    };
    if tiles.is_empty() {
        warnings.push("no final states: tiles.png not drawn".into());
    } else {
        let chosen = figures::tiles::select(tiles);
        let rule = if c.task == "alphabet" {
            "worst episode per letter"
        } else {
            "failures first"
        };
        let arm = match summary.embodiment() {
            Embodiment::Planar => String::new(),
            Embodiment::Franka => " (Franka Panda)".to_string(),
            Embodiment::Ur5e => " (UR5e)".to_string(),
        };
        let title = format!("{what}{arm}, {}: final states", c.controller);
        let subtitle = format!(
            "{} of {} episodes ({rule}); goal green, block grey, pusher blue; red frame = failure",
            chosen.len(),
            tiles.len()
        );
        let path = dir.join("tiles.png");
        figures::tiles::draw(
            &path,
            &title,
            &subtitle,
            &chosen,
            c.random_goal,
            figures::tiles::TILE_PX,
            summary.embodiment(),
        )
        .context("drawing tiles.png")?;
        written.push(path);
    }
    let groups: Vec<(String, metrics::Metrics)> = if summary.by_letter.is_empty() {
        vec![("T".to_string(), summary.metrics())]
    } else {
        summary
            .by_letter
            .iter()
            .map(|(l, m)| (l.clone(), m.clone()))
            .collect()
    };
    let title = format!(
        "{what}, {} — seeds {} ({} episodes)",
        c.controller, c.seeds, summary.episodes
    );
    let path = dir.join("letters.png");
    figures::letters_chart::draw(&path, &title, &groups, c.max_steps)
        .context("drawing letters.png")?;
    written.push(path);
    Ok(written)
}

/// Prints an evaluation: the JSON object, or the table and the files written.
pub fn print(ev: &Evaluation, json: bool) -> anyhow::Result<()> {
    use std::io::Write;
    for w in &ev.warnings {
        eprintln!("pushbench: warning: {w}");
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if json {
        writeln!(out, "{}", serde_json::to_string(&ev.summary)?)?;
    } else {
        write!(out, "{}", table::render(&ev.summary))?;
        for p in &ev.written {
            writeln!(out, "wrote {}", p.display())?;
        }
    }
    out.flush()?;
    Ok(())
}
