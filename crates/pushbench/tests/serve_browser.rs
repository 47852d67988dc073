//! `pushbench serve` end to end in a real headless browser (Debian's `chromium`, installed
//! by `scripts/install-deps.sh`, driven over the DevTools protocol with chromiumoxide): the
//! page loads under its CSP, an episode is played with synthetic pointer moves (the hand is
//! the `contact` controller reading the state the page shows) until success, the shown
//! coverage is checked against what the server wrote, the recorded dataset is read back,
//! shortcuts and touch work, a vision controller is watched, an `eval --out` run is browsed
//! and every episode's replay is checked against the run, and a Franka is played (its frames
//! from the world's renderer drawn, the pointer mapped onto its table). Screenshots and the
//! measured pointer-to-drawn latencies (planar and Franka targets, steps, arm frames and an
//! arm frame's stages) go to `target/serve-e2e/`.

mod common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use chromiumoxide::browser::{Browser, BrowserConfig};
use chromiumoxide::cdp::browser_protocol::input::{
    DispatchTouchEventParams, DispatchTouchEventType, TouchPoint,
};
use chromiumoxide::layout::Point;
use chromiumoxide::page::{Page, ScreenshotParams};
use futures_util::StreamExt;
use pushbench_control::{ObsKind, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde_json::Value;

/// The Chromium the project installs (Debian's package).
const CHROMIUM: &str = "/usr/bin/chromium";
/// A Push-T start the `contact` controller finishes in a few pushes.
const SEED: u64 = 4;

/// Kills the server when the test ends, however it ends.
struct ServerProcess(Child);

impl Drop for ServerProcess {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start_server(run: &Path, rec: &Path) -> (ServerProcess, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pushbench"))
        .args(["serve", "--port", "0", "--run"])
        .arg(run)
        .arg("--record-root")
        .arg(rec)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("spawn pushbench serve");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no address in {line:?}"))
        .to_string();
    (ServerProcess(child), url)
}

async fn js(page: &Page, expr: &str) -> Value {
    let text: String = page
        .evaluate(format!("JSON.stringify({expr})"))
        .await
        .unwrap_or_else(|e| panic!("{expr}: {e}"))
        .into_value()
        .unwrap_or_else(|e| panic!("{expr}: {e}"));
    serde_json::from_str(&text).unwrap()
}

async fn wait_for(page: &Page, cond: &str, what: &str) -> Value {
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let v = js(
            page,
            &format!(
                "(() => {{ try {{ return ({cond}) || null; }} catch (e) {{ return null; }} }})()"
            ),
        )
        .await;
        if !v.is_null() && v != Value::Bool(false) {
            return v;
        }
        assert!(Instant::now() < deadline, "timed out waiting for {what}");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}

/// Screen point (CSS px) of world point `p` on canvas `id`.
async fn screen_of(page: &Page, id: &str, p: [f64; 2]) -> Point {
    let r = js(page, &format!("(() => {{ const r = document.getElementById('{id}').getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; }})()")).await;
    let r: [f64; 4] = serde_json::from_value(r).unwrap();
    Point::new(r[0] + p[0] / 512.0 * r[2], r[1] + p[1] / 512.0 * r[3])
}

/// Runs the picker assignments `before`, then picks seed [`SEED`] (its change event starts
/// the episode with every picker's value).
async fn pick_seed(page: &Page, before: &str) {
    js(page, &format!("(() => {{ {before} const s = document.getElementById('seed'); s.value = '{SEED}'; s.dispatchEvent(new Event('change')); return 1; }})()")).await;
}

async fn click(page: &Page, selector: &str) {
    page.find_element(selector)
        .await
        .unwrap_or_else(|e| panic!("{selector}: {e}"))
        .click()
        .await
        .unwrap();
}

fn obs(v: &Value) -> [f64; 5] {
    serde_json::from_value(v.clone()).unwrap()
}

fn out_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/serve-e2e");
    std::fs::create_dir_all(&d).unwrap();
    d
}

async fn screenshot(page: &Page, name: &str) {
    let path = out_dir().join(name);
    page.save_screenshot(ScreenshotParams::builder().build(), &path)
        .await
        .unwrap();
    println!("screenshot: {}", path.display());
}

fn percentile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn read_parquet_actions(path: &Path) -> Vec<[f32; 2]> {
    use arrow_array::{Array, FixedSizeListArray, Float32Array, ListArray};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let reader = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(path).unwrap())
        .unwrap()
        .build()
        .unwrap();
    let mut out = Vec::new();
    for batch in reader {
        let batch = batch.unwrap();
        let col = batch.column_by_name("action").unwrap();
        let values = match col.as_any().downcast_ref::<FixedSizeListArray>() {
            Some(l) => l.values().clone(),
            None => col
                .as_any()
                .downcast_ref::<ListArray>()
                .unwrap()
                .values()
                .clone(),
        };
        let v = values.as_any().downcast_ref::<Float32Array>().unwrap();
        out.extend(v.values().chunks(2).map(|c| [c[0], c[1]]));
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn play_record_watch_and_browse_in_a_real_browser() {
    if !Path::new(CHROMIUM).exists() {
        eprintln!(
            "SKIPPED play_record_watch_and_browse_in_a_real_browser: {CHROMIUM} is missing \
             (run scripts/install-deps.sh: it installs Debian's chromium)"
        );
        return;
    }
    let dir = common::scratch("serve-e2e");
    let run = dir.join("run");
    let rec = dir.join("rec");
    // A real run folder: contact on Push-T with a short step limit, so some episodes fail.
    common::ok(&[
        "eval",
        "--seeds",
        "0..5",
        "--max-steps",
        "30",
        "--jobs",
        "1",
        "--video",
        "failures",
        "--video-size",
        "96",
        "--out",
        run.to_str().unwrap(),
    ]);
    let (_server, url) = start_server(&run, &rec);

    let profile = dir.join("chromium-profile");
    let config = BrowserConfig::builder()
        .chrome_executable(CHROMIUM)
        .no_sandbox()
        .user_data_dir(&profile)
        .window_size(1300, 1000)
        .viewport(None)
        .args([
            "disable-gpu",
            "disable-quic",
            "no-first-run",
            "disable-background-networking",
            "disable-component-update",
            "disable-sync",
        ])
        .build()
        .unwrap();
    let (mut browser, mut handler) = Browser::launch(config).await.expect("launch chromium");
    let events = tokio::spawn(async move { while handler.next().await.is_some() {} });
    let page = browser.new_page(url.as_str()).await.unwrap();
    wait_for(
        &page,
        "window.__pb && __pb.ready && __pb.frame",
        "the page to connect",
    )
    .await;

    // ---------- Play: a person whose hand is the contact controller ----------
    pick_seed(&page, "document.getElementById('rec-name').value = 'e2e';").await;
    wait_for(
        &page,
        &format!("__pb.scene.seed === {SEED} && __pb.frame.status === 'waiting'"),
        "the seed",
    )
    .await;
    click(&page, "#rec-on").await;
    wait_for(
        &page,
        "__pb.record && __pb.record.on && __pb.record.dataset === 'e2e'",
        "recording on",
    )
    .await;
    let f0 = js(&page, "__pb.frame").await;
    let start = obs(&f0["obs"]);
    // Move onto the pusher: the episode starts.
    page.move_mouse(screen_of(&page, "arena", [start[0] + 80.0, start[1]]).await)
        .await
        .unwrap();
    page.move_mouse(screen_of(&page, "arena", [start[0], start[1]]).await)
        .await
        .unwrap();
    wait_for(&page, "__pb.frame.status === 'running'", "the grab").await;
    let env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full).unwrap();
    let mut hand = pushbench_control::registry::make("contact", ObsKind::State).unwrap();
    hand.reset(&spec).unwrap();
    let mut last_step = -1i64;
    loop {
        let f = js(&page, "__pb.frame").await;
        if f["status"] != "running" {
            break;
        }
        let step = f["step"].as_i64().unwrap();
        if step > last_step {
            last_step = step;
            let a = hand.act(&Observation::State(obs(&f["obs"]))).unwrap();
            page.move_mouse(screen_of(&page, "arena", a).await)
                .await
                .unwrap();
        }
        tokio::time::sleep(Duration::from_millis(3)).await;
    }
    let end = wait_for(&page, "__pb.end", "the episode's end").await;
    assert_eq!(end["outcome"], "success", "{end}");
    assert_eq!(end["recorded"], "writing");
    wait_for(
        &page,
        "!document.getElementById('banner').hidden",
        "the success banner",
    )
    .await;
    let record = wait_for(
        &page,
        "__pb.record.episodes === 1 && __pb.record",
        "the recording",
    )
    .await;
    screenshot(&page, "play.png").await;
    // The shown coverage is the server's.
    let manifest: Value = serde_json::from_str(
        &std::fs::read_to_string(rec.join("e2e/pushbench_manifest.json")).unwrap(),
    )
    .unwrap();
    let server_cov = manifest["episodes"][0]["final_coverage"].as_f64().unwrap();
    assert_eq!(end["coverage"].as_f64(), Some(server_cov));
    let shown = js(&page, "document.getElementById('coverage').textContent").await;
    assert_eq!(shown, format!("{:.1} %", 100.0 * server_cov));
    assert!(server_cov > 0.95);
    assert_eq!(record["entries"][0]["coverage"].as_f64(), Some(server_cov));
    // The dataset reads back: one episode, the actions the page saw applied.
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(rec.join("e2e/meta/info.json")).unwrap())
            .unwrap();
    assert_eq!(info["total_episodes"], 1);
    assert_eq!(info["total_frames"], end["steps"]);
    let seen: Vec<[f64; 2]> = serde_json::from_value(
        js(
            &page,
            "__pb.frames.filter(f => f.action).map(f => f.action)",
        )
        .await,
    )
    .unwrap();
    let stored = read_parquet_actions(&rec.join("e2e/data/chunk-000/file-000.parquet"));
    assert_eq!(stored.len(), seen.len());
    for (s, a) in stored.iter().zip(&seen) {
        assert_eq!(*s, [a[0] as f32, a[1] as f32]);
    }
    // Replaying those actions in the world gives the shown end (the page drew the world's states).
    let mut world = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    world.reset(Some(SEED));
    for a in &seen {
        world.step(*a).unwrap();
    }
    assert_eq!(world.coverage(), server_cov);
    // Latency from a pointer move to the drawn frame showing the server's answer.
    let lat = js(&page, "__pb.latency").await;
    let mut target: Vec<f64> = serde_json::from_value(lat["target"].clone()).unwrap();
    let mut physics: Vec<f64> = serde_json::from_value(lat["physics"].clone()).unwrap();
    assert!(!target.is_empty() && !physics.is_empty());
    let report = serde_json::json!({
        "pointer_to_drawn_target_ms": {"n": target.len(), "p50": percentile(&mut target, 0.5), "p95": percentile(&mut target, 0.95), "max": percentile(&mut target, 1.0)},
        "pointer_to_drawn_step_ms": {"n": physics.len(), "p50": percentile(&mut physics, 0.5), "p95": percentile(&mut physics, 0.95), "max": percentile(&mut physics, 1.0)},
    });
    println!("latency: {report}");
    std::fs::write(out_dir().join("latency.json"), report.to_string()).unwrap();

    // ---------- Shortcuts and touch ----------
    let body = page.find_element("body").await.unwrap();
    body.press_key("r").await.unwrap();
    wait_for(&page, &format!("__pb.scene.seed === {SEED} && __pb.frame.step === 0 && __pb.frame.status === 'waiting' && !__pb.end"), "R (restart)").await;
    body.press_key("n").await.unwrap();
    wait_for(
        &page,
        &format!(
            "__pb.scene.seed === {} && __pb.frame.status === 'waiting'",
            SEED + 1
        ),
        "N (next seed)",
    )
    .await;
    body.press_key("c").await.unwrap();
    wait_for(
        &page,
        "__pb.record && __pb.record.on === false",
        "C (record off)",
    )
    .await;
    let f = js(&page, "__pb.frame").await;
    let a = obs(&f["obs"]);
    let p = screen_of(&page, "arena", [a[0], a[1]]).await;
    let touch = |kind, pts: Vec<TouchPoint>| {
        DispatchTouchEventParams::builder()
            .r#type(kind)
            .touch_points(pts)
            .build()
            .unwrap()
    };
    page.execute(touch(
        DispatchTouchEventType::TouchStart,
        vec![TouchPoint::new(p.x, p.y)],
    ))
    .await
    .unwrap();
    wait_for(
        &page,
        "__pb.frame.status === 'running'",
        "a touch to grab the pusher",
    )
    .await;
    page.execute(touch(
        DispatchTouchEventType::TouchMove,
        vec![TouchPoint::new(p.x + 40.0, p.y)],
    ))
    .await
    .unwrap();
    wait_for(
        &page,
        &format!("__pb.target && __pb.target[0] > {}", a[0] + 20.0),
        "a touch move",
    )
    .await;
    // chromiumoxide drops an empty `touchPoints` list (Chrome then answers "Invalid
    // parameters"); Chrome takes the released point instead.
    page.execute(touch(
        DispatchTouchEventType::TouchEnd,
        vec![TouchPoint::new(p.x + 40.0, p.y)],
    ))
    .await
    .unwrap();

    // ---------- Watch: a vision controller, its camera beside the arena ----------
    click(&page, "#tabs button[data-tab=watch]").await;
    pick_seed(&page, "document.getElementById('controller').value = 'contact'; document.getElementById('obs').value = 'vision'; document.getElementById('speed').value = '10';").await;
    let end = wait_for(&page, &format!("__pb.settings.mode === 'watch' && __pb.settings.obs === 'vision' && __pb.scene.seed === {SEED} && __pb.end"), "the watched episode").await;
    assert_eq!(end["outcome"], "success", "{end}");
    let cam = js(&page, "document.getElementById('camera').src.slice(0, 22)").await;
    assert_eq!(cam, "data:image/png;base64,");
    assert_eq!(
        js(&page, "document.getElementById('camera-box').hidden").await,
        false
    );
    screenshot(&page, "watch.png").await;

    // ---------- Browse: the run, failures first, every episode replayable ----------
    click(&page, "#tabs button[data-tab=browse]").await;
    wait_for(
        &page,
        "document.querySelectorAll('#episodes-table tbody tr').length === 6",
        "the run's table",
    )
    .await;
    let csv = std::fs::read_to_string(run.join("episodes.csv")).unwrap();
    let failures = csv
        .lines()
        .skip(1)
        .filter(|l| l.contains(",false,"))
        .count();
    assert!(failures > 0 && failures < 6, "{csv}");
    let classes = js(
        &page,
        "[...document.querySelectorAll('#episodes-table tbody tr')].map(r => r.className)",
    )
    .await;
    let classes: Vec<String> = serde_json::from_value(classes).unwrap();
    assert!(
        classes[..failures].iter().all(|c| c == "fail")
            && classes[failures..].iter().all(|c| c.is_empty()),
        "{classes:?}"
    );
    assert_eq!(
        js(&page, "document.querySelectorAll('#figures img').length").await,
        2
    );
    click(&page, "#episodes-table tbody tr").await;
    let t = wait_for(&page, "__pb.replay && __pb.replay.trajectory", "the replay").await;
    assert_eq!(t["matches_run"], true, "{}", t["mismatch"]);
    let n = t["states"].as_array().unwrap().len();
    js(&page, &format!("(() => {{ const s = document.getElementById('scrub'); s.value = '{}'; s.dispatchEvent(new Event('input')); return 1; }})()", n / 2)).await;
    let readout = js(
        &page,
        "document.getElementById('replay-readout').textContent",
    )
    .await;
    assert!(
        readout
            .as_str()
            .unwrap()
            .starts_with(&format!("step {} / {}", n / 2, n - 1)),
        "{readout}"
    );
    assert_eq!(js(&page, "!!document.getElementById('replay-gif').href && !document.getElementById('replay-gif').hidden").await, true);
    screenshot(&page, "browse.png").await;
    // Every episode of the run re-simulates to exactly what eval recorded.
    let all = page
        .evaluate_function("async () => { const rows = __pb.run.episodes; const out = []; for (const e of rows) { const q = new URLSearchParams({seed: String(e.seed)}); const t = await (await fetch('/api/run/replay?' + q)).json(); out.push([e.seed, t.matches_run, t.states.length - 1, e.steps]); } return JSON.stringify(out); }")
        .await
        .unwrap()
        .into_value::<String>()
        .unwrap();
    let all: Vec<(u64, bool, u64, u64)> = serde_json::from_str(&all).unwrap();
    assert_eq!(all.len(), 6);
    for (seed, matches, steps, want) in all {
        assert!(
            matches && steps == want,
            "seed {seed}: replay {steps} steps, run {want}"
        );
    }

    // ---------- Play a Franka: the world's own frames, the pointer on its table ----------
    click(&page, "#tabs button[data-tab=play]").await;
    pick_seed(&page, "document.getElementById('task').value = 'push-t'; document.getElementById('embodiment').value = 'franka';").await;
    wait_for(
        &page,
        &format!("__pb.scene.embodiment === 'franka' && __pb.scene.seed === {SEED} && __pb.frame.status === 'waiting' && __pb.views > 0"),
        "a Franka frame drawn",
    )
    .await;
    // The arena canvas shows the arm's picture (the table's greys, the arena's white, the
    // arm and block colours), not the grey placeholder drawn before a frame arrives.
    let drawn = js(&page, "(() => { const c = document.getElementById('arena'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; const seen = new Set(); let blank = 0, n = 0; for (let i = 0; i < d.length; i += 4 * 7) { seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]); n++; if (d[i] === 238 && d[i + 1] === 238 && d[i + 2] === 238) blank++; } return [seen.size, blank / n]; })()").await;
    let (colours, blank) = (drawn[0].as_u64().unwrap(), drawn[1].as_f64().unwrap());
    assert!(
        // The placeholder is one flat grey; the arm's picture has many colours, and its own
        // pixels hit the placeholder's grey exactly only where the arena's white is shaded so.
        colours >= 8 && blank < 0.5,
        "{colours} colours, {blank} placeholder"
    );
    assert_eq!(
        js(&page, "document.getElementById('camera-box').hidden").await,
        false
    );
    let scene = js(&page, "__pb.scene").await;
    let h: [[f64; 3]; 3] = serde_json::from_value(scene["view"]["table_to_image"].clone()).unwrap();
    let view_px = scene["view"]["view_px"].as_f64().unwrap();
    let rect: [f64; 4] = serde_json::from_value(js(&page, "(() => { const r = document.getElementById('arena').getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()").await).unwrap();
    // Screen point (CSS px) of a planar point on the table, through the view's homography.
    let on_table = |p: [f64; 2]| {
        let v = [p[0], p[1], 1.0];
        let q: Vec<f64> = h
            .iter()
            .map(|r| r.iter().zip(v).map(|(a, b)| a * b).sum())
            .collect();
        Point::new(
            rect[0] + q[0] / q[2] / view_px * rect[2],
            rect[1] + q[1] / q[2] / view_px * rect[3],
        )
    };
    let tip = obs(&js(&page, "__pb.frame.obs").await);
    page.move_mouse(on_table([tip[0] + 60.0, tip[1]]))
        .await
        .unwrap();
    page.move_mouse(on_table([tip[0], tip[1]])).await.unwrap();
    wait_for(
        &page,
        "__pb.frame.status === 'running'",
        "the grab of the Franka's tip",
    )
    .await;
    // Planar point under a screen point (CSS px): the inverse of `on_table`, solved by
    // Cramer's rule on the homography's 2 × 2 system in (x, y).
    let off_table = |s: [f64; 2]| {
        let u = (s[0] - rect[0]) / rect[2] * view_px;
        let v = (s[1] - rect[1]) / rect[3] * view_px;
        let a = [h[0][0] - u * h[2][0], h[0][1] - u * h[2][1]];
        let b = [h[1][0] - v * h[2][0], h[1][1] - v * h[2][1]];
        let c = [u * h[2][2] - h[0][2], v * h[2][2] - h[1][2]];
        let det = a[0] * b[1] - a[1] * b[0];
        [
            (c[0] * b[1] - a[1] * c[1]) / det,
            (a[0] * c[1] - c[0] * b[0]) / det,
        ]
    };
    // The browser delivers the pointer at whole CSS pixels, so the point aimed at is the one
    // under the pixel the last pointer event carried; the page records it here.
    js(&page, "(() => { window.__pbPointer = null; document.getElementById('arena').addEventListener('pointermove', (e) => { window.__pbPointer = [e.clientX, e.clientY]; }); return true; })()").await;
    // Pointer moves along a short path; the server's target is the planar point aimed at.
    for k in 1..=30 {
        let aim = [tip[0] + 2.0 * k as f64, tip[1] - 1.5 * k as f64];
        page.move_mouse(on_table(aim)).await.unwrap();
        tokio::time::sleep(Duration::from_millis(60)).await;
        if k == 30 {
            // The target the server acknowledged for the last pointer message the page sent
            // (an earlier message's acknowledgement may still be the latest one shown).
            let t = wait_for(
                &page,
                "__pb.seq > 0 && __pb.targetSeq === __pb.seq && __pb.target",
                "the last pointer's target",
            )
            .await;
            let t: [f64; 2] = serde_json::from_value(t).unwrap();
            let at: [f64; 2] =
                serde_json::from_value(wait_for(&page, "window.__pbPointer", "the pointer").await)
                    .unwrap();
            let delivered = off_table(at);
            assert!(
                (t[0] - delivered[0]).hypot(t[1] - delivered[1]) < 0.01,
                "target {t:?} vs the delivered pointer's table point {delivered:?} (aimed {aim:?})"
            );
        }
    }
    wait_for(
        &page,
        "__pb.latency.view.length >= 5",
        "arm frames answering the pointer",
    )
    .await;
    wait_for(&page, "__pb.frame.step >= 10", "ten Franka steps").await;
    screenshot(&page, "play-franka.png").await;
    let lat = js(&page, "__pb.latency").await;
    let mut arm_target: Vec<f64> = serde_json::from_value(lat["target"].clone()).unwrap();
    let mut view_lat: Vec<f64> = serde_json::from_value(lat["view"].clone()).unwrap();
    assert!(!arm_target.is_empty());
    // Each arm frame's stages (the server's and the page's): their medians and 95th
    // percentiles, over the frames that answered a pointer message.
    let stages: Vec<serde_json::Map<String, Value>> =
        serde_json::from_value(lat["stages"].clone()).unwrap();
    let mut by_stage = serde_json::Map::new();
    for name in [
        "total",
        "wait",
        "step",
        "render_view",
        "render_camera",
        "encode",
        "socket",
        "parse",
        "decode",
        "draw",
    ] {
        let mut v: Vec<f64> = stages
            .iter()
            .filter_map(|s| s.get(name).and_then(Value::as_f64))
            .collect();
        if !v.is_empty() {
            by_stage.insert(
                name.into(),
                serde_json::json!({"n": v.len(), "p50": percentile(&mut v, 0.5), "p95": percentile(&mut v, 0.95)}),
            );
        }
    }
    let arm = serde_json::json!({
        "pointer_to_drawn_target_ms": {"n": arm_target.len(), "p50": percentile(&mut arm_target, 0.5), "p95": percentile(&mut arm_target, 0.95), "max": percentile(&mut arm_target, 1.0)},
        "pointer_to_drawn_arm_frame_ms": {"n": view_lat.len(), "p50": percentile(&mut view_lat, 0.5), "p95": percentile(&mut view_lat, 0.95), "max": percentile(&mut view_lat, 1.0)},
        "arm_frame_stages_ms": by_stage,
    });
    println!("arm latency: {arm}");
    std::fs::write(out_dir().join("latency_arm.json"), arm.to_string()).unwrap();

    // ---------- Another origin cannot open a session ----------
    let foreign = browser
        .new_page("data:text/html,<p>elsewhere</p>")
        .await
        .unwrap();
    let ws_url = url.replace("http://", "ws://") + "ws";
    let verdict = foreign
        .evaluate_function(format!("() => new Promise(r => {{ const w = new WebSocket('{ws_url}'); w.onopen = () => r('open'); w.onerror = () => r('refused'); }})"))
        .await
        .unwrap()
        .into_value::<String>()
        .unwrap();
    assert_eq!(verdict, "refused");

    browser.close().await.unwrap();
    let _ = browser.wait().await;
    events.abort();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn serve_refuses_bad_options_before_listening() {
    let out = common::pushbench(&["serve", "--run", "/nonexistent-run", "--port", "0"], None);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent-run"), "{err}");
    let out = common::pushbench(&["serve", "--controller", "contact", "--port", "0"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("only ext:"));
    // Exposing the server warns first (and here stops at the missing run folder).
    let out = common::pushbench(
        &["serve", "--host", "0.0.0.0", "--run", "/nonexistent-run"],
        None,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: serving on 0.0.0.0") && err.contains("no authentication"),
        "{err}"
    );
}
