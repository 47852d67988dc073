//! End-to-end tests of the world commands (`rollout`, `spec`, `soak`), run as a user would.

use std::io::Write;
use std::process::{Command, Output, Stdio};

mod common;
use common::json_lines;

fn pushbench(args: &[&str], stdin: Option<&str>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_pushbench"));
    cmd.args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("spawn pushbench");
    if let Some(input) = stdin {
        // The program may exit before reading (e.g. on a bad flag): ignore a broken pipe.
        let _ = child.stdin.take().unwrap().write_all(input.as_bytes());
    } else {
        drop(child.stdin.take());
    }
    child.wait_with_output().unwrap()
}

fn fixture() -> serde_json::Value {
    let path = format!(
        "{}/../../fixtures/trajectories.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn rollout_replays_a_gym_pusht_trajectory_exactly() {
    let data = fixture();
    let traj = &data["trajectories"][2];
    let actions = serde_json::to_string(&traj["actions"]).unwrap();
    let seed = traj["seed"].to_string();
    let out = pushbench(
        &[
            "rollout",
            "--task",
            "push-t",
            "--seed",
            &seed,
            "--actions",
            "-",
        ],
        Some(&actions),
    );
    let lines = json_lines(out);
    assert_eq!(lines[0]["step"], 0);
    assert_eq!(lines[0]["obs"], traj["start"]["obs"]);
    assert_eq!(lines[0]["success"], false);
    assert_eq!(lines[0]["pushes"], 0);
    let steps = traj["steps"].as_array().unwrap();
    for (line, snap) in lines[1..].iter().zip(steps) {
        assert_eq!(line["obs"], snap["obs"]);
        assert_eq!(line["terminated"], snap["terminated"]);
        assert!(line.get("reward").is_some() && line.get("truncated").is_some());
    }
    // Stops at termination like gym_pusht, else runs every action.
    let first_term = steps.iter().position(|s| s["terminated"] == true);
    assert_eq!(lines.len() - 1, first_term.map_or(steps.len(), |i| i + 1));
}

#[test]
fn rollout_from_state_and_max_steps() {
    let out = pushbench(
        &[
            "rollout",
            "--state",
            "0,10,20,30,1",
            "--max-steps",
            "2",
            "--actions",
            "-",
        ],
        Some("[[1,2],[3,4],[5,6]]"),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    // gym_pusht's docstring example: reset_to_state([0, 10, 20, 30, 1]).
    let obs = lines[0]["obs"].as_array().unwrap();
    assert!((obs[2].as_f64().unwrap() - 57.866196).abs() < 1e-5);
    assert!((obs[3].as_f64().unwrap() - 50.686398).abs() < 1e-5);
    assert_eq!(lines[2]["truncated"], true);
}

#[test]
fn rollout_works_for_letters() {
    let out = pushbench(
        &[
            "rollout",
            "--task",
            "alphabet",
            "--letter",
            "Q",
            "--seed",
            "4",
            "--actions",
            "-",
        ],
        Some("[[256,256]]"),
    );
    assert!(out.status.success());
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 2);
}

#[test]
fn bad_input_gives_clear_errors_and_exit_2_with_nothing_on_stdout() {
    let cases: &[(&[&str], Option<&str>, &str)] = &[
        (
            &["rollout", "--seed", "0", "--actions", "-"],
            Some("[[1, 2], [3]]"),
            "expected a JSON array",
        ),
        (
            &["rollout", "--seed", "0", "--actions", "-"],
            Some("not json"),
            "expected a JSON array",
        ),
        (
            &["rollout", "--seed", "0", "--actions", "-"],
            Some("[[1e300, 0]]"),
            "out of range",
        ),
        (
            &[
                "rollout",
                "--seed",
                "0",
                "--actions",
                "/definitely/missing.json",
            ],
            None,
            "reading actions",
        ),
        (
            &[
                "rollout",
                "--task",
                "alphabet",
                "--letter",
                "a",
                "--seed",
                "0",
                "--actions",
                "-",
            ],
            Some("[]"),
            "unknown letter",
        ),
        (
            &[
                "rollout",
                "--task",
                "alphabet",
                "--seed",
                "0",
                "--actions",
                "-",
            ],
            Some("[]"),
            "needs --letter",
        ),
        (
            &["rollout", "--state", "1,2,3", "--actions", "-"],
            Some("[]"),
            "5 comma-separated",
        ),
        (
            &["rollout", "--state", "1,2,3,4,nan", "--actions", "-"],
            Some("[]"),
            "finite",
        ),
        (&["spec", "--visibility", "partial"], None, "invalid value"),
        (
            &["rollout", "--seed=-3", "--actions", "-"],
            Some("[]"),
            "invalid value",
        ),
        (&["frobnicate"], None, "unrecognized subcommand"),
    ];
    for (args, stdin, needle) in cases {
        let out = pushbench(args, *stdin);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: stderr {err:?} lacks {needle:?}"
        );
        assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    }
}

