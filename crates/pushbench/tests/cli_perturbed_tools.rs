//! `--world`/`--perturb` on `rollout` and `demos`, run as a user would: the same world and
//! channel as `eval`, the nominal output unchanged, bad values clear errors (exit 2).

mod common;

use common::{json_lines, ok, pushbench, scratch};
use serde_json::Value;

/// Twenty actions that walk the pusher from Push-T seed 3's start into its block.
fn actions(dir: &std::path::Path, prefix: &[[f64; 2]]) -> String {
    let mut a: Vec<[f64; 2]> = prefix.to_vec();
    a.extend((0..20).map(|i| [374.0 - 9.0 * f64::from(i), 84.0 + 7.5 * f64::from(i)]));
    let path = dir.join(format!("actions-{}.json", prefix.len()));
    std::fs::write(&path, serde_json::to_string(&a).unwrap()).unwrap();
    path.display().to_string()
}

fn rollout(extra: &[&str], actions: &str) -> Vec<Value> {
    let mut a = vec!["rollout", "--seed", "3", "--actions", actions];
    a.extend_from_slice(extra);
    json_lines(pushbench(&a, None))
}

fn fails(args: &[&str]) -> String {
    let out = pushbench(args, None);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {:?}", out.status);
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn the_nominal_rollout_is_unchanged() {
    let dir = scratch("rollout-nominal");
    let acts = actions(&dir, &[]);
    let plain = ok(&["rollout", "--seed", "3", "--actions", &acts]);
    let nominal = ok(&[
        "rollout",
        "--seed",
        "3",
        "--actions",
        &acts,
        "--world",
        "nominal",
    ]);
    assert_eq!(
        plain, nominal,
        "--world nominal is the default, bit for bit"
    );
    for line in plain.lines() {
        let v: Value = serde_json::from_str(line).unwrap();
        assert!(
            v.get("state").is_none() && v.get("perturbation").is_none(),
            "{line}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn latency_delays_the_actions_by_whole_steps_and_keeps_the_pusher_at_its_reset() {
    let dir = scratch("rollout-latency");
    let nominal = rollout(&[], &actions(&dir, &[]));
    let start = [
        nominal[0]["obs"][0].as_f64().unwrap(),
        nominal[0]["obs"][1].as_f64().unwrap(),
    ];
    for k in 1..=2usize {
        let delayed = rollout(
            &["--perturb", &format!("latency_steps={k}")],
            &actions(&dir, &[]),
        );
        // The world gets the reset position k times, then the actions: a nominal rollout of
        // exactly that is the independent truth.
        let truth = rollout(&[], &actions(&dir, &vec![start; k]));
        assert_eq!(delayed.len(), nominal.len());
        assert_eq!(delayed[0]["perturbation"]["latency_steps"], k);
        for (t, line) in delayed.iter().enumerate() {
            assert_eq!(line["state"], truth[t]["obs"], "k = {k}, step {t}");
            assert_eq!(line["obs"], line["state"], "no noise axis set");
            assert_eq!(line["coverage"], truth[t]["coverage"]);
            assert_eq!(line["pushes"], truth[t]["pushes"]);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn noise_reaches_the_observation_only_and_is_reproducible() {
    let dir = scratch("rollout-noise");
    let acts = actions(&dir, &[]);
    let nominal = rollout(&[], &acts);
    let noisy = rollout(&["--perturb", "obs_noise_px=1,obs_noise_deg=0.5"], &acts);
    assert_eq!(
        noisy,
        rollout(&["--perturb", "obs_noise_px=1,obs_noise_deg=0.5"], &acts)
    );
    for (t, line) in noisy.iter().enumerate() {
        assert_eq!(
            line["state"], nominal[t]["obs"],
            "the world stays the truth"
        );
        let (seen, truth) = (&line["obs"], &line["state"]);
        for i in 0..4 {
            let d = seen[i].as_f64().unwrap() - truth[i].as_f64().unwrap();
            assert!(d != 0.0 && d.abs() < 6.0, "step {t} value {i}: {d}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_perturbed_rollout_draws_the_world_eval_draws() {
    let dir = scratch("rollout-perturbed");
    let out = dir.join("run");
    ok(&[
        "eval",
        "--controller",
        "hold",
        "--seeds",
        "3",
        "--max-steps",
        "1",
        "--world",
        "perturbed",
        "--out",
        &out.display().to_string(),
        "--json",
    ]);
    let states: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("final_states.json")).unwrap())
            .unwrap();
    let lines = rollout(&["--world", "perturbed"], &actions(&dir, &[]));
    assert_eq!(
        lines[0]["perturbation"],
        states["episodes"][0]["perturbation"]
    );
    assert_eq!(lines[0]["perturbation"].as_object().unwrap().len(), 18);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rollout_refuses_bad_worlds() {
    let dir = scratch("rollout-bad");
    let acts = actions(&dir, &[]);
    let base = ["rollout", "--seed", "3", "--actions", &acts];
    let with = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        fails(&a)
    };
    assert!(with(&["--perturb", "kp_factor=2"]).contains("kp_factor: 2 is out of range"));
    assert!(with(&["--perturb", "latency_steps=0.5"]).contains("whole number"));
    assert!(with(&["--world", "mars"]).contains("mars"));
    let e = with(&["--world", "perturbed", "--embodiment", "franka"]);
    assert!(e.contains("planar only"), "{e}");
    let e = fails(&[
        "rollout",
        "--state",
        "300,300,200,200,0",
        "--actions",
        &acts,
        "--world",
        "perturbed",
    ]);
    assert!(e.contains("need --seed"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Reads a float32 `.npy` file's values.
fn npy_f32(path: &std::path::Path) -> Vec<f32> {
    let bytes = std::fs::read(path).unwrap();
    let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[10 + header..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

fn demos(out: &std::path::Path, extra: &[&str]) -> Value {
    let outs = out.display().to_string();
    let mut a = vec![
        "demos",
        "--controller",
        "hold",
        "--keep-all",
        "--seeds",
        "2..3",
        "--max-steps",
        "3",
        "--format",
        "zarr",
        "--jobs",
        "1",
        "--out",
        &outs,
    ];
    a.extend_from_slice(extra);
    ok(&a);
    serde_json::from_str(&std::fs::read_to_string(out.join("pushbench_manifest.json")).unwrap())
        .unwrap()
}

#[test]
fn demos_record_the_worlds_truth_and_its_perturbation() {
    let dir = scratch("demos-perturbed");
    let m = demos(
        &dir.join("p"),
        &["--world", "perturbed", "--perturb", "latency_steps=1"],
    );
    assert_eq!(m["pushbench"]["world"], "perturbed");
    assert_eq!(m["pushbench"]["perturb"], "latency_steps=1");
    let lines = rollout(
        &["--world", "perturbed", "--perturb", "latency_steps=1"],
        &actions(&dir, &[]),
    );
    let ep = &m["episodes"][1];
    assert_eq!(ep["seed"], 3);
    assert_eq!(
        ep["perturbation"], lines[0]["perturbation"],
        "the draw eval and rollout make"
    );
    assert_ne!(
        m["episodes"][0]["perturbation"], ep["perturbation"],
        "one world per seed"
    );
    // The recorded observations are the world's true states, not the noisy ones.
    let obs = npy_f32(&dir.join("p/pushbench_reference/obs.npy"));
    let first = ep["dataset_from_index"].as_u64().unwrap() as usize * 5;
    let truth: Vec<f32> = (0..5)
        .map(|i| lines[0]["state"][i].as_f64().unwrap() as f32)
        .collect();
    let seen: Vec<f32> = (0..5)
        .map(|i| lines[0]["obs"][i].as_f64().unwrap() as f32)
        .collect();
    assert_eq!(obs[first..first + 5], truth[..]);
    assert_ne!(obs[first..first + 5], seen[..]);
    // The nominal dataset's metadata is as it was: no world, no perturbation.
    let plain = demos(&dir.join("n"), &[]);
    let nominal = demos(&dir.join("w"), &["--world", "nominal"]);
    assert_eq!(plain, nominal);
    assert!(plain["pushbench"].get("world").is_none());
    assert!(!plain.to_string().contains("perturbation"));
    let e = fails(&[
        "demos",
        "--out",
        &dir.join("x").display().to_string(),
        "--perturb",
        "moment_factor=9",
    ]);
    assert!(e.contains("moment_factor: 9 is out of range"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
