//! The arms in the web app: Play and Watch sessions of a Franka and a UR5e over the
//! WebSocket (the harness's world and ending rules, the world's own frames), and Browse of
//! an arm's `eval --out` folder.

mod common;

use std::time::Duration;

use base64::Engine;
use common::*;
use pushbench_control::ObsKind;
use pushbench_harness::run_folder::{csv_text, final_states, rows};
use pushbench_harness::{
    Embodiment, EpisodeKey, EpisodeOptions, Failure, World, run_episode, step_world,
};
use pushbench_serve::view::{REPLAY_VIEW_PX, VIEW_PX};
use pushbench_sim::env::{EnvConfig, Task};
use serde_json::{Value, json};

/// Decodes a PNG data URL into (width, height, RGB bytes).
fn decode(url: &Value) -> (u32, u32, Vec<u8>) {
    let url = url.as_str().expect("a data URL");
    let b64 = url.strip_prefix("data:image/png;base64,").expect("a PNG");
    let png = base64::engine::general_purpose::STANDARD
        .decode(b64)
        .unwrap();
    let img = image::load_from_memory(&png).unwrap().to_rgb8();
    (img.width(), img.height(), img.into_raw())
}

/// The harness's world of `embodiment` for Push-T, reset with `seed`: the truth a session
/// must reproduce.
fn direct_world(embodiment: Embodiment, seed: u64) -> World {
    let mut w = World::new(embodiment, EnvConfig::benchmark(Task::PushT)).unwrap();
    w.reset(seed).unwrap();
    w
}

#[test]
fn playing_a_franka_steps_the_harness_world_and_streams_its_frames() {
    let server = start("arm-play", |_, _| {});
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        ws_until(&mut ws, "hello").await;
        ws_send(
            &mut ws,
            &json!({"type": "configure", "mode": "play", "task": "push-t", "seed": 0,
                    "embodiment": "franka"}),
        )
        .await;
        let (scene, _) = ws_until(&mut ws, "scene").await;
        let scene = &scene["scene"];
        assert_eq!(scene["embodiment"], "franka");
        assert_eq!(scene["spec"]["embodiment"], "franka");
        assert_eq!(scene["view"]["view_px"], VIEW_PX);
        assert_eq!(scene["view"]["camera_px"], 96);
        let mut truth = direct_world(Embodiment::Franka, 0);
        // The reset: the world's state, and the world's own frames of it.
        let (f0, _) = ws_until(&mut ws, "frame").await;
        assert_eq!(
            (f0["status"].as_str(), f0["step"].as_u64()),
            (Some("waiting"), Some(0))
        );
        let obs = obs_of(&f0["obs"]);
        assert_eq!(obs, truth.obs());
        let (w, h, view) = decode(&f0["view"]);
        assert_eq!((w, h), (VIEW_PX as u32, VIEW_PX as u32));
        assert_eq!(view, truth.figure_frame(VIEW_PX).data);
        let (w, h, camera) = decode(&f0["camera"]);
        assert_eq!((w, h), (96, 96));
        assert_eq!(camera, truth.observation_frame(96).data);
        // The pointer grabs the tip, then each step goes toward the pointer, as in the planar
        // task; paused between steps so each step's action is known.
        ws_send(
            &mut ws,
            &json!({"type": "pointer", "x": obs[0], "y": obs[1], "seq": 1}),
        )
        .await;
        let (f, _) = ws_until(&mut ws, "frame").await;
        assert_eq!(f["status"], "running");
        ws_send(&mut ws, &json!({"type": "pause", "on": true})).await;
        ws_until(&mut ws, "frame").await;
        let mut seq = 1;
        let mut last = Value::Null;
        for k in 0..6 {
            let target = [obs[0] + 15.0 * (k + 1) as f64, obs[1] + 10.0];
            seq += 1;
            ws_send(
                &mut ws,
                &json!({"type": "pointer", "x": target[0], "y": target[1], "seq": seq}),
            )
            .await;
            ws_send(&mut ws, &json!({"type": "pause", "on": false})).await;
            let f = loop {
                let (f, _) = ws_until(&mut ws, "frame").await;
                if f["action"].is_array() {
                    break f;
                }
            };
            ws_send(&mut ws, &json!({"type": "pause", "on": true})).await;
            let step = step_world(&mut truth, target).unwrap();
            assert_eq!(f["seq"], seq);
            assert_eq!(obs_of(&f["obs"]), step.obs, "step {k}");
            assert_eq!(f["coverage"].as_f64(), Some(step.info.coverage));
            last = f;
        }
        // The pause frame carries a view (pausing forces one): the world's frame now.
        let (paused, _) = ws_until(&mut ws, "frame").await;
        assert_eq!(paused["status"], "paused");
        assert_eq!(obs_of(&paused["obs"]), obs_of(&last["obs"]));
        assert_eq!(decode(&paused["view"]).2, truth.figure_frame(VIEW_PX).data);
        assert_eq!(server.state.sessions.active(), 1);
        // Closing the tab frees its world.
        ws.close(None).await.unwrap();
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while server.state.sessions.active() > 0 && std::time::Instant::now() < deadline {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        assert_eq!(server.state.sessions.active(), 0);
    });
}

