//! `--controller lerobot:PATH`: a LeRobot pretrained policy, evaluated in Python.
//!
//! Learned policies infer in batches and live in torch, so the episodes of such a run go
//! through the Python package (`python -m pushbench.eval_cli`, docs/lerobot.md): lerobot-eval's
//! rollout over pushbench's vector environment (the same simulator as this binary), with
//! lerobot's observation keys, image layout, normalisation, action chunking and device. It
//! hands back every episode (the simulator's success, steps, pushes, coverage, final state;
//! lerobot's rewards), and from there the run is an ordinary `eval` run: the same summary,
//! table, files and figures, plus lerobot's `eval_info.json`. Videos replay the recorded
//! actions in this binary's simulator, which reproduces the episodes exactly (a replay that
//! ends differently is reported as a warning).
//!
//! The Python is `$PUSHBENCH_PYTHON`, else `python3`; it needs the `pushbench` package and
//! lerobot (`crates/pushbench-py/requirements-lerobot.txt`).

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{Context, bail};
use pushbench_harness::episode::env_config;
use pushbench_harness::{Embodiment, EpisodeKey, EpisodeResult, Failure, World};
use serde::Deserialize;

use super::Selection;
use super::pool::{RunOutcome, RunPlan, VideoMode, VideoPlan, label, video_name};
use crate::output::gif::GifRecorder;

/// The controller prefix of a LeRobot policy.
pub const PREFIX: &str = "lerobot:";
/// The environment variable naming the Python that runs LeRobot policies.
pub const PYTHON_VAR: &str = "PUSHBENCH_PYTHON";
/// Lines of the Python's stderr kept to explain a failure.
const TAIL_LINES: usize = 40;

/// lerobot-eval's options that a LeRobot run takes besides `eval`'s own.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LerobotOptions {
    /// Environments per inference batch (lerobot's `--eval.batch_size`; None: min(50, seeds)).
    pub batch_size: Option<u32>,
    /// Torch device (lerobot's `--policy.device`; None: the policy config's).
    pub device: Option<String>,
}

/// A finished LeRobot run: the episodes, plus what only such a run has.
#[derive(Debug)]
pub struct LerobotOutcome {
    /// The episodes in the plan's order, timings and warnings.
    pub outcome: RunOutcome,
    /// What the policy observed: `vision` (camera images) or `state`.
    pub obs: String,
    /// lerobot-eval's `eval_info.json` object for these episodes.
    pub eval_info: serde_json::Value,
}

#[derive(Debug, Deserialize)]
struct PyResult {
    config: PyConfig,
    wall_s: f64,
    lerobot: serde_json::Value,
    episode_results: Vec<PyEpisode>,
}

#[derive(Debug, Deserialize)]
struct PyConfig {
    obs: String,
}

#[derive(Debug, Deserialize)]
struct PyEpisode {
    letter: Option<String>,
    seed: u64,
    success: bool,
    steps: u32,
    pushes: u32,
    final_coverage: f64,
    reset_coverage: f64,
    failure: Option<String>,
    final_state: [f64; 5],
    goal: [f64; 3],
    wall_ms: f64,
    act_ms: Vec<f64>,
    actions: Option<Vec<[f64; 2]>>,
}

/// The Python that runs LeRobot policies.
pub fn python() -> String {
    std::env::var(PYTHON_VAR)
        .ok()
        .filter(|p| !p.is_empty())
        .unwrap_or_else(|| "python3".into())
}

/// The failure of a Python episode record (`timeout`, `escaped`, `invalid action: ...`).
fn failure_of(text: &str) -> Failure {
    match text {
        "timeout" => Failure::Timeout,
        "escaped" => Failure::Escaped,
        t => match t.strip_prefix("invalid action: ") {
            Some(rest) => Failure::InvalidAction(rest.to_string()),
            None => Failure::Controller(t.to_string()),
        },
    }
}

/// The `python -m pushbench.eval_cli` arguments of a run.
fn cli_args(
    policy: &str,
    sel: &Selection,
    plan: &RunPlan,
    opts: &LerobotOptions,
    result: &Path,
) -> Vec<String> {
    let mut a: Vec<String> = vec!["-m".into(), "pushbench.eval_cli".into()];
    a.extend(["--policy".into(), policy.to_string()]);
    match &sel.letters {
        Some(ls) => {
            a.extend(["--task".into(), "alphabet".into()]);
            a.extend(["--letters".into(), ls.iter().collect::<String>()]);
        }
        None => a.extend(["--task".into(), "push-t".into()]),
    }
    a.extend(["--seeds".into(), sel.seeds.to_string()]);
    if let Some(m) = plan.opts.max_steps {
        a.extend(["--max-steps".into(), m.to_string()]);
    }
    if plan.opts.random_goal {
        a.push("--random-goal".into());
    }
    a.extend(["--camera-size".into(), plan.opts.camera_size_px.to_string()]);
    if plan.opts.obs == pushbench_control::ObsKind::Vision {
        a.extend(["--obs".into(), "vision".into()]);
    }
    if let Some(b) = opts.batch_size {
        a.extend(["--batch-size".into(), b.to_string()]);
    }
    if let Some(d) = &opts.device {
        a.extend(["--device".into(), d.clone()]);
    }
    a.extend(["--threads".into(), plan.jobs.to_string()]);
    let record = match plan.video.as_ref().map(|v| v.mode) {
        Some(VideoMode::All) => "all",
        Some(VideoMode::Failures) => "failures",
        _ => "none",
    };
    a.extend(["--record".into(), record.into()]);
    a.extend(["--result".into(), result.display().to_string()]);
    a
}

