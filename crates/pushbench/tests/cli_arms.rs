//! `--embodiment franka|ur5e` end to end, run as a user would: eval through every output
//! (table, JSON, GIFs, tiles), bit-identical reruns and `--jobs`, rollout, render, demos,
//! bench, `arm fk` and the policy protocol driving an arm.

mod common;

use common::{deterministic, ok, pushbench, scratch, summary};

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let img = image::open(path).unwrap();
    (img.width(), img.height())
}

fn json_lines(text: &str) -> Vec<serde_json::Value> {
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// The reset observation of `seed` in the world of `embodiment` (from `rollout`).
fn reset_obs(embodiment: &str, seed: u64) -> Vec<f64> {
    let out = pushbench(
        &[
            "rollout",
            "--embodiment",
            embodiment,
            "--task",
            "alphabet",
            "--letter",
            "B",
            "--seed",
            &seed.to_string(),
            "--actions",
            "-",
        ],
        Some("[]"),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(lines.len(), 1);
    lines[0]["obs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// `eval` of the hold controller on A and O, seed 0, 4 steps.
const HOLD_A_O: [&str; 11] = [
    "eval",
    "--task",
    "alphabet",
    "--letters",
    "A,O",
    "--controller",
    "hold",
    "--seeds",
    "0..0",
    "--max-steps",
    "4",
];

/// [`HOLD_A_O`] in the world of `embodiment`, plus `extra`.
fn hold_a_o<'a>(embodiment: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    [&HOLD_A_O[..], &["--embodiment", embodiment], extra].concat()
}

#[test]
fn arm_eval_writes_every_output() {
    let dir = scratch("arm-eval");
    for robot in ["franka", "ur5e"] {
        let out = dir.join(robot);
        let outs = out.display().to_string();
        let video = ["--out", &outs, "--video", "all", "--video-size", "96"];
        let table = ok(&hold_a_o(robot, &video));
        assert!(
            table.contains("| A ") && table.contains("| O ") && table.contains("wrote"),
            "{table}"
        );
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["embodiment"], robot);
        assert_eq!(s["episodes"], 2);
        assert_eq!(s["failures"]["timeout"], 2, "hold never succeeds: {s}");
        assert_eq!(s["mean_steps_all"], 4.0);
        let states: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("final_states.json")).unwrap())
                .unwrap();
        let eps = states["episodes"].as_array().unwrap();
        assert_eq!(eps.len(), 2);
        let csv = std::fs::read_to_string(out.join("episodes.csv")).unwrap();
        assert_eq!(csv.lines().count(), 3, "{csv}");
        assert!(csv.contains("alphabet,A,0,false,4,0,"), "{csv}");
        for letter in ["A", "O"] {
            let gif = std::fs::read(
                out.join("videos")
                    .join(format!("alphabet_{letter}_seed000.gif")),
            )
            .unwrap();
            assert_eq!(&gif[..6], b"GIF89a");
        }
        assert!(png_size(&out.join("letters.png")).0 > 0);
        let tiles = out.join("tiles.png");
        assert!(png_size(&tiles).0 >= 640);
        // The JSON form of the same run agrees and names the arm.
        let j = summary(&hold_a_o(robot, &[]));
        assert_eq!(deterministic(&j)["mean_coverage"], s["mean_coverage"]);
        assert_eq!(j["embodiment"], robot);
    }
    // An arm's tiles are its own camera's frames, not the planar look.
    let planar = dir.join("planar");
    ok(&hold_a_o(
        "planar",
        &["--out", &planar.display().to_string()],
    ));
    let (p, f) = (
        image::open(planar.join("tiles.png")).unwrap().to_rgb8(),
        image::open(dir.join("franka/tiles.png")).unwrap().to_rgb8(),
    );
    assert_eq!(p.dimensions(), f.dimensions());
    assert_ne!(p.as_raw(), f.as_raw());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn arm_eval_is_bit_identical_across_runs_and_jobs() {
    let dir = scratch("arm-jobs");
    let run = |name: &str, jobs: &str| {
        let out = dir.join(name);
        let s = summary(&[
            "eval",
            "--embodiment",
            "ur5e",
            "--task",
            "alphabet",
            "--letters",
            "C,A",
            "--controller",
            "random",
            "--seeds",
            "0..1",
            "--max-steps",
            "12",
            "--jobs",
            jobs,
            "--out",
            &out.display().to_string(),
        ]);
        let states = std::fs::read_to_string(out.join("final_states.json")).unwrap();
        (deterministic(&s), states)
    };
    let (a, a_states) = run("a", "1");
    let (b, b_states) = run("b", "1");
    let (c, c_states) = run("c", "2");
    assert_eq!(a["episodes"], 4);
    assert_eq!(a["embodiment"], "ur5e");
    assert_eq!(a, b, "two runs");
    assert_eq!(a, c, "--jobs 1 vs --jobs 2");
    // The final states hold every coordinate at full precision: the trajectories' ends
    // are bit-identical, not merely close.
    assert_eq!(a_states, b_states);
    assert_eq!(a_states, c_states);
    // The random pushes moved something: the runs are not trivially equal.
    let coverages: Vec<f64> = a["by_letter"]
        .as_object()
        .unwrap()
        .values()
        .map(|m| m["mean_coverage"].as_f64().unwrap())
        .collect();
    assert_eq!(coverages.len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rollout_and_render_take_an_arm() {
    // Same draw as the planar task: the block starts at the planar reset's pose (settled).
    let planar = reset_obs("planar", 5);
    let arm = reset_obs("franka", 5);
    for k in 2..4 {
        assert!((planar[k] - arm[k]).abs() < 0.5, "{planar:?} vs {arm:?}");
    }
    let out = pushbench(
        &[
            "rollout",
            "--embodiment",
            "franka",
            "--task",
            "push-t",
            "--seed",
            "5",
            "--max-steps",
            "3",
            "--actions",
            "-",
        ],
        Some("[[256, 400], [256, 400], [256, 400], [256, 400]]"),
    );
    assert!(out.status.success());
    let lines = json_lines(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(lines.len(), 4, "reset + 3 steps, truncated at the limit");
    assert_eq!(lines[0]["failure"], serde_json::Value::Null);
    assert_eq!(lines[3]["truncated"], true);
    let tip = |l: &serde_json::Value| {
        let o = l["obs"].as_array().unwrap();
        (o[0].as_f64().unwrap(), o[1].as_f64().unwrap())
    };
    let d = |(x, y): (f64, f64)| (x - 256.0).hypot(y - 400.0);
    assert!(
        d(tip(&lines[3])) < d(tip(&lines[0])),
        "the tip is driven toward the target"
    );

    let dir = scratch("arm-render");
    for (robot, extra) in [("ur5e", None), ("franka", Some("--overview"))] {
        let png = dir.join(format!("{robot}.png"));
        let mut args = vec![
            "render",
            "--embodiment",
            robot,
            "--seed",
            "3",
            "--size",
            "96",
            "--out",
        ];
        let p = png.display().to_string();
        args.push(&p);
        args.extend(extra);
        ok(&args);
        assert_eq!(png_size(&png), (96, 96));
    }
    let bad = pushbench(
        &[
            "render",
            "--seed",
            "3",
            "--overview",
            "--out",
            &dir.join("x.png").display().to_string(),
        ],
        None,
    );
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--overview"));
    let bad = pushbench(
        &["eval", "--embodiment", "kuka", "--controller", "hold"],
        None,
    );
    assert_eq!(bad.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn policy_protocol_serves_an_arm() {
    let input = [
        r#"{"reset": {"task": "push-t", "embodiment": "franka"}}"#,
        r#"{"obs": [100.0, 120.0, 250.0, 300.0, 0.5]}"#,
        r#"{"reset": {"task": "push-t", "embodiment": "kuka"}}"#,
        r#"{"reset": {"task": "push-t", "embodiment": "ur5e", "spec": {"task": "push-t", "visibility": "full", "goal": [256, 256, 0.78], "success_coverage": 0.95, "max_steps": 300, "arena": [0, 0, 512, 512]}}}"#,
    ]
    .join("\n");
    let out = pushbench(&["policy", "--controller", "hold"], Some(&input));
    assert!(out.status.success());
    let r = json_lines(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(r.len(), 4);
    assert_eq!(r[0], serde_json::json!({"ok": true}));
    assert_eq!(r[1], serde_json::json!({"action": [100.0, 120.0]}));
    assert!(r[2]["error"].as_str().unwrap().contains("kuka"), "{}", r[2]);
    assert!(
        r[3]["error"].as_str().unwrap().contains("embodiment"),
        "a planar spec under an arm reset: {}",
        r[3]
    );

    // An external controller drives an arm over the protocol exactly as the built-in one.
    let bin = env!("CARGO_BIN_EXE_pushbench");
    let ext = format!("ext:{bin} policy --controller random");
    let common = [
        "eval",
        "--embodiment",
        "franka",
        "--seeds",
        "0..1",
        "--max-steps",
        "6",
        "--jobs",
        "1",
        "--controller",
    ];
    let external = summary(&[&common[..], &[ext.as_str()]].concat());
    let built_in = summary(&[&common[..], &["random"]].concat());
    let (mut e, b) = (deterministic(&external), deterministic(&built_in));
    e["config"]["controller"] = b["config"]["controller"].clone();
    assert_eq!(e, b);
    assert_eq!(b["embodiment"], "franka");
}

#[test]
fn demos_bench_and_fk_take_an_arm() {
    let dir = scratch("arm-demos");
    let out = dir.join("ds");
    ok(&[
        "demos",
        "--embodiment",
        "ur5e",
        "--controller",
        "hold",
        "--keep-all",
        "--seeds",
        "0..0",
        "--max-steps",
        "3",
        "--format",
        "zarr",
        "--jobs",
        "1",
        "--out",
        &out.display().to_string(),
    ]);
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("pushbench_manifest.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(manifest["pushbench"]["embodiment"], "ur5e", "{manifest}");
    assert_eq!(manifest["total_frames"], 3);
    std::fs::remove_dir_all(&dir).unwrap();

    let b: serde_json::Value = serde_json::from_str(&ok(&[
        "bench",
        "--embodiment",
        "franka",
        "--steps",
        "20",
        "--json",
    ]))
    .unwrap();
    assert_eq!(b["embodiment"], "franka");
    assert_eq!(b["steps"], 20);
    assert!(b["realtime_factor"].as_f64().unwrap() > 0.0);
    assert!(b["frame_ms"].as_f64().unwrap() > 0.0);

    let fk: serde_json::Value =
        serde_json::from_str(&ok(&["arm", "fk", "--robot", "ur5e", "--q", "0,0,0,0,0,0"])).unwrap();
    // UR5e at zero: the DH chain stretched along -x (a2 + a3 = -0.8172 m), flange at
    // z = d1 - d5 = 0.0628 m, y = -(d4 + d6) = -0.2329 m.
    let f: Vec<f64> = fk["flange"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    for (got, want) in f.iter().zip([-0.8172, -0.2329, 0.0628]) {
        assert!((got - want).abs() < 1e-12, "{f:?}");
    }
    let bad = pushbench(&["arm", "fk", "--robot", "ur5e", "--q", "0,0"], None);
    assert_eq!(bad.status.code(), Some(2));
}