#[test]
fn watching_a_ur5e_ends_where_the_harness_episode_ends() {
    // The harness's own episode: `hold` on a UR5e never succeeds on seed 0; the step limit
    // ends it (unless the world ends it first: the session must agree either way).
    let mut hold = pushbench_control::registry::make("hold", ObsKind::State).unwrap();
    let opts = EpisodeOptions {
        embodiment: Embodiment::Ur5e,
        ..EpisodeOptions::state()
    };
    let truth = run_episode(hold.as_mut(), EpisodeKey::new(Task::PushT, 0), &opts, None).unwrap();
    let root = scratch("arm-record");
    let server = start("arm-watch", |cfg, _| cfg.record_root = root.clone());
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        ws_until(&mut ws, "hello").await;
        // Recording on, every episode kept: the arm's episode goes into a dataset.
        ws_send(
            &mut ws,
            &json!({"type": "record", "on": true, "dataset": "arm", "format": "lerobot",
                    "keep": "all"}),
        )
        .await;
        ws_until(&mut ws, "record").await;
        // ×10 asked; an arm runs at ×2 at most (an arm step is ~12 ms of CPU).
        ws_send(
            &mut ws,
            &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": 0,
                    "embodiment": "ur5e", "controller": "hold", "speed": 10}),
        )
        .await;
        let (scene, _) = ws_until(&mut ws, "scene").await;
        assert_eq!(scene["settings"]["speed"], 2);
        assert_eq!(scene["scene"]["embodiment"], "ur5e");
        let (end, before) = ws_until(&mut ws, "episode_end").await;
        let frames: Vec<&Value> = before.iter().filter(|m| m["type"] == "frame").collect();
        let views = frames.iter().filter(|f| f["view"].is_string()).count();
        let last = frames.last().unwrap();
        assert_eq!(end["steps"].as_u64(), Some(u64::from(truth.steps)));
        let want = truth.failure.as_ref().map(Failure::describe);
        assert_eq!(end["detail"].as_str(), want.as_deref());
        assert_eq!(end["success"], truth.success);
        assert_eq!(end["coverage"].as_f64(), Some(truth.final_coverage));
        assert_eq!(obs_of(&last["obs"]), truth.final_state);
        // Frames arrive (at most one pair per frame message, and always with the ending
        // step), of the bounded sizes.
        assert!(
            views >= 2 && views <= frames.len(),
            "{views} views of {}",
            frames.len()
        );
        assert!(last["view"].is_string());
        assert_eq!(decode(&last["view"]).0, VIEW_PX as u32);
        assert_eq!(decode(&last["camera"]).0, 96);
        // The recording replayed the actions in the UR5e's world and ended as live.
        assert_eq!(end["recorded"], "writing");
        let (r, _) = ws_until(&mut ws, "record").await;
        assert_eq!(r["episodes"], 1, "{r}");
        assert_eq!(r["frames"].as_u64(), Some(u64::from(truth.steps)));
    });
    let sidecar = std::fs::read_to_string(root.join("arm/pushbench_recording.jsonl")).unwrap();
    let line: Value = serde_json::from_str(sidecar.lines().nth(1).unwrap()).unwrap();
    assert_eq!(line["embodiment"], "ur5e");
    assert_eq!(line["final_coverage"].as_f64(), Some(truth.final_coverage));
    let manifest: Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("arm/pushbench_manifest.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        manifest["episodes"][0]["length"].as_u64(),
        Some(u64::from(truth.steps))
    );
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn browse_replays_an_arm_run_with_the_worlds_frames() {
    // An `eval --out` folder of a Franka run of `hold` on seeds 0..=1, 20 steps each, written
    // with the harness's own writers from episodes run here.
    let max_steps = 20;
    let opts = EpisodeOptions {
        embodiment: Embodiment::Franka,
        max_steps: Some(max_steps),
        ..EpisodeOptions::state()
    };
    let results: Vec<_> = (0..=1)
        .map(|seed| {
            let mut c = pushbench_control::registry::make("hold", ObsKind::State).unwrap();
            run_episode(c.as_mut(), EpisodeKey::new(Task::PushT, seed), &opts, None).unwrap()
        })
        .collect();
    let server = start("arm-browse", |cfg, dir| {
        let run = dir.join("run");
        std::fs::create_dir_all(&run).unwrap();
        std::fs::write(
            run.join("episodes.csv"),
            csv_text(&rows("push-t", &results)),
        )
        .unwrap();
        let finals = final_states("push-t", false, &results);
        std::fs::write(
            run.join("final_states.json"),
            serde_json::to_string(&finals).unwrap(),
        )
        .unwrap();
        let summary = json!({
            "episodes": 2, "success_rate": 0.0, "mean_steps": null, "mean_steps_all": 20.0,
            "mean_pushes": null, "mean_coverage": 0.1, "by_letter": {}, "successes": 0,
            "failures": {"timeout": 2},
            "config": {"task": "push-t", "letters": [], "seeds": "0..1", "controller": "hold",
                       "obs": "state", "visibility": "full", "camera_size_px": 96,
                       "random_goal": false, "max_steps": max_steps, "jobs": 1},
            "wall_s": 0.1, "sim_steps": 40, "sim_steps_per_s": 400.0, "embodiment": "franka"
        });
        std::fs::write(run.join("summary.json"), summary.to_string()).unwrap();
        cfg.run_dir = Some(run);
    });
    let a = server.addr;
    let run = get(a, "/api/run").json();
    assert_eq!(run["summary"]["embodiment"], "franka");
    assert_eq!(run["episodes"].as_array().unwrap().len(), 2);
    let t = get(a, "/api/run/replay?seed=1");
    assert_eq!(t.status, 200, "{}", t.text());
    let t = t.json();
    assert_eq!(t["matches_run"], true, "{}", t["mismatch"]);
    assert_eq!(t["outcome"], "timeout");
    assert_eq!(t["scene"]["embodiment"], "franka");
    let states = t["states"].as_array().unwrap();
    assert_eq!(states.len(), max_steps as usize + 1);
    assert_eq!(obs_of(&states[max_steps as usize]), results[1].final_state);
    // The frames: every state of so short an episode, the world's overview camera.
    let frame_states: Vec<usize> = serde_json::from_value(t["frame_states"].clone()).unwrap();
    assert_eq!(frame_states, (0..=max_steps as usize).collect::<Vec<_>>());
    let frames = t["frames"].as_array().unwrap();
    assert_eq!(frames.len(), frame_states.len());
    let mut w = direct_world(Embodiment::Franka, 1);
    let (fw, fh, first) = decode(&frames[0]);
    assert_eq!((fw, fh), (REPLAY_VIEW_PX as u32, REPLAY_VIEW_PX as u32));
    assert_eq!(first, w.figure_frame(REPLAY_VIEW_PX).data);
    // The spec is the arm's.
    assert_eq!(t["scene"]["spec"]["embodiment"], "franka");
    assert!(t["scene"]["spec"]["camera"].is_object());
}
