//! `pushbench policy`: the JSON-lines protocol server, one reply per request.

mod common;

use base64::Engine;
use common::{json_lines, pushbench};

fn replies(args: &[&str], input: &str) -> Vec<serde_json::Value> {
    json_lines(pushbench(args, Some(input)))
}

#[test]
fn serves_resets_and_observations() {
    let input = [
        r#"{"reset": {"task": "push-t"}}"#,
        r#"{"obs": [100.0, 120.0, 250.0, 300.0, 0.5]}"#,
        r#"{"obs": [200.0, 220.0, 250.0, 300.0, 0.5]}"#,
        r#"{"reset": {"task": "alphabet", "letter": "B", "visibility": "blind"}}"#,
        r#"{"obs": [50.0, 60.0, 250.0, 300.0, 0.5]}"#,
    ]
    .join("\n");
    let r = replies(&["policy", "--controller", "hold"], &input);
    assert_eq!(r.len(), 5);
    assert_eq!(r[0], serde_json::json!({"ok": true}));
    assert_eq!(r[1], serde_json::json!({"action": [100.0, 120.0]}));
    assert_eq!(
        r[2],
        serde_json::json!({"action": [100.0, 120.0]}),
        "hold keeps the first position"
    );
    assert_eq!(r[3], serde_json::json!({"ok": true}));
    assert_eq!(
        r[4],
        serde_json::json!({"action": [50.0, 60.0]}),
        "reset starts a new episode"
    );
}

#[test]
fn reset_takes_a_full_spec() {
    let spec = pushbench(
        &[
            "spec",
            "--task",
            "alphabet",
            "--letter",
            "Q",
            "--visibility",
            "shape",
        ],
        None,
    );
    let spec = String::from_utf8(spec.stdout).unwrap();
    let input = format!(
        "{{\"reset\": {{\"task\": \"alphabet\", \"letter\": \"Q\", \"spec\": {}}}}}\n",
        spec.trim()
    );
    assert_eq!(
        replies(&["policy", "--controller", "random"], &input),
        [serde_json::json!({"ok": true})]
    );
}

#[test]
fn malformed_lines_get_errors_and_the_server_keeps_serving() {
    let input = [
        r#"{"obs": [1, 2, 3, 4, 5]}"#,
        "not json",
        "",
        "[1, 2]",
        r#"{"obs": [1, 2, 3]}"#,
        r#"{"obs": [1, 2, 3, 4, 5], "extra": 1}"#,
        r#"{"reset": {"task": "push-t", "letter": "B"}}"#,
        r#"{"reset": {"task": "alphabet", "letter": "b"}}"#,
        r#"{"reset": {"task": "chess"}}"#,
        r#"{"pixels": "not base64!"}"#,
        r#"{"reset": {"task": "push-t"}}"#,
        r#"{"pixels": "aGVsbG8="}"#,
        r#"{"obs": [1, 2, 3, 4, 5]}"#,
    ]
    .join("\n");
    let r = replies(&["policy", "--controller", "hold"], &input);
    assert_eq!(r.len(), 12, "one reply per non-blank line: {r:?}");
    let errors: Vec<&str> = r.iter().filter_map(|v| v["error"].as_str()).collect();
    assert_eq!(errors.len(), 10, "{r:?}");
    assert!(errors[0].contains("send a reset first"), "{}", errors[0]);
    assert!(errors[1].starts_with("not JSON"), "{}", errors[1]);
    assert!(errors[3].contains("5 finite numbers"), "{}", errors[3]);
    assert!(errors[6].contains("capitals A to Z"), "{}", errors[6]);
    assert!(errors[7].contains("unknown task"), "{}", errors[7]);
    assert_eq!(r[9], serde_json::json!({"ok": true}));
    assert!(r[10]["error"].as_str().unwrap().contains("not a PNG"));
    assert_eq!(r[11], serde_json::json!({"action": [1.0, 2.0]}));
}

