//! Helpers shared by the CLI tests: run the built binary, make scratch folders.

#![allow(dead_code)]

use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `pushbench ARGS` with raw `input` on its stdin and collects its output. The input is
/// written from a thread (the child may answer while it reads; one that exits before
/// reading just breaks the pipe); a child still running after `timeout` is killed and the
/// test fails (a hang).
pub fn pushbench_timed(args: &[&str], input: &[u8], timeout: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pushbench"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn pushbench");
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut b = Vec::new();
            let _ = r.read_to_end(&mut b);
            b
        })
    };
    let stdout = drain(Box::new(child.stdout.take().unwrap()));
    let stderr = drain(Box::new(child.stderr.take().unwrap()));
    let deadline = Instant::now() + timeout;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("pushbench {args:?} did not exit within {timeout:?} (hung?)");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    writer.join().unwrap();
    Output {
        status,
        stdout: stdout.join().unwrap(),
        stderr: stderr.join().unwrap(),
    }
}

/// Runs `pushbench ARGS` with `stdin` (or none) and collects its output.
pub fn pushbench(args: &[&str], stdin: Option<&str>) -> Output {
    pushbench_timed(
        args,
        stdin.unwrap_or("").as_bytes(),
        Duration::from_secs(3600),
    )
}

/// The JSON lines a successful run printed (asserts it succeeded).
pub fn json_lines(out: Output) -> Vec<serde_json::Value> {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Runs `pushbench ARGS`, asserts success and returns stdout.
pub fn ok(args: &[&str]) -> String {
    let out = pushbench(args, None);
    assert!(
        out.status.success(),
        "pushbench {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs `pushbench ARGS --json` and parses the summary.
pub fn summary(args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    let text = ok(&a);
    assert_eq!(text.lines().count(), 1, "--json prints one line: {text}");
    serde_json::from_str(&text).unwrap()
}

/// A fresh, empty scratch folder unique to this test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pushbench-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes an executable script into `dir` and returns its path as a string.
pub fn script(dir: &std::path::Path, name: &str, body: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, body).unwrap();
    path.display().to_string()
}

/// The summary fields that must not depend on `--jobs` or timing.
pub fn deterministic(s: &serde_json::Value) -> serde_json::Value {
    let mut s = s.clone();
    let obj = s.as_object_mut().unwrap();
    for k in [
        "wall_s",
        "sim_steps_per_s",
        "act_ms_p50",
        "act_ms_p99",
        "act_cpu_ms_p50",
        "act_cpu_ms_p99",
        "act_cpu_ms_p99_after_first",
    ] {
        obj.remove(k);
    }
    obj["config"].as_object_mut().unwrap().remove("jobs");
    s
}
