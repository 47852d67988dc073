//! `pushbench sweep`: one eval per (controller, value) of a perturbation axis, in the nominal
//! world with that axis set (`eval --perturb AXIS=VALUE`) or in the drawn world with it
//! fixed (`--world perturbed`), through the eval library; writes `sweep.json` (every
//! point's summary) and `sweep.png` (success, steps and pushes against the value, one line
//! per controller) and prints a table. Without `--axis` it sweeps every axis over its
//! default values (docs/perturbed.md).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use pushbench_control::registry;
use pushbench_sim::perturb::{Axis, Overrides};
use serde::Serialize;

use crate::args::{ObsArg, TaskKind, VisibilityArg, WorldArg, WorldArgs};
use crate::commands::eval::{EvalArgs, selection_of};
use crate::eval::selection::{LetterList, SeedRange};
use crate::eval::{RunArgs, evaluate};
use crate::figures::sweep_chart::{self, Panel, Series};

/// Seeds of a sweep when `--seeds` is not given (per letter for the alphabet): every point
/// is a whole eval, so fewer than `eval`'s 200.
pub const DEFAULT_SEEDS: SeedRange = SeedRange { first: 0, last: 49 };

/// Arguments of `pushbench sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// The perturbation axis (a `--perturb` name) [default: every axis, over its default
    /// values; the camera axes only with --obs vision].
    #[arg(long)]
    pub axis: Option<String>,
    /// The axis's values, comma-separated (needs --axis) [default: the axis's defaults].
    #[arg(long, requires = "axis")]
    pub values: Option<String>,
    /// Controllers, comma-separated: one line each.
    #[arg(long, default_value = "contact,mpc")]
    pub controller: String,
    /// The task.
    #[arg(long, value_enum, default_value = "push-t")]
    pub task: TaskKind,
    /// Letters of an alphabet sweep, comma-separated [default: all 26].
    #[arg(long, value_parser = LetterList::parse)]
    pub letters: Option<LetterList>,
    /// Seeds of every point, `A..B` or one seed [default: 0..49, per letter].
    #[arg(long, value_parser = SeedRange::parse)]
    pub seeds: Option<SeedRange>,
    /// Worker threads of each eval [default: available cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// What the controllers observe.
    #[arg(long, value_enum, default_value = "state")]
    pub obs: ObsArg,
    /// How much of the world the task specification reveals.
    #[arg(long, value_enum, default_value = "full")]
    pub visibility: VisibilityArg,
    /// The base world: nominal (only the swept axis changes) or perturbed (every other
    /// axis drawn per episode, the swept one fixed).
    #[arg(long, value_enum, default_value = "nominal")]
    pub world: WorldArg,
    /// Where `sweep.json` and `sweep.png` go.
    #[arg(long)]
    pub out: PathBuf,
}

/// One point of a sweep: an eval's summary figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The axis set.
    pub axis: String,
    /// Its value.
    pub value: f64,
    /// The controller.
    pub controller: String,
    /// Episodes run.
    pub episodes: usize,
    /// Success rate, [0, 1].
    pub success_rate: Option<f64>,
    /// Mean steps over successful episodes.
    pub mean_steps: Option<f64>,
    /// Mean pushes over successful episodes.
    pub mean_pushes: Option<f64>,
    /// Mean final coverage over all episodes, [0, 1].
    pub mean_coverage: Option<f64>,
    /// Failures by kind.
    pub failures: BTreeMap<String, usize>,
}

/// `sweep.json`: what was swept and every point (no timings: the file does not depend on
/// `--jobs` or the machine).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepFile {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letters of an alphabet sweep.
    pub letters: Vec<String>,
    /// The seeds of every point.
    pub seeds: String,
    /// `state` or `vision`.
    pub obs: String,
    /// The visibility level.
    pub visibility: String,
    /// The base world.
    pub world: String,
    /// The controllers, in order.
    pub controllers: Vec<String>,
    /// The axes swept, in order.
    pub axes: Vec<String>,
    /// Every point, axis by axis, controller by controller, value by value.
    pub points: Vec<SweepPoint>,
}

/// The values an axis is swept over by default: five evenly spaced over its drawn range
/// (rounded to 1e-6, so the table reads 0.1125, not 0.11249999999999999; its three
/// latencies), or for a fixed-σ noise axis 0, half, once and twice the σ.
pub fn default_values(axis: Axis) -> Vec<f64> {
    let info = axis.info();
    let [lo, hi] = info.draw;
    if lo == hi {
        return [0.0, 0.5, 1.0, 2.0].iter().map(|k| k * lo).collect();
    }
    if info.integer {
        return (lo as i64..=hi as i64).map(|v| v as f64).collect();
    }
    let round = |v: f64| (v * 1e6).round() / 1e6;
    (0..5)
        .map(|i| round(lo + (hi - lo) * f64::from(i) / 4.0).clamp(lo, hi))
        .collect()
}

/// The (axis, values) pairs `args` asks for, every value checked against the axis's limits.
fn plan(args: &SweepArgs) -> anyhow::Result<Vec<(Axis, Vec<f64>)>> {
    let Some(name) = &args.axis else {
        let vision = args.obs == ObsArg::Vision;
        return Ok(Axis::ALL
            .into_iter()
            .filter(|a| vision || !Axis::VISION.contains(a))
            .map(|a| (a, default_values(a)))
            .collect());
    };
    let axis = Axis::parse(name).context("--axis")?;
    let values = match &args.values {
        None => default_values(axis),
        Some(text) => text
            .split(',')
            .map(|v| {
                let x: f64 = v
                    .trim()
                    .parse()
                    .map_err(|_| anyhow::anyhow!("--values: {:?} is not a number", v.trim()))?;
                axis.check(x).context("--values")
            })
            .collect::<anyhow::Result<_>>()?,
    };
    if values.is_empty() {
        bail!("--values: no values given");
    }
    Ok(vec![(axis, values)])
}