#[test]
fn spec_prints_the_design_keys() {
    let out = pushbench(&["spec", "--task", "alphabet", "--letter", "B"], None);
    assert!(out.status.success());
    let spec: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(spec["task"], "alphabet");
    assert_eq!(spec["letter"], "B");
    assert_eq!(spec["success_coverage"], 0.9);
    assert_eq!(spec["max_steps"], 720);
    assert_eq!(spec["pd_gains"], serde_json::json!([100.0, 20.0]));
}

/// Runs `pushbench soak ARGS`, asserts success and returns its report.
fn soak(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["soak"];
    a.extend_from_slice(args);
    let out = pushbench(&a, None);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn soak_reports_finite_run() {
    let r = soak(&["--steps", "3000", "--episode-steps", "1000"]);
    assert_eq!(r["steps"], 3000);
    assert_eq!(r["episodes"], 3);
    assert_eq!(r["non_finite_steps"], 0);
}

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    (
        u32::from_be_bytes(bytes[16..20].try_into().unwrap()),
        u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
    )
}

#[test]
fn render_writes_pngs_of_the_requested_size() {
    let dir = std::env::temp_dir().join(format!("pushbench-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a.png");
    let out = pushbench(
        &[
            "render",
            "--seed",
            "3",
            "--size",
            "96",
            "--out",
            a.to_str().unwrap(),
        ],
        None,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(png_size(&a), (96, 96));
    let b = dir.join("b.png");
    let out = pushbench(
        &[
            "render",
            "--task",
            "alphabet",
            "--letter",
            "G",
            "--state",
            "100,100,256,256,0.5",
            "--out",
            b.to_str().unwrap(),
        ],
        None,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(png_size(&b), (680, 680));
    let c = dir.join("letters.png");
    let out = pushbench(&["figure", "letters", "--out", c.to_str().unwrap()], None);
    assert!(out.status.success());
    assert!(png_size(&c).0 > 1000);
    // A directory that does not exist: clear error, nothing written.
    let bad = dir.join("missing/dir/x.png");
    let out = pushbench(
        &["render", "--seed", "1", "--out", bad.to_str().unwrap()],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("writing"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rollout_flags_a_t_whose_top_bar_is_through_the_right_wall() {
    // Issue 15's end state: origin x ≈ 538, angle ≈ π/2, the top bar beyond the right wall,
    // the stem (and the centre of gravity) inside. Every line must say escaped.
    let out = pushbench(
        &[
            "rollout",
            "--task",
            "push-t",
            "--state",
            "100,100,493,256,1.5707963267948966",
            "--actions",
            "-",
        ],
        Some("[[100,100],[100,100]]"),
    );
    let lines = json_lines(out);
    assert_eq!(lines.len(), 3);
    for l in &lines {
        let obs = l["obs"].as_array().unwrap();
        assert!(obs[2].as_f64().unwrap() > 530.0, "{l}");
        assert_eq!(l["escaped"], true, "{l}");
    }
}

#[test]
fn soak_counts_blocks_partly_through_a_wall() {
    // Uniform random pushes drive the T more than 2 px into a wall early in every 10,000-step
    // soak (gym_pusht does the same: fixtures/soaks.json), though its centre of gravity
    // never leaves: both episodes count.
    let r = soak(&["--steps", "20000", "--episode-steps", "10000"]);
    assert_eq!(r["episodes"], 2);
    assert_eq!(r["escaped_episodes"], 2);
}