#[test]
fn vision_takes_base64_png_frames() {
    // A 16x16 white frame with the blue pusher drawn at pixels 4..8: hold finds it.
    let mut img = image::RgbImage::from_pixel(16, 16, image::Rgb([255, 255, 255]));
    for y in 4..8 {
        for x in 4..8 {
            img.put_pixel(x, y, image::Rgb([65, 105, 225]));
        }
    }
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let b64 = base64::engine::general_purpose::STANDARD.encode(&png);
    let input = format!(
        "{{\"reset\": {{\"task\": \"push-t\"}}}}\n{{\"pixels\": \"{b64}\"}}\n{{\"obs\": [1, 2, 3, 4, 5]}}\n"
    );
    let r = replies(
        &["policy", "--controller", "hold", "--obs", "vision"],
        &input,
    );
    assert_eq!(r[0], serde_json::json!({"ok": true}));
    assert_eq!(
        r[1],
        serde_json::json!({"action": [192.0, 192.0]}),
        "centre 6 px of 16 = 192 of 512"
    );
    assert!(
        r[2]["error"].as_str().unwrap().contains("send pixels"),
        "{:?}",
        r[2]
    );
}

#[test]
fn end_of_input_exits_cleanly_and_bad_names_fail_at_start() {
    assert!(replies(&["policy", "--controller", "hold"], "").is_empty());
    let out = pushbench(&["policy", "--controller", "nope"], Some(""));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown controller"));
}

/// The server's replies to raw `input` bytes (it must exit 0 within 10 minutes).
fn replies_to_bytes(args: &[&str], input: &[u8]) -> Vec<serde_json::Value> {
    json_lines(common::pushbench_timed(
        args,
        input,
        std::time::Duration::from_secs(600),
    ))
}

#[test]
fn non_utf8_and_over_long_lines_get_errors_and_the_server_keeps_serving() {
    let mut input = Vec::new();
    input.extend_from_slice(b"{\"reset\": {\"task\": \"push-t\"}}\n");
    input.extend_from_slice(b"{\"obs\": [1, 2, 3, 4, \xff\xfe]}\n");
    // One byte over the 16 MiB cap (the external-controller side's), then a valid request.
    input.extend(std::iter::repeat_n(b' ', 16 * 1024 * 1024 + 1));
    input.push(b'\n');
    // Exactly at the cap: whitespace around a request is still a request.
    let obs = b"{\"obs\": [7, 8, 3, 4, 5]}";
    input.extend_from_slice(obs);
    input.extend(std::iter::repeat_n(b' ', 16 * 1024 * 1024 - obs.len()));
    input.push(b'\n');
    input.extend_from_slice(b"\x80\n");
    input.extend_from_slice(b"{\"obs\": [1, 2, 3, 4, 5]}\n");
    let r = replies_to_bytes(&["policy", "--controller", "hold"], &input);
    assert_eq!(r.len(), 6, "{r:?}");
    assert_eq!(r[0], serde_json::json!({"ok": true}));
    assert!(
        r[1]["error"].as_str().unwrap().contains("not UTF-8"),
        "{:?}",
        r[1]
    );
    assert!(
        r[2]["error"]
            .as_str()
            .unwrap()
            .contains("longer than 16777216 bytes"),
        "{:?}",
        r[2]
    );
    assert_eq!(r[3], serde_json::json!({"action": [7.0, 8.0]}));
    assert!(
        r[4]["error"].as_str().unwrap().contains("not UTF-8"),
        "{:?}",
        r[4]
    );
    assert_eq!(
        r[5],
        serde_json::json!({"action": [7.0, 8.0]}),
        "same episode"
    );
}

/// The spec `pushbench spec ARGS` prints, parsed.
fn spec_of(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["spec"];
    a.extend_from_slice(args);
    serde_json::from_str(&common::ok(&a)).unwrap()
}

fn reset_with(
    task: &str,
    letter: Option<&str>,
    vis: Option<&str>,
    spec: &serde_json::Value,
) -> String {
    let mut r = serde_json::json!({"task": task, "spec": spec});
    if let Some(l) = letter {
        r["letter"] = l.into();
    }
    if let Some(v) = vis {
        r["visibility"] = v.into();
    }
    serde_json::json!({ "reset": r }).to_string()
}

