//! HTTP integration tests: the page, the guards, Browse's files and replays.

mod common;

use std::path::Path;

use common::*;
use pushbench_control::{ObsKind, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde_json::json;

/// Writes a run folder in `eval --out`'s layout for `controller` on Push-T seeds 0..=1,
/// from episodes run here directly (the truth a replay must reproduce).
fn write_run(dir: &Path, controller: &str, run_episodes: bool) {
    std::fs::create_dir_all(dir.join("videos")).unwrap();
    let mut csv =
        String::from("task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms\n");
    let mut finals = Vec::new();
    for seed in 0..=1u64 {
        let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
        env.reset(Some(seed));
        if run_episodes {
            let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full).unwrap();
            let mut c = pushbench_control::registry::make(controller, ObsKind::State).unwrap();
            c.reset(&spec).unwrap();
            loop {
                let s = env
                    .step(c.act(&Observation::State(env.obs())).unwrap())
                    .unwrap();
                if s.terminated || s.truncated || s.info.escaped {
                    break;
                }
            }
        }
        let success = env.coverage() > 0.95;
        csv += &format!(
            "push-t,,{seed},{success},{},{},{},{},1.000\n",
            env.steps(),
            env.pushes(),
            env.coverage(),
            if success { "" } else { "timeout" }
        );
        finals.push(json!({"letter": null, "seed": seed, "state": env.obs(), "goal": env.goal()}));
    }
    std::fs::write(dir.join("episodes.csv"), csv).unwrap();
    std::fs::write(
        dir.join("final_states.json"),
        json!({"task": "push-t", "random_goal": false, "episodes": finals}).to_string(),
    )
    .unwrap();
    let summary = json!({
        "episodes": 2, "success_rate": 0.0, "mean_steps": null, "mean_steps_all": 300.0,
        "mean_pushes": null, "mean_coverage": 0.1, "by_letter": {}, "successes": 0,
        "failures": {"timeout": 2},
        "config": {"task": "push-t", "letters": [], "seeds": "0..1", "controller": controller,
                   "obs": "state", "visibility": "full", "camera_size_px": 96,
                   "random_goal": false, "max_steps": 300, "jobs": 1},
        "wall_s": 0.1, "sim_steps": 600, "sim_steps_per_s": 6000.0
    });
    std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    image::RgbImage::from_pixel(8, 8, image::Rgb([1, 2, 3]))
        .save(dir.join("tiles.png"))
        .unwrap();
    std::fs::write(dir.join("videos/push-t_seed001.gif"), b"GIF89a").unwrap();
}

#[test]
fn the_page_and_its_api_are_served_with_strict_headers() {
    let server = start("page", |cfg, _| {
        cfg.ext_controllers = vec!["ext:python3 p.py".into()]
    });
    let r = get(server.addr, "/");
    assert_eq!(r.status, 200);
    assert!(r.text().contains("<canvas id=\"arena\""));
    let csp = r.header("content-security-policy").unwrap();
    assert!(csp.contains("script-src 'self'") && csp.contains("frame-ancestors 'none'"));
    assert_eq!(r.header("x-content-type-options"), Some("nosniff"));
    assert_eq!(r.header("x-frame-options"), Some("DENY"));
    let js = get(server.addr, "/app.js");
    assert_eq!(js.status, 200);
    assert!(
        js.header("content-type")
            .unwrap()
            .starts_with("text/javascript")
    );
    assert!(js.text().contains("drawPlanar"));
    assert_eq!(get(server.addr, "/app.css").status, 200);
    let info = get(server.addr, "/api/info").json();
    let names: Vec<String> = serde_json::from_value(info["controllers"].clone()).unwrap();
    for n in pushbench_control::registry::names() {
        assert!(names.iter().any(|x| x == n));
    }
    assert!(names.iter().any(|x| x == "ext:python3 p.py"));
    assert_eq!(info["run"], false);
    assert_eq!(info["worlds"][0]["name"], "nominal");
    assert_eq!(info["embodiments"][1]["name"], "franka");
    assert_eq!(info["embodiments"][1]["available"], true);
    assert_eq!(get(server.addr, "/nope").status, 404);
    // Without --run, Browse says how to start it.
    let r = get(server.addr, "/api/run");
    assert_eq!(r.status, 404);
    assert!(r.json()["error"].as_str().unwrap().contains("--run"));
}

