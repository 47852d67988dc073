//! WebSocket integration tests: play, watch, record, and the session's defences.

mod common;

use std::time::Duration;

use common::*;
use futures_util::SinkExt;
use pushbench_control::{ObsKind, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

/// Push-T seed the `contact` controller solves quickly.
const SEED: u64 = 4;

/// The `contact` controller's episode on `seed`, run directly: (actions, final coverage).
fn direct_contact_run(seed: u64) -> (Vec<[f64; 2]>, f64, u32) {
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    env.reset(Some(seed));
    let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full).unwrap();
    let mut c = pushbench_control::registry::make("contact", ObsKind::State).unwrap();
    c.reset(&spec).unwrap();
    let mut actions = Vec::new();
    loop {
        let a = c.act(&Observation::State(env.obs())).unwrap();
        let s = env.step(a).unwrap();
        actions.push(a);
        if s.terminated || s.truncated || s.info.escaped {
            return (actions, env.coverage(), env.pushes());
        }
    }
}

/// Plays one Push-T episode of `seed` over the socket, a person whose hand is the `contact`
/// controller: pause, move the pointer to its action, resume, wait for the step. Returns
/// the frames (step 1 onwards) and the episode_end message.
async fn play_contact_episode(ws: &mut Ws, seed: u64) -> (Vec<Value>, Value) {
    ws_send(
        ws,
        &json!({"type": "configure", "mode": "play", "task": "push-t", "seed": seed}),
    )
    .await;
    let (scene, _) = ws_until(ws, "scene").await;
    assert_eq!(scene["scene"]["seed"], seed);
    let (f0, _) = ws_until(ws, "frame").await;
    assert_eq!(
        (f0["status"].as_str(), f0["step"].as_u64()),
        (Some("waiting"), Some(0))
    );
    let mut obs = obs_of(&f0["obs"]);
    // Nothing moves until the pointer reaches the pusher.
    ws_send(
        ws,
        &json!({"type": "pointer", "x": obs[0] + 100.0, "y": obs[1], "seq": 1}),
    )
    .await;
    let (t, _) = ws_until(ws, "target").await;
    assert_eq!(t["seq"], 1);
    ws_send(
        ws,
        &json!({"type": "pointer", "x": obs[0], "y": obs[1], "seq": 2}),
    )
    .await;
    let (f, _) = ws_until(ws, "frame").await;
    assert_eq!(
        (f["status"].as_str(), f["step"].as_u64()),
        (Some("running"), Some(0))
    );
    ws_send(ws, &json!({"type": "pause", "on": true})).await;
    let (f, _) = ws_until(ws, "frame").await;
    assert_eq!(f["status"], "paused");
    let env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full).unwrap();
    let mut hand = pushbench_control::registry::make("contact", ObsKind::State).unwrap();
    hand.reset(&spec).unwrap();
    let mut frames = Vec::new();
    let mut seq = 2;
    loop {
        let a = hand.act(&Observation::State(obs)).unwrap();
        seq += 1;
        ws_send(
            ws,
            &json!({"type": "pointer", "x": a[0], "y": a[1], "seq": seq}),
        )
        .await;
        ws_send(ws, &json!({"type": "pause", "on": false})).await;
        // The next stepped frame (skipping the resume echo), then pause again at once.
        let f = loop {
            let (f, _) = ws_until(ws, "frame").await;
            if f["action"].is_array() {
                break f;
            }
        };
        ws_send(ws, &json!({"type": "pause", "on": true})).await;
        assert_eq!(f["seq"], seq);
        obs = obs_of(&f["obs"]);
        let status = f["status"].as_str().unwrap().to_string();
        frames.push(f);
        if status != "running" {
            let (end, _) = ws_until(ws, "episode_end").await;
            return (frames, end);
        }
    }
}

#[test]
fn playing_with_the_pointer_is_the_real_world_at_10_hz() {
    let server = start("play", |_, _| {});
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        let (hello, _) = ws_until(&mut ws, "hello").await;
        assert!(hello["session"].as_u64().is_some());
        let (frames, end) = play_contact_episode(&mut ws, SEED).await;
        // Independent truth: the same controller run directly on the same seed.
        let (actions, coverage, pushes) = direct_contact_run(SEED);
        let played: Vec<[f64; 2]> = frames
            .iter()
            .map(|f| serde_json::from_value(f["action"].clone()).unwrap())
            .collect();
        assert_eq!(played, actions);
        assert_eq!(end["outcome"], "success");
        assert_eq!(end["steps"].as_u64(), Some(actions.len() as u64));
        assert_eq!(end["coverage"].as_f64(), Some(coverage));
        assert_eq!(end["pushes"].as_u64(), Some(u64::from(pushes)));
        // Every streamed state is the world's own, bit for bit.
        let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
        env.reset(Some(SEED));
        for (f, a) in frames.iter().zip(&actions) {
            env.step(*a).unwrap();
            assert_eq!(obs_of(&f["obs"]), env.obs());
            assert_eq!(f["coverage"].as_f64(), Some(env.coverage()));
        }
        assert_eq!(frames.last().unwrap()["status"], "success");
    });
}