#[test]
fn a_reset_whose_spec_contradicts_it_is_an_error() {
    let t = spec_of(&["--task", "push-t"]);
    let b = spec_of(&[
        "--task",
        "alphabet",
        "--letter",
        "B",
        "--visibility",
        "shape",
    ]);
    let input = [
        reset_with("alphabet", Some("B"), None, &t),
        reset_with("push-t", None, None, &b),
        reset_with("alphabet", Some("C"), None, &b),
        reset_with("alphabet", Some("B"), Some("full"), &b),
        reset_with("alphabet", Some("B"), Some("shape"), &b),
        reset_with("push-t", None, Some("full"), &t),
    ]
    .join("\n");
    let r = replies(&["policy", "--controller", "hold"], &input);
    let expected = [
        "task \"alphabet\" but its spec is for \"push-t\"",
        "but its spec is for \"alphabet\"",
        "letter Some(\"C\") but its spec is for Some(\"B\")",
        "visibility full but its spec is redacted to shape",
    ];
    for (reply, want) in r.iter().zip(expected) {
        let e = reply["error"].as_str().unwrap_or_else(|| panic!("{reply}"));
        assert!(e.contains(want), "{e}");
    }
    assert_eq!(r[4], serde_json::json!({"ok": true}));
    assert_eq!(r[5], serde_json::json!({"ok": true}));
}

#[test]
fn invalid_specs_are_refused_before_any_controller_or_chipmunk_call() {
    // Issue 15: through `pushbench policy --controller mpc`, `dt = 0` or huge PD gains
    // aborted the server (Chipmunk's cpAssertHard: "Body's velocity is invalid"), and a
    // piece of three equal points made the planner panic after the reset had answered ok.
    let good = spec_of(&["--task", "push-t"]);
    let mutate = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut s = good.clone();
        f(&mut s);
        reset_with("push-t", None, None, &s)
    };
    let obs = r#"{"obs": [100.0, 120.0, 250.0, 300.0, 0.5]}"#.to_string();
    let bad = [
        (mutate(&|s| s["dt"] = 0.0.into()), "dt"),
        (
            mutate(&|s| s["pd_gains"] = serde_json::json!([1e308, 1e308])),
            "pd_gains",
        ),
        (
            mutate(&|s| s["shape"]["pieces"][0] = serde_json::json!([[1, 1], [1, 1], [1, 1]])),
            "shape.pieces[0]",
        ),
        (mutate(&|s| s["mass"] = (-1.0).into()), "mass"),
        (mutate(&|s| s["moment"] = 0.0.into()), "moment"),
        (mutate(&|s| s["substeps"] = 0.into()), "substeps"),
        (
            mutate(&|s| s["pusher_radius"] = 0.0.into()),
            "pusher_radius",
        ),
        (
            mutate(&|s| s["shape"]["pieces"][1] = serde_json::json!([[0, 0], [10, 0], [20, 0]])),
            "shape.pieces[1]",
        ),
    ];
    for controller in ["mpc", "dubins", "contact"] {
        let mut input = vec![reset_with("push-t", None, None, &good), obs.clone()];
        for (line, _) in &bad {
            input.extend([line.clone(), obs.clone(), obs.clone()]);
        }
        let r = replies(&["policy", "--controller", controller], &input.join("\n"));
        assert_eq!(r.len(), 2 + 3 * bad.len(), "{controller}: {r:?}");
        assert_eq!(r[0], serde_json::json!({"ok": true}));
        assert!(r[1]["action"].is_array(), "{controller}: {:?}", r[1]);
        for (k, (_, field)) in bad.iter().enumerate() {
            let e = r[2 + 3 * k]["error"]
                .as_str()
                .unwrap_or_else(|| panic!("{controller} {field}: {:?}", r[2 + 3 * k]));
            assert!(
                e.contains(&format!("invalid task spec: {field}")),
                "{controller}: {e}"
            );
            for i in [3 + 3 * k, 4 + 3 * k] {
                let e = r[i]["error"]
                    .as_str()
                    .unwrap_or_else(|| panic!("{controller} {field}: {:?}", r[i]));
                assert!(e.contains("no episode"), "{controller} {field}: {e}");
            }
        }
    }
}

/// The actions `contact` answers to the same observations after `reset`.
fn contact_actions(reset: &str) -> Vec<serde_json::Value> {
    let obs = [
        r#"{"obs": [374.0, 84.0, 195.68, 230.25, 1.893]}"#,
        r#"{"obs": [300.0, 150.0, 195.68, 230.25, 1.893]}"#,
        r#"{"obs": [250.0, 200.0, 197.0, 231.0, 1.9]}"#,
    ];
    let input = std::iter::once(reset)
        .chain(obs)
        .collect::<Vec<_>>()
        .join("\n");
    let r = replies(&["policy", "--controller", "contact"], &input);
    assert_eq!(r[0], serde_json::json!({"ok": true}), "{reset}");
    r[1..].to_vec()
}