#[test]
fn foreign_hosts_cross_site_requests_and_other_methods_are_refused() {
    let server = start("guards", |_, _| {});
    let a = server.addr;
    let port = a.port();
    // DNS rebinding: a page served as evil.example resolving to 127.0.0.1.
    assert_eq!(
        get_with(a, "/api/info", Some(&format!("evil.example:{port}")), &[]).status,
        421
    );
    assert_eq!(
        get_with(a, "/api/info", Some("127.0.0.1:1"), &[]).status,
        421
    );
    assert_ne!(get_with(a, "/api/info", None, &[]).status, 200);
    assert_eq!(
        get_with(a, "/api/info", Some(&format!("localhost:{port}")), &[]).status,
        200
    );
    // Another site's script may not read the API or make the server work.
    let host = a.to_string();
    let cross = ["Sec-Fetch-Site: cross-site", "Sec-Fetch-Mode: cors"];
    assert_eq!(get_with(a, "/api/info", Some(&host), &cross).status, 403);
    assert_eq!(
        get_with(a, "/api/run/replay?seed=0", Some(&host), &cross).status,
        403
    );
    // A link to the page from elsewhere still opens it.
    let nav = ["Sec-Fetch-Site: cross-site", "Sec-Fetch-Mode: navigate"];
    assert_eq!(get_with(a, "/", Some(&host), &nav).status, 200);
    assert_eq!(
        get_with(a, "/", Some(&host), &["Sec-Fetch-Site: same-origin"]).status,
        200
    );
    // Only GET.
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(a).unwrap();
    write!(
        s,
        "POST /api/info HTTP/1.1\r\nHost: {a}\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{{}}"
    )
    .unwrap();
    let mut out = String::new();
    s.read_to_string(&mut out).unwrap();
    assert!(out.starts_with("HTTP/1.1 405"), "{out}");
}

