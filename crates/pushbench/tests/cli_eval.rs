//! End-to-end tests of `pushbench eval` and `pushbench report`, run as a user would.

mod common;

use common::{deterministic, ok, pushbench, scratch, summary};

/// Coverage right after the reset of `seed`, from `pushbench rollout` with no actions.
fn reset_coverage(seed: u64) -> f64 {
    let out = pushbench(
        &[
            "rollout",
            "--task",
            "push-t",
            "--seed",
            &seed.to_string(),
            "--actions",
            "-",
        ],
        Some("[]"),
    );
    assert!(out.status.success());
    let line: serde_json::Value = serde_json::from_str(
        String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    line["coverage"].as_f64().unwrap()
}

#[test]
fn json_summary_has_the_contract_keys_and_hold_values() {
    let s = summary(&[
        "eval",
        "--controller",
        "hold",
        "--seeds",
        "0..3",
        "--jobs",
        "2",
    ]);
    let keys: Vec<&str> = s.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(
        &keys[..7],
        [
            "episodes",
            "success_rate",
            "mean_steps",
            "mean_steps_all",
            "mean_pushes",
            "mean_coverage",
            "by_letter"
        ]
    );
    assert_eq!(s["episodes"], 4);
    assert_eq!(s["success_rate"], 0.0);
    assert!(
        s["mean_steps"].is_null() && s["mean_pushes"].is_null(),
        "no successes: no means over them"
    );
    assert_eq!(s["mean_steps_all"], 300.0);
    assert_eq!(s["by_letter"], serde_json::json!({}));
    assert_eq!(s["failures"]["timeout"], 4);
    assert_eq!(s["config"]["seeds"], "0..3");
    let expected: f64 = (0..4).map(reset_coverage).sum::<f64>() / 4.0;
    let got = s["mean_coverage"].as_f64().unwrap();
    assert!(
        (got - expected).abs() < 1e-12,
        "hold keeps the reset coverage: {got} vs {expected}"
    );
    assert!(s["act_ms_p99"].as_f64().unwrap() >= s["act_ms_p50"].as_f64().unwrap());
}

#[test]
fn results_do_not_depend_on_jobs() {
    let args = ["eval", "--controller", "random", "--seeds", "0..5"];
    let one = summary(&[&args[..], &["--jobs", "1"]].concat());
    let two = summary(&[&args[..], &["--jobs", "2"]].concat());
    assert_eq!(deterministic(&one), deterministic(&two));
    let letters = [
        "eval",
        "--task",
        "alphabet",
        "--letters",
        "C,A",
        "--controller",
        "random",
        "--seeds",
        "3..4",
    ];
    let one = summary(&[&letters[..], &["--jobs", "1"]].concat());
    let two = summary(&[&letters[..], &["--jobs", "2"]].concat());
    assert_eq!(deterministic(&one), deterministic(&two));
    assert_eq!(one["episodes"], 4);
    let by: Vec<&String> = one["by_letter"].as_object().unwrap().keys().collect();
    assert_eq!(by, ["A", "C"]);
    assert_eq!(one["by_letter"]["A"]["episodes"], 2);
    assert_eq!(one["config"]["max_steps"], 720);
}

/// One run of `pushbench ARGS --jobs JOBS --out DIR`: the deterministic part of its summary,
/// its episodes.csv rows without the wall time, and its final_states.json.
fn run_with_jobs(
    args: &[&str],
    jobs: &str,
    dir: &std::path::Path,
) -> (serde_json::Value, Vec<String>, String) {
    let out = dir.join(format!("jobs{jobs}"));
    let outs = out.display().to_string();
    let s = summary(&[args, &["--jobs", jobs, "--out", &outs, "--video", "none"]].concat());
    let csv = std::fs::read_to_string(out.join("episodes.csv")).unwrap();
    let rows = csv
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect();
    let states = std::fs::read_to_string(out.join("final_states.json")).unwrap();
    (deterministic(&s), rows, states)
}

/// Workers reuse one controller across episodes, so a controller that keeps state from one
/// episode into the next would give different per-episode results when `--jobs` changes
/// which worker runs which episode: `contact`, `mpc` and a vision run (the perception keeps
/// its own state) each give identical episodes, summaries and final states at 1 and 2 jobs.
#[test]
fn stateful_controllers_do_not_depend_on_jobs() {
    let runs: [&[&str]; 3] = [
        &["eval", "--controller", "contact", "--seeds", "0..5"],
        &[
            "eval",
            "--task",
            "alphabet",
            "--letters",
            "C,J",
            "--controller",
            "mpc",
            "--seeds",
            "0..1",
        ],
        &[
            "eval",
            "--controller",
            "contact",
            "--obs",
            "vision",
            "--seeds",
            "0..3",
        ],
    ];
    for (i, args) in runs.iter().enumerate() {
        let dir = scratch(&format!("jobs{i}"));
        let one = run_with_jobs(args, "1", &dir);
        let two = run_with_jobs(args, "2", &dir);
        assert_eq!(one.0, two.0, "{args:?}: summary");
        assert_eq!(one.1, two.1, "{args:?}: episodes");
        assert_eq!(one.2, two.2, "{args:?}: final states");
        let successes = one.1.iter().filter(|r| r.contains(",true,")).count();
        assert!(
            successes >= 2,
            "{args:?}: the episodes run to success: {:?}",
            one.1
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn table_has_the_paper_columns() {
    let text = ok(&["eval", "--controller", "hold", "--seeds", "5"]);
    for col in [
        "Success",
        "Mean steps",
        "Mean pushes",
        "Coverage",
        "Episodes",
    ] {
        assert!(text.contains(col), "{col} missing:\n{text}");
    }
    assert!(text.contains("seeds 5, 1 episodes"), "{text}");
    assert!(
        text.contains("simulated steps/s") && text.contains("p99"),
        "{text}"
    );
    let text = ok(&[
        "eval",
        "--task",
        "alphabet",
        "--letters",
        "B,O",
        "--controller",
        "hold",
        "--seeds",
        "0",
    ]);
    assert!(
        text.contains("| Letter") && text.contains("| B ") && text.contains("| O "),
        "{text}"
    );
}

#[test]
fn out_writes_parseable_files_figures_and_videos() {
    let dir = scratch("out");
    let out = dir.join("run");
    let outs = out.display().to_string();
    let text = ok(&[
        "eval",
        "--controller",
        "random",
        "--seeds",
        "0..2",
        "--max-steps",
        "20",
        "--out",
        &outs,
        "--video",
        "failures",
        "--video-size",
        "128",
    ]);
    assert!(text.contains("wrote"), "{text}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["episodes"], 3);
    assert_eq!(s["config"]["max_steps"], 20);
    let csv = std::fs::read_to_string(out.join("episodes.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms"
    );
    assert_eq!(lines.len(), 4);
    assert!(lines[1].starts_with("push-t,,0,false,20,"), "{}", lines[1]);
    assert!(lines[1].contains(",timeout,"), "{}", lines[1]);
    let states: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("final_states.json")).unwrap())
            .unwrap();
    assert_eq!(states["episodes"].as_array().unwrap().len(), 3);
    for png in ["tiles.png", "letters.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
    }
    for seed in 0..3 {
        let gif =
            std::fs::read(out.join("videos").join(format!("push-t_seed{seed:03}.gif"))).unwrap();
        assert_eq!(&gif[..6], b"GIF89a");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .chain(std::fs::read_dir(out.join("videos")).unwrap())
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");

    std::fs::remove_file(out.join("tiles.png")).unwrap();
    let report = ok(&["report", &outs]);
    assert!(
        report.contains("Mean pushes") && out.join("tiles.png").exists(),
        "{report}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// GIF names in `dir/videos`, sorted.
fn videos(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("videos"))
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// `--video failures` writes a GIF for every failed episode and none for the successes;
/// `--video all` writes one for every episode. `contact` with a 40-step limit on seeds 0..5
/// succeeds on some seeds and times out on others, so both kinds are in the run.
#[test]
fn videos_of_failures_only_record_exactly_the_failures_and_all_mode_records_all() {
    let dir = scratch("videos");
    let run = |mode: &str| {
        let out = dir.join(mode);
        let outs = out.display().to_string();
        ok(&[
            "eval",
            "--controller",
            "contact",
            "--seeds",
            "0..5",
            "--max-steps",
            "40",
            "--out",
            &outs,
            "--video",
            mode,
            "--video-size",
            "64",
        ]);
        let csv = std::fs::read_to_string(out.join("episodes.csv")).unwrap();
        let failed: Vec<String> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|c| c[3] == "false")
            .map(|c| format!("push-t_seed{:03}.gif", c[2].parse::<u64>().unwrap()))
            .collect();
        (failed, videos(&out))
    };
    let (failed, written) = run("failures");
    assert!(
        !failed.is_empty() && failed.len() < 6,
        "the run mixes successes and failures: {failed:?}"
    );
    assert_eq!(
        written, failed,
        "a GIF for each failure, none for the successes"
    );
    let (failed_all, written) = run("all");
    assert_eq!(
        failed_all, failed,
        "the video mode does not change the episodes"
    );
    let every: Vec<String> = (0..6).map(|s| format!("push-t_seed{s:03}.gif")).collect();
    assert_eq!(written, every);
    for name in &every {
        let gif = std::fs::read(dir.join("all").join("videos").join(name)).unwrap();
        assert_eq!(&gif[..6], b"GIF89a", "{name}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_flags_are_clear_errors_with_exit_code_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["eval", "--seeds", "9..3"], "did you mean 3..9"),
        (&["eval", "--seeds", "x"], "not a seed"),
        (
            &["eval", "--seeds", "0..18446744073709551615"],
            "split the run",
        ),
        (
            &["eval", "--letters", "B"],
            "--letters only applies to --task alphabet",
        ),
        (
            &["eval", "--task", "alphabet", "--letters", "b"],
            "capitals A to Z",
        ),
        (
            &["eval", "--controller", "nope", "--seeds", "0"],
            "unknown controller \"nope\"",
        ),
        (
            &["eval", "--controller", "ext:", "--seeds", "0"],
            "ext: needs a command",
        ),
        (&["eval", "--video", "all", "--seeds", "0"], "needs --out"),
        (&["eval", "--jobs", "0"], "--jobs"),
        (&["eval", "--obs", "radar"], "--obs"),
        (&["eval", "--frobnicate"], "--frobnicate"),
        (&["report", "/nonexistent/pushbench"], "summary.json"),
    ];
    for (args, needle) in cases {
        let out = pushbench(args, None);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected {needle:?} in {err}"
        );
        assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    }
}