/// The eval options of one point: `controller` with `axis` fixed to `value`.
fn run_args(args: &SweepArgs, controller: &str, axis: Axis, value: f64) -> RunArgs {
    RunArgs {
        controller: Some(controller.to_string()),
        obs: args.obs,
        visibility: args.visibility,
        camera_size: 96,
        random_goal: false,
        max_steps: None,
        jobs: args.jobs,
        out: None,
        video: crate::eval::pool::VideoMode::None,
        video_size: crate::output::gif::DEFAULT_VIDEO_SIZE_PX as u32,
        ext_timeout_ms: pushbench_control::external::DEFAULT_TIMEOUT_MS,
        json: true,
        embodiment: crate::args::EmbodimentArg::Planar,
        world: WorldArgs {
            world: args.world,
            perturb: Some(overrides(axis, value)),
        },
        batch_size: None,
        device: None,
    }
}

/// `AXIS=VALUE` as overrides (the value already checked).
fn overrides(axis: Axis, value: f64) -> Overrides {
    // `value` passed `Axis::check`, and its shortest round-trip text parses back to it.
    Overrides::parse(&format!("{}={value}", axis.name())).unwrap_or_default()
}

/// Runs the sweep `args` describes, point by point.
pub fn sweep(args: &SweepArgs) -> anyhow::Result<SweepFile> {
    let controllers: Vec<String> = args
        .controller
        .split(',')
        .map(|c| c.trim().to_string())
        .filter(|c| !c.is_empty())
        .collect();
    if controllers.is_empty() {
        bail!("--controller: no controller given");
    }
    for c in &controllers {
        registry::validate_name(c).with_context(|| format!("--controller {c}"))?;
    }
    let axes = plan(args)?;
    let eval_args = EvalArgs {
        task: args.task,
        letters: args.letters.clone(),
        seeds: Some(args.seeds.unwrap_or(DEFAULT_SEEDS)),
        run: run_args(args, &controllers[0], axes[0].0, axes[0].1[0]),
    };
    let sel = selection_of(&eval_args)?;
    let mut points = Vec::new();
    for (axis, values) in &axes {
        for c in &controllers {
            for &value in values {
                let ev = evaluate(&sel, &run_args(args, c, *axis, value))
                    .with_context(|| format!("{}={value} with {c}", axis.name()))?;
                let s = ev.summary;
                points.push(SweepPoint {
                    axis: axis.name().to_string(),
                    value,
                    controller: c.clone(),
                    episodes: s.episodes,
                    success_rate: s.success_rate,
                    mean_steps: s.mean_steps,
                    mean_pushes: s.mean_pushes,
                    mean_coverage: s.mean_coverage,
                    failures: s.failures,
                });
            }
        }
    }
    Ok(SweepFile {
        task: sel.task_name().to_string(),
        letters: sel.letter_names(),
        seeds: sel.seeds.to_string(),
        obs: args.obs.kind().name().to_string(),
        visibility: args.visibility.visibility().name().to_string(),
        world: args.world.kind().name().to_string(),
        controllers,
        axes: axes.iter().map(|(a, _)| a.name().to_string()).collect(),
        points,
    })
}

/// The table of a sweep, one row per point.
pub fn table(file: &SweepFile) -> String {
    let mut out = format!(
        "Sweep on {} ({} world, {} obs, {} visibility), seeds {}\n\n\
         | axis | value | controller | episodes | success | mean steps | mean pushes | coverage | failures |\n\
         |---|---:|---|---:|---:|---:|---:|---:|---|\n",
        file.task, file.world, file.obs, file.visibility, file.seeds
    );
    let pct = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{:.1}%", 100.0 * v));
    let num = |v: Option<f64>, d: usize| v.map_or("–".to_string(), |v| format!("{v:.d$}"));
    for p in &file.points {
        let failures: Vec<String> = p.failures.iter().map(|(k, n)| format!("{k} {n}")).collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            p.axis,
            p.value,
            p.controller,
            p.episodes,
            pct(p.success_rate),
            num(p.mean_steps, 1),
            num(p.mean_pushes, 2),
            pct(p.mean_coverage),
            if failures.is_empty() {
                "–".to_string()
            } else {
                failures.join(", ")
            }
        );
    }
    out
}

/// The figure's panels: per axis, one line per controller.
fn panels(file: &SweepFile) -> Vec<Panel> {
    file.axes
        .iter()
        .map(|axis| Panel {
            axis: axis.clone(),
            series: file
                .controllers
                .iter()
                .map(|c| {
                    let pts = file
                        .points
                        .iter()
                        .filter(|p| &p.axis == axis && &p.controller == c);
                    Series {
                        controller: c.clone(),
                        points: pts
                            .map(|p| {
                                (
                                    p.value,
                                    [
                                        p.success_rate.map(|v| 100.0 * v),
                                        p.mean_steps,
                                        p.mean_pushes,
                                    ],
                                )
                            })
                            .collect(),
                    }
                })
                .collect(),
        })
        .collect()
}

/// Runs `pushbench sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let file = sweep(args)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let json = args.out.join("sweep.json");
    crate::output::atomic::write(&json, &serde_json::to_vec_pretty(&file)?)?;
    let png = args.out.join("sweep.png");
    let title = format!(
        "{} sweep: {} world, {} obs, {} visibility, seeds {}",
        file.task, file.world, file.obs, file.visibility, file.seeds
    );
    sweep_chart::draw(&png, &title, &panels(&file))?;
    print!("{}", table(&file));
    println!("\nwrote {} and {}", json.display(), png.display());
    Ok(())
}