#[test]
fn browse_serves_only_files_under_the_run_folder() {
    let server = start("files", |cfg, dir| {
        let run = dir.join("run");
        write_run(&run, "hold", false);
        std::fs::write(dir.join("secret.txt"), "top secret").unwrap();
        std::os::unix::fs::symlink(dir.join("secret.txt"), run.join("leak.txt")).unwrap();
        std::os::unix::fs::symlink(dir, run.join("parent")).unwrap();
        std::os::unix::fs::symlink(run.join("summary.json"), run.join("alias.json")).unwrap();
        cfg.run_dir = Some(run);
    });
    let a = server.addr;
    let ok = get(a, "/run/files/tiles.png");
    assert_eq!(
        (ok.status, ok.header("content-type")),
        (200, Some("image/png"))
    );
    assert_eq!(&ok.body[1..4], b"PNG");
    assert_eq!(get(a, "/run/files/videos/push-t_seed001.gif").status, 200);
    assert_eq!(get(a, "/run/files/alias.json").status, 200);
    for bad in [
        "/run/files/../secret.txt",
        "/run/files/../../../../etc/passwd",
        "/run/files/%2e%2e/secret.txt",
        "/run/files/%2E%2E%2Fsecret.txt",
        "/run/files/videos/..%2f..%2fsecret.txt",
        "/run/files/%2fetc%2fpasswd",
        "/run/files/.%2fsummary.json",
        "/run/files/videos%5c..%5c..%5csecret.txt",
        "/run/files/tiles.png%00.txt",
        "/run/files/leak.txt",
        "/run/files/parent/secret.txt",
    ] {
        let r = get(a, bad);
        assert!(
            matches!(r.status, 400 | 403 | 404),
            "{bad}: {} {}",
            r.status,
            r.text()
        );
        assert!(
            !r.text().contains("top secret") && !r.text().contains("root:"),
            "{bad}"
        );
    }
    assert_eq!(get(a, "/run/files/leak.txt").status, 403);
    assert_eq!(get(a, "/run/files/videos").status, 404);
    assert_eq!(get(a, "/run/files/").status, 404);
    // The table lists failures first, with their GIF.
    let run = get(a, "/api/run").json();
    assert_eq!(run["episodes"].as_array().unwrap().len(), 2);
    assert_eq!(run["figures"][0], "tiles.png");
    let with_gif = run["episodes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["seed"] == 1)
        .unwrap();
    assert_eq!(with_gif["video"], "videos/push-t_seed001.gif");
}

#[test]
fn browse_replays_an_episode_exactly_as_the_run_ended() {
    let server = start("replay", |cfg, dir| {
        let run = dir.join("run");
        write_run(&run, "hold", true);
        cfg.run_dir = Some(run);
    });
    let a = server.addr;
    let t = get(a, "/api/run/replay?seed=1");
    assert_eq!(t.status, 200, "{}", t.text());
    let t = t.json();
    assert_eq!(t["matches_run"], true, "{}", t["mismatch"]);
    assert_eq!(t["outcome"], "timeout");
    let states = t["states"].as_array().unwrap();
    assert_eq!(states.len(), 301);
    assert_eq!(t["actions"].as_array().unwrap().len(), 300);
    assert_eq!(t["coverage"].as_array().unwrap().len(), 301);
    assert_eq!(t["video"], "videos/push-t_seed001.gif");
    // Independent truth: the reset state of seed 1.
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    let (o, _) = env.reset(Some(1));
    let first: Vec<f64> = serde_json::from_value(states[0].clone()).unwrap();
    assert_eq!(first, o.to_vec());
    assert_eq!(t["scene"]["seed"], 1);
    // The same request again comes from the cache, identical.
    assert_eq!(get(a, "/api/run/replay?seed=1").json(), t);
    assert_eq!(get(a, "/api/run/replay?seed=7").status, 404);
    assert_eq!(get(a, "/api/run/replay?seed=x").status, 400);
    assert_eq!(get(a, "/api/run/replay?seed=1&letter=BB").status, 400);
    assert_eq!(get(a, "/api/run/replay?seed=1&letter=B").status, 404);
}

#[test]
fn a_run_folder_never_starts_a_command_of_its_own() {
    let marker = scratch("ext-marker").join("ran");
    let controller = format!("ext:touch {}", marker.display());
    let server = start("ext-run", |cfg, dir| {
        let run = dir.join("run");
        write_run(&run, "hold", false);
        let p = run.join("summary.json");
        let text = std::fs::read_to_string(&p)
            .unwrap()
            .replace("\"hold\"", &format!("{controller:?}"));
        std::fs::write(p, text).unwrap();
        cfg.run_dir = Some(run);
    });
    let r = get(server.addr, "/api/run/replay?seed=0");
    assert_eq!(r.status, 422);
    assert!(r.json()["error"].as_str().unwrap().contains("--controller"));
    assert!(!marker.exists());
    assert_eq!(get(server.addr, "/api/run").json()["replayable"], false);
}

#[test]
fn a_folder_that_is_not_a_run_is_refused_at_start() {
    let dir = scratch("notrun");
    let cfg = pushbench_serve::ServeConfig {
        port: 0,
        run_dir: Some(dir.clone()),
        record_root: dir.join("rec"),
        ..Default::default()
    };
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let e = rt
        .block_on(pushbench_serve::BoundServer::bind(cfg))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("summary.json") && e.contains("eval --out"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