#[test]
fn a_reset_may_name_a_perturbed_world_whose_physics_the_built_spec_states() {
    let nominal = contact_actions(r#"{"reset": {"task": "push-t"}}"#);
    let perturbed =
        contact_actions(r#"{"reset": {"task": "push-t", "world": "perturbed", "seed": 3}}"#);
    assert_ne!(
        nominal, perturbed,
        "the drawn gains and mass properties reach the controller"
    );
    assert_eq!(
        nominal,
        contact_actions(r#"{"reset": {"task": "push-t", "world": "nominal", "seed": 3}}"#)
    );
    // `shape` states none of the drawn physics: the controller plans on the nominal world.
    assert_eq!(
        contact_actions(r#"{"reset": {"task": "push-t", "visibility": "shape"}}"#),
        contact_actions(
            r#"{"reset": {"task": "push-t", "visibility": "shape", "world": "perturbed", "seed": 3}}"#
        )
    );
    // One axis set on the nominal world.
    assert_ne!(
        nominal,
        contact_actions(r#"{"reset": {"task": "push-t", "perturb": "kp_factor=0.7", "seed": 0}}"#)
    );
}

#[test]
fn malformed_worlds_in_a_reset_get_errors_and_the_server_keeps_serving() {
    let spec = String::from_utf8(pushbench(&["spec"], None).stdout).unwrap();
    let input = [
        r#"{"reset": {"task": "push-t", "world": "mars", "seed": 1}}"#.to_string(),
        r#"{"reset": {"task": "push-t", "world": "perturbed"}}"#.to_string(),
        r#"{"reset": {"task": "push-t", "perturb": "kp_factor=2", "seed": 1}}"#.to_string(),
        r#"{"reset": {"task": "push-t", "world": "perturbed", "seed": -1}}"#.to_string(),
        r#"{"reset": {"task": "push-t", "world": "perturbed", "seed": 1, "embodiment": "franka"}}"#
            .to_string(),
        format!(
            r#"{{"reset": {{"task": "push-t", "world": "perturbed", "seed": 1, "spec": {}}}}}"#,
            spec.trim()
        ),
        r#"{"reset": {"task": "push-t", "world": "perturbed", "seed": 1}}"#.to_string(),
    ]
    .join("\n");
    let r = replies(&["policy", "--controller", "hold"], &input);
    let error = |i: usize| r[i]["error"].as_str().unwrap_or_default().to_string();
    assert!(error(0).contains("unknown world \"mars\""), "{}", r[0]);
    assert!(error(1).contains("needs the episode's seed"), "{}", r[1]);
    assert!(
        error(2).contains("kp_factor: 2 is out of range"),
        "{}",
        r[2]
    );
    assert!(!error(3).is_empty(), "{}", r[3]);
    assert!(error(4).contains("planar only"), "{}", r[4]);
    assert!(error(5).contains("without a spec"), "{}", r[5]);
    assert_eq!(r[6], serde_json::json!({"ok": true}));
}

#[test]
fn a_blind_spec_withholds_the_letter_and_a_reset_may_still_name_it() {
    let spec = String::from_utf8(
        pushbench(
            &[
                "spec",
                "--task",
                "alphabet",
                "--letter",
                "B",
                "--visibility",
                "blind",
            ],
            None,
        )
        .stdout,
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&spec).unwrap();
    assert!(
        v.get("letter").is_none() && !spec.contains("\"B\""),
        "{spec}"
    );
    let spec = spec.trim();
    let input = [
        format!(r#"{{"reset": {{"task": "alphabet", "visibility": "blind", "spec": {spec}}}}}"#),
        format!(r#"{{"reset": {{"task": "alphabet", "letter": "B", "spec": {spec}}}}}"#),
        r#"{"reset": {"task": "alphabet", "letter": "B", "visibility": "blind"}}"#.to_string(),
    ]
    .join("\n");
    let r = replies(&["policy", "--controller", "hold"], &input);
    assert!(
        r.iter().all(|x| x == &serde_json::json!({"ok": true})),
        "{r:?}"
    );
}