#[test]
fn the_clock_runs_at_10_hz_once_the_pusher_is_grabbed() {
    let server = start("clock", |_, _| {});
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        ws_send(&mut ws, &json!({"type": "configure", "mode": "play", "task": "alphabet", "letter": "B", "seed": 1})).await;
        let (f0, _) = ws_until(&mut ws, "frame").await;
        let a = obs_of(&f0["obs"]);
        // Grab the pusher and hold still: the world steps by itself toward the pointer.
        ws_send(&mut ws, &json!({"type": "pointer", "x": a[0] + 10.0, "y": a[1], "seq": 1})).await;
        let t0 = std::time::Instant::now();
        let mut last = 0;
        while last < 5 {
            let (f, _) = ws_until(&mut ws, "frame").await;
            last = f["step"].as_u64().unwrap();
        }
        // 5 steps take at least 4 periods (the first comes one period after the grab).
        assert!(t0.elapsed() >= Duration::from_millis(400), "{:?}", t0.elapsed());
        // The pusher moves toward the held target with the world's PD lag (not a jump).
        let (f, _) = ws_until(&mut ws, "frame").await;
        let x = obs_of(&f["obs"])[0];
        assert!(x > a[0] && x < a[0] + 10.0, "{x} vs {}", a[0]);
    });
}

#[test]
fn pointer_targets_are_acknowledged_in_play_only_clamped_to_the_arena() {
    let server = start("targets", |_, _| {});
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        // Watch: a pointer is no action target, so nothing acknowledges it (the pong comes
        // with no target before it).
        ws_send(&mut ws, &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": 1, "controller": "hold"})).await;
        ws_until(&mut ws, "scene").await;
        ws_send(&mut ws, &json!({"type": "pointer", "x": 100.0, "y": 100.0, "seq": 1})).await;
        ws_send(&mut ws, &json!({"type": "ping", "t": 1.0})).await;
        let (_, before) = ws_until(&mut ws, "pong").await;
        assert!(before.iter().all(|m| m["type"] != "target"), "{before:?}");
        // Play: every pointer message is acknowledged, in order, at the arena's edge when
        // off it, and the next step goes toward the acknowledged target.
        ws_send(&mut ws, &json!({"type": "configure", "mode": "play", "task": "push-t", "seed": 1})).await;
        let (f0, _) = ws_until(&mut ws, "frame").await;
        let a = obs_of(&f0["obs"]);
        ws_send(&mut ws, &json!({"type": "pointer", "x": -50.0, "y": 900.0, "seq": 2})).await;
        let (t, _) = ws_until(&mut ws, "target").await;
        assert_eq!((t["seq"].as_u64(), t["action"].clone()), (Some(2), json!([0.0, 512.0])));
        ws_send(&mut ws, &json!({"type": "pointer", "x": a[0], "y": a[1], "seq": 3})).await;
        let (t, _) = ws_until(&mut ws, "target").await;
        assert_eq!((t["seq"].as_u64(), t["action"].clone()), (Some(3), json!([a[0], a[1]])));
        let f = loop {
            let (f, _) = ws_until(&mut ws, "frame").await;
            if f["action"].is_array() {
                break f;
            }
        };
        assert_eq!((f["seq"].as_u64(), f["action"].clone()), (Some(3), json!([a[0], a[1]])));
    });
}