/// Runs the plan's episodes with the LeRobot policy at `policy` (a folder or hub id).
pub fn run(
    policy: &str,
    sel: &Selection,
    plan: &RunPlan,
    opts: &LerobotOptions,
) -> anyhow::Result<LerobotOutcome> {
    if policy.is_empty() {
        bail!("--controller lerobot:PATH needs the policy folder (or hub id) after `lerobot:`");
    }
    if !plan.world.is_nominal() {
        bail!(
            "--controller lerobot:PATH runs in the nominal world only (no --world perturbed, no --perturb)"
        );
    }
    if plan.opts.embodiment != Embodiment::Planar {
        bail!(
            "--controller lerobot:PATH runs in the planar world only (LeRobot's Push-T \
             policies see gym_pusht's observations), not --embodiment {}",
            plan.opts.embodiment.name()
        );
    }
    let result_path = std::env::temp_dir().join(format!(
        "pushbench-lerobot-{}-{}.json",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    let outcome = run_python(policy, sel, plan, opts, &result_path);
    let text = outcome.and_then(|()| {
        std::fs::read_to_string(&result_path)
            .with_context(|| format!("reading the Python result {}", result_path.display()))
    });
    let _ = std::fs::remove_file(&result_path);
    let parsed: PyResult = serde_json::from_str(&text?).context("parsing the Python result")?;
    outcome_of(parsed, plan)
}

/// Starts the Python, forwards its progress lines, and turns a failure into its message.
fn run_python(
    policy: &str,
    sel: &Selection,
    plan: &RunPlan,
    opts: &LerobotOptions,
    result: &Path,
) -> anyhow::Result<()> {
    let python = python();
    let mut child = Command::new(&python)
        .args(cli_args(policy, sel, plan, opts, result))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| {
            format!(
                "starting {python} for the LeRobot policy (set {PYTHON_VAR} to a Python with \
                 pushbench and lerobot installed; docs/lerobot.md)"
            )
        })?;
    let mut tail: Vec<String> = Vec::new();
    if let Some(err) = child.stderr.take() {
        for line in BufReader::new(err).lines() {
            let Ok(line) = line else { break };
            if plan.progress && line.starts_with("pushbench: ") {
                eprintln!("{line}");
            }
            tail.push(line);
            if tail.len() > TAIL_LINES {
                tail.remove(0);
            }
        }
    }
    let status = child.wait().context("waiting for the Python evaluation")?;
    if status.success() {
        return Ok(());
    }
    if let Some(msg) = tail.iter().rev().find_map(|l| l.strip_prefix("error: ")) {
        bail!("LeRobot policy {policy}: {msg}");
    }
    if tail
        .iter()
        .any(|l| l.contains("No module named 'pushbench'"))
    {
        bail!(
            "{python} has no pushbench package: install it (pip install ./crates/pushbench-py) \
             or set {PYTHON_VAR} to a Python that has it"
        );
    }
    bail!(
        "the Python evaluation of {policy} failed ({status}); its last output:\n{}",
        tail.join("\n")
    )
}

/// The Python's episodes as the harness's results, in the plan's order, with videos.
fn outcome_of(py: PyResult, plan: &RunPlan) -> anyhow::Result<LerobotOutcome> {
    let mut by_key: BTreeMap<(Option<char>, u64), PyEpisode> = BTreeMap::new();
    for e in py.episode_results {
        let letter = e.letter.as_deref().and_then(|l| l.chars().next());
        by_key.insert((letter, e.seed), e);
    }
    let mut results = Vec::with_capacity(plan.keys.len());
    let mut warnings = Vec::new();
    for key in &plan.keys {
        let e = by_key
            .remove(&(key.letter, key.seed))
            .with_context(|| format!("the Python result has no episode {}", label(key)))?;
        let result = EpisodeResult {
            key: *key,
            success: e.success,
            steps: e.steps,
            pushes: e.pushes,
            final_coverage: e.final_coverage,
            reset_coverage: e.reset_coverage,
            failure: e.failure.as_deref().map(failure_of),
            wall_ms: e.wall_ms,
            act_ms: e.act_ms,
            act_cpu_ms: Vec::new(),
            final_state: e.final_state,
            goal: e.goal,
            perturbation: None,
        };
        if let (Some(video), Some(actions)) = (plan.video.as_ref(), e.actions.as_deref()) {
            match replay_video(key, plan, video, actions, &result) {
                Ok(Some(w)) => warnings.push(w),
                Ok(None) => {}
                Err(err) => warnings.push(format!("{err:#}")),
            }
        }
        results.push(result);
    }
    Ok(LerobotOutcome {
        outcome: RunOutcome {
            results,
            wall_s: py.wall_s,
            warnings,
        },
        obs: py.config.obs,
        eval_info: py.lerobot,
    })
}

/// Replays an episode's actions in this binary's simulator into its GIF; returns a warning
/// when the replay does not end as the Python episode did.
fn replay_video(
    key: &EpisodeKey,
    plan: &RunPlan,
    video: &VideoPlan,
    actions: &[[f64; 2]],
    expected: &EpisodeResult,
) -> anyhow::Result<Option<String>> {
    let mut env = World::new(plan.opts.embodiment, env_config(key, &plan.opts))?;
    env.reset(key.seed)?;
    let name = video_name(key);
    let tmp: PathBuf = video.dir.join(format!(".{name}.part"));
    let mut recorder = GifRecorder::create(&tmp, video.size_px, &label(key))?;
    recorder.push(&mut env);
    for &a in actions {
        if env.step(a).is_err() {
            break;
        }
        recorder.push(&mut env);
    }
    recorder.finish(Some(&video.dir.join(&name)))?;
    let same =
        env.steps() == expected.steps && (env.coverage() - expected.final_coverage).abs() <= 1e-9;
    Ok((!same).then(|| {
        format!(
            "the video of {} replays to step {} (coverage {:.4}), the episode ended at step {} ({:.4})",
            label(key),
            env.steps(),
            env.coverage(),
            expected.steps,
            expected.final_coverage
        )
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_control::ObsKind;
    use pushbench_harness::EpisodeOptions;
    use pushbench_sim::perturb::WorldChoice;
    use pushbench_sim::spec::Visibility;

    fn plan(keys: Vec<EpisodeKey>) -> RunPlan {
        RunPlan {
            keys,
            opts: EpisodeOptions {
                obs: ObsKind::State,
                visibility: Visibility::Full,
                camera_size_px: 96,
                random_goal: false,
                max_steps: Some(5),
                embodiment: Embodiment::Planar,
            },
            controller: "lerobot:x".into(),
            ext_timeout: std::time::Duration::from_secs(1),
            jobs: 1,
            video: None,
            progress: false,
            world: WorldChoice::nominal(),
        }
    }

    fn episode(letter: Option<&str>, seed: u64, failure: Option<&str>) -> PyEpisode {
        PyEpisode {
            letter: letter.map(str::to_string),
            seed,
            success: failure.is_none(),
            steps: 5,
            pushes: 1,
            final_coverage: 0.5,
            reset_coverage: 0.1,
            failure: failure.map(str::to_string),
            final_state: [1.0, 2.0, 3.0, 4.0, 0.5],
            goal: [256.0, 256.0, 0.785],
            wall_ms: 1.0,
            act_ms: vec![0.1; 5],
            actions: None,
        }
    }

    #[test]
    fn failures_map_to_the_harness_kinds() {
        assert_eq!(failure_of("timeout"), Failure::Timeout);
        assert_eq!(failure_of("escaped"), Failure::Escaped);
        assert_eq!(
            failure_of("invalid action: [nan, 1.0]"),
            Failure::InvalidAction("[nan, 1.0]".into())
        );
        assert_eq!(failure_of("odd"), Failure::Controller("odd".into()));
    }

    #[test]
    fn episodes_come_back_in_the_plan_order_and_missing_ones_are_errors() {
        let keys = vec![
            EpisodeKey {
                letter: Some('B'),
                seed: 0,
            },
            EpisodeKey {
                letter: Some('Q'),
                seed: 0,
            },
        ];
        let py = || PyResult {
            config: PyConfig {
                obs: "vision".into(),
            },
            wall_s: 1.0,
            lerobot: serde_json::json!({"overall": {}}),
            episode_results: vec![
                episode(Some("Q"), 0, Some("timeout")),
                episode(Some("B"), 0, None),
            ],
        };
        let out = outcome_of(py(), &plan(keys.clone())).unwrap();
        let got: Vec<_> = out.outcome.results.iter().map(|r| r.key).collect();
        assert_eq!(got, keys);
        assert!(out.outcome.results[0].success);
        assert_eq!(out.outcome.results[1].failure, Some(Failure::Timeout));
        assert_eq!(out.obs, "vision");
        let mut more = keys;
        more.push(EpisodeKey {
            letter: Some('Z'),
            seed: 3,
        });
        let err = outcome_of(py(), &plan(more)).unwrap_err();
        assert!(
            format!("{err:#}").contains("no episode Z seed 3"),
            "{err:#}"
        );
    }
}