#[test]
fn recording_appends_across_sessions_in_every_format() {
    // The datasets outlive both servers (each removes its own scratch folder).
    let root = scratch("record-root");
    let server = start("record", |cfg, _| cfg.record_root = root.clone());
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        // A name that is a path is refused, and the session goes on.
        ws_send(
            &mut ws,
            &json!({"type": "record", "on": true, "dataset": "../x", "format": "lerobot"}),
        )
        .await;
        let (e, _) = ws_until(&mut ws, "error").await;
        assert!(
            e["message"].as_str().unwrap().contains("dataset name"),
            "{e}"
        );
        ws_send(
            &mut ws,
            &json!({"type": "record", "on": true, "dataset": "human", "format": "lerobot"}),
        )
        .await;
        let (r, _) = ws_until(&mut ws, "record").await;
        assert_eq!(
            (r["on"].as_bool(), r["episodes"].as_u64()),
            (Some(true), Some(0))
        );
        let (frames, end) = play_contact_episode(&mut ws, SEED).await;
        assert_eq!(end["recorded"], "writing");
        let (r, _) = ws_until(&mut ws, "record").await;
        assert_eq!(r["episodes"], 1, "{r}");
        assert_eq!(r["frames"].as_u64(), Some(frames.len() as u64));
        assert_eq!(r["entries"][0]["source"], "human");
        assert_eq!(r["entries"][0]["coverage"], end["coverage"]);
        // A second episode into the same dataset.
        play_contact_episode(&mut ws, SEED).await;
        let (r, _) = ws_until(&mut ws, "record").await;
        assert_eq!(r["episodes"], 2);
        ws.close(None).await.unwrap();
    });
    // Read the dataset back: LeRobot v3.0 from pushbench-demos' writer.
    let ds = root.join("human");
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(ds.join("meta/info.json")).unwrap()).unwrap();
    let (actions, _, _) = direct_contact_run(SEED);
    assert_eq!(info["codebase_version"], "v3.0");
    assert_eq!(info["total_episodes"], 2);
    assert_eq!(
        info["total_frames"].as_u64(),
        Some(2 * actions.len() as u64)
    );
    // The manifest (pushbench-demos' own account of what it wrote) lists both episodes.
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(ds.join("pushbench_manifest.json")).unwrap())
            .unwrap();
    for ep in manifest["episodes"].as_array().unwrap() {
        assert_eq!(ep["length"].as_u64(), Some(actions.len() as u64));
        assert_eq!(
            (ep["seed"].as_u64(), ep["success"].as_bool()),
            (Some(SEED), Some(true))
        );
    }
    assert!(
        ds.join("videos/observation.image/chunk-000/file-000.mp4")
            .is_file()
    );
    // A new server (a new session) appends to the same folder.
    drop(server);
    let server = start("record2", |cfg, _| cfg.record_root = root.clone());
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        // An existing dataset keeps its format.
        ws_send(&mut ws, &json!({"type": "record", "on": true, "dataset": "human", "format": "zarr"})).await;
        let (e, _) = ws_until(&mut ws, "error").await;
        assert!(e["message"].as_str().unwrap().contains("is lerobot"), "{e}");
        ws_send(&mut ws, &json!({"type": "record", "on": true, "dataset": "human", "format": "lerobot"})).await;
        let (r, _) = ws_until(&mut ws, "record").await;
        assert_eq!(r["episodes"], 2);
        play_contact_episode(&mut ws, SEED).await;
        let (r, _) = ws_until(&mut ws, "record").await;
        assert_eq!(r["episodes"], 3);
        // The other formats, through the same writers.
        for (name, format) in [("zarr_ds", "zarr"), ("v21_ds", "lerobot-v2.1")] {
            ws_send(&mut ws, &json!({"type": "record", "on": true, "dataset": name, "format": format})).await;
            ws_until(&mut ws, "record").await;
            play_contact_episode(&mut ws, SEED).await;
            let (r, _) = ws_until(&mut ws, "record").await;
            assert_eq!((r["episodes"].as_u64(), r["format"].as_str()), (Some(1), Some(format)));
        }
        // A failed episode is not recorded by default.
        ws_send(&mut ws, &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": 0, "controller": "hold", "speed": 10})).await;
        let (end, _) = ws_until(&mut ws, "episode_end").await;
        assert_eq!(end["recorded"], "not recorded: timeout");
    });
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("human/meta/info.json")).unwrap())
            .unwrap();
    assert_eq!(info["total_episodes"], 3);
    let ends = std::fs::read(root.join("zarr_ds/meta/episode_ends/0")).ok();
    assert!(ends.is_some() || root.join("zarr_ds/meta/episode_ends/.zarray").is_file());
    assert!(
        root.join("v21_ds/data/chunk-000/episode_000000.parquet")
            .is_file()
    );
    let names: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "leftovers: {names:?}"
    );
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn watch_runs_a_controller_live_and_shows_its_camera_for_vision() {
    let server = start("watch", |cfg, _| {
        cfg.ext_controllers = vec!["ext:python3 ../../examples/policy_example.py".into()];
    });
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        ws_send(&mut ws, &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": SEED, "controller": "contact", "speed": 10})).await;
        let (scene, _) = ws_until(&mut ws, "scene").await;
        assert_eq!(scene["settings"]["controller"], "contact");
        let (end, _) = ws_until(&mut ws, "episode_end").await;
        let (actions, coverage, _) = direct_contact_run(SEED);
        assert_eq!(end["outcome"], "success");
        assert_eq!((end["steps"].as_u64(), end["coverage"].as_f64()), (Some(actions.len() as u64), Some(coverage)));
        // Vision: each frame carries the 96×96 camera frame the controller saw.
        ws_send(&mut ws, &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": SEED, "controller": "contact", "obs": "vision", "speed": 10})).await;
        ws_until(&mut ws, "scene").await;
        let (f0, _) = ws_until(&mut ws, "frame").await;
        let reset_obs = obs_of(&f0["obs"]);
        let (f1, _) = ws_until(&mut ws, "frame").await;
        let url = f1["camera"].as_str().expect("a camera frame");
        let png = url.strip_prefix("data:image/png;base64,").unwrap();
        use base64::Engine;
        let bytes = base64::engine::general_purpose::STANDARD.decode(png).unwrap();
        let img = image::load_from_memory(&bytes).unwrap().to_rgb8();
        let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
        let (o, _) = env.reset(Some(SEED));
        assert_eq!(o, reset_obs);
        assert_eq!(img.as_raw(), &env.render(96, false).data);
        ws_send(&mut ws, &json!({"type": "pause", "on": true})).await;
        // An external controller only if the server was started with it.
        ws_send(&mut ws, &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": 0, "controller": "ext:sh -c 'touch /tmp/pwned'"})).await;
        let (e, _) = ws_until(&mut ws, "error").await;
        assert!(e["message"].as_str().unwrap().contains("not offered"), "{e}");
        ws_send(&mut ws, &json!({"type": "configure", "mode": "watch", "task": "push-t", "seed": 0, "controller": "ext:python3 ../../examples/policy_example.py", "speed": 10})).await;
        let mut stepped = 0;
        while stepped < 3 {
            let (f, _) = ws_until(&mut ws, "frame").await;
            if f["action"].is_array() {
                stepped += 1;
            }
        }
    });
}

#[test]
fn malformed_oversized_and_flooding_messages_get_error_frames_and_the_session_goes_on() {
    let server = start("abuse", |cfg, _| {
        cfg.limits.messages_per_s = 50.0;
        cfg.limits.burst = 100.0;
    });
    rt().block_on(async {
        let mut ws = ws_connect(server.addr).await;
        ws_until(&mut ws, "hello").await;
        let bad: Vec<String> = vec![
            "not json".into(),
            "{}".into(),
            "[1,2]".into(),
            r#"{"type":"teleport"}"#.into(),
            r#"{"type":"pointer","x":"a","y":1}"#.into(),
            r#"{"type":"pointer","x":1e999,"y":1}"#.into(),
            r#"{"type":"configure","mode":"play","task":"push-t","seed":-1}"#.into(),
            r#"{"type":"configure","mode":"play","task":"alphabet","letter":"ÄÖ","seed":1}"#.into(),
            r#"{"type":"configure","mode":"watch","task":"push-t","seed":1,"speed":0}"#.into(),
            r#"{"type":"speed","value":99}"#.into(),
            r#"{"type":"restart"}"#.into(),
            format!(r#"{{"type":"ping","t":1,"pad":"{}"}}"#, "x".repeat(20_000)),
        ];
        for b in &bad {
            ws_send_raw(&mut ws, b).await;
            let (e, _) = ws_until(&mut ws, "error").await;
            assert!(!e["message"].as_str().unwrap().is_empty(), "{b}");
        }
        ws.send(Message::Binary(vec![1, 2, 3].into()))
            .await
            .unwrap();
        let (e, _) = ws_until(&mut ws, "error").await;
        assert!(e["message"].as_str().unwrap().contains("binary"));
        ws_send(&mut ws, &json!({"type": "ping", "t": 42.0})).await;
        let (p, _) = ws_until(&mut ws, "pong").await;
        assert_eq!(p["t"], 42.0);
        // A flood: far more than the burst at once; the excess is dropped with an error.
        for i in 0..400 {
            ws_send(&mut ws, &json!({"type": "ping", "t": i})).await;
        }
        // Once the bucket has refilled the session answers again.
        tokio::time::sleep(Duration::from_millis(2500)).await;
        ws_send(&mut ws, &json!({"type": "ping", "t": -1.0})).await;
        let (mut pongs, mut rate_errors) = (0, 0);
        loop {
            let m = ws_next(&mut ws).await;
            match m["type"].as_str() {
                Some("pong") if m["t"] == -1.0 => break,
                Some("pong") => pongs += 1,
                Some("error") => {
                    assert!(m["message"].as_str().unwrap().contains("too many"), "{m}");
                    rate_errors += 1
                }
                _ => {}
            }
        }
        assert!(
            rate_errors >= 1 && pongs < 400,
            "{pongs} pongs, {rate_errors} errors"
        );
        // Past the transport's hard bound the socket is closed without buffering it.
        let huge = format!(r#"{{"type":"ping","t":1,"pad":"{}"}}"#, "x".repeat(2 << 20));
        let _ = ws.send(Message::Text(huge.into())).await;
        let closed = tokio::time::timeout(Duration::from_secs(30), async {
            loop {
                match futures_util::StreamExt::next(&mut ws).await {
                    None | Some(Err(_)) | Some(Ok(Message::Close(_))) => return true,
                    Some(Ok(_)) => {}
                }
            }
        })
        .await
        .unwrap_or(false);
        assert!(closed);
        // ...and the server serves the next client.
        let mut ws2 = ws_connect(server.addr).await;
        ws_until(&mut ws2, "hello").await;
    });
}

async fn ws_send_raw(ws: &mut Ws, text: &str) {
    ws.send(Message::Text(text.to_string().into()))
        .await
        .unwrap();
}

#[test]
fn closed_tabs_free_their_worlds_and_the_session_count_is_bounded() {
    let server = start("sessions", |cfg, _| cfg.limits.max_sessions = 3);
    rt().block_on(async {
        let mut socks = Vec::new();
        for _ in 0..3 {
            let mut ws = ws_connect(server.addr).await;
            ws_until(&mut ws, "hello").await;
            ws_send(&mut ws, &json!({"type": "configure", "mode": "play", "task": "alphabet", "letter": "Q", "seed": 2})).await;
            ws_until(&mut ws, "scene").await;
            socks.push(ws);
        }
        assert_eq!(server.state.sessions.active(), 3);
        // One more is refused with an error frame.
        let mut extra = ws_connect(server.addr).await;
        let m = ws_next(&mut extra).await;
        assert!(m["message"].as_str().unwrap().contains("full"), "{m}");
        // Tabs play independently: one's pointer does not move another's world.
        let (f0, _) = {
            let ws = &mut socks[0];
            ws_send(ws, &json!({"type": "restart"})).await;
            ws_until(ws, "scene").await;
            ws_until(ws, "frame").await
        };
        let a = obs_of(&f0["obs"]);
        ws_send(&mut socks[0], &json!({"type": "pointer", "x": a[0], "y": a[1], "seq": 1})).await;
        let (f, _) = ws_until(&mut socks[0], "frame").await;
        assert_eq!(f["status"], "running");
        ws_send(&mut socks[1], &json!({"type": "ping", "t": 1})).await;
        let (_, before) = ws_until(&mut socks[1], "pong").await;
        assert!(before.iter().all(|m| m["type"] != "frame" || m["status"] == "waiting"));
        // Closing them frees every world.
        for mut ws in socks {
            ws.close(None).await.unwrap();
        }
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while server.state.sessions.active() > 0 && std::time::Instant::now() < deadline {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        assert_eq!(server.state.sessions.active(), 0);
        let resp = get(server.addr, "/api/status");
        assert_eq!(resp.json()["sessions"], 0);
    });
}

#[test]
fn a_websocket_from_another_origin_is_refused() {
    let server = start("origin", |_, _| {});
    let key = "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==";
    let up = [
        "Upgrade: websocket",
        "Connection: Upgrade",
        "Sec-WebSocket-Version: 13",
        key,
    ];
    let with = |origin: &str| {
        let mut h: Vec<&str> = up.to_vec();
        h.push(origin);
        // `get_with` adds `Connection: close`; the upgrade header decides here.
        get_with_upgrade(server.addr, &h)
    };
    assert_eq!(with("Origin: http://evil.example"), 403);
    assert_eq!(with("Origin: null"), 403);
    assert_eq!(with(&format!("Origin: http://{}", server.addr)), 101);
}

fn get_with_upgrade(addr: std::net::SocketAddr, headers: &[&str]) -> u16 {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut req = format!("GET /ws HTTP/1.1\r\nHost: {addr}\r\n");
    for h in headers {
        req.push_str(h);
        req.push_str("\r\n");
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).unwrap();
    let mut buf = [0u8; 64];
    let n = s.read(&mut buf).unwrap();
    let line = String::from_utf8_lossy(&buf[..n]).into_owned();
    line.split(' ').nth(1).unwrap().parse().unwrap()
}
