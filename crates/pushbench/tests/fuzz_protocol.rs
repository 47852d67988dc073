//! Fuzzing the policy protocol (`pushbench policy`, the CLI's only path that takes a task
//! spec from outside): thousands of seeded malformed requests — mutated specs (NaN, ±inf,
//! 0, negative and huge numbers, wrong types, missing and unknown fields, degenerate
//! polygons), truncated JSON, random bytes, non-UTF-8 — each reset followed by
//! observations. The server must never abort, panic or hang: every non-blank line gets
//! exactly one reply, `{"ok": true}`, `{"action": [finite, finite]}` or `{"error": ...}`,
//! and end of input exits 0.

use std::time::Duration;

use pushbench_sim::rng::NumpyRng;
use serde_json::{Value, json};

mod common;

/// Seeded generator of malformed requests.
struct Fuzz {
    rng: NumpyRng,
    specs: Vec<Value>,
}

impl Fuzz {
    fn below(&mut self, n: usize) -> usize {
        self.rng.integers(0, n as i64).unwrap() as usize
    }

    fn chance(&mut self, p: f64) -> bool {
        self.rng.random() < p
    }

    /// A hostile number (as JSON text: NaN and inf are not JSON, so they appear as tokens).
    fn number(&mut self) -> String {
        let pool = [
            "NaN",
            "Infinity",
            "-Infinity",
            "1e999",
            "-1e999",
            "0",
            "-0.0",
            "-1",
            "-1e308",
            "1e308",
            "1e-320",
            "4e-324",
            "18446744073709551616",
            "-9223372036854775809",
            "3.5",
            "1e6",
            "12345678901234567890123",
            "null",
            "\"7\"",
            "true",
            "[]",
            "{}",
            "[1, 2]",
        ];
        if self.chance(0.2) {
            format!("{}", self.rng.uniform(-1e4, 1e4))
        } else {
            pool[self.below(pool.len())].to_string()
        }
    }

    /// Every path to a scalar or array in `v`.
    fn paths(v: &Value, prefix: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
        out.push(prefix.clone());
        match v {
            Value::Object(m) => {
                for (k, c) in m {
                    prefix.push(Value::String(k.clone()));
                    Self::paths(c, prefix, out);
                    prefix.pop();
                }
            }
            Value::Array(a) => {
                for (i, c) in a.iter().enumerate() {
                    prefix.push(json!(i));
                    Self::paths(c, prefix, out);
                    prefix.pop();
                }
            }
            _ => {}
        }
    }

    fn at<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
        path.iter().fold(v, |v, k| match k {
            Value::String(s) => &mut v[s.as_str()],
            Value::Number(n) => &mut v[n.as_u64().unwrap() as usize],
            _ => unreachable!(),
        })
    }

    /// A placeholder for a hostile number, replaced in the text form.
    const HOLE: &'static str = "__FUZZ_NUMBER__";

    /// A mutated spec as JSON text.
    fn spec_text(&mut self) -> String {
        let pick = self.below(self.specs.len());
        let mut spec = self.specs[pick].clone();
        let mut holes = 0;
        for _ in 0..1 + self.below(3) {
            // Paths of the tree as it is now (an earlier mutation may have changed it).
            let mut paths = Vec::new();
            Self::paths(&spec, &mut Vec::new(), &mut paths);
            if paths.len() < 2 {
                break;
            }
            let path = paths[1 + self.below(paths.len() - 1)].clone();
            let kind = self.below(10);
            match kind {
                0..=3 => {
                    *Self::at(&mut spec, &path) = json!(Self::HOLE);
                    holes += 1;
                }
                4 => *Self::at(&mut spec, &path) = json!("a string"),
                5 => *Self::at(&mut spec, &path) = Value::Null,
                6 => *Self::at(&mut spec, &path) = json!({"nested": [1, 2]}),
                7 => {
                    // Degenerate polygon pieces: repeated, collinear, too few, crossing, empty.
                    let choice = self.below(5);
                    let pieces = spec
                        .get_mut("shape")
                        .and_then(|s| s.get_mut("pieces"))
                        .and_then(Value::as_array_mut)
                        .filter(|p| !p.is_empty());
                    if let Some(pieces) = pieces {
                        let k = (choice * 7919) % pieces.len();
                        pieces[k] = match choice {
                            0 => json!([[1, 1], [1, 1], [1, 1]]),
                            1 => json!([[0, 0], [10, 0], [20, 0]]),
                            2 => json!([[0, 0], [10, 0]]),
                            3 => json!([[0, 0], [10, 10], [10, 0], [0, 10]]),
                            _ => json!([]),
                        };
                    }
                }
                8 => {
                    if let Value::Object(m) = &mut spec {
                        let keys: Vec<String> = m.keys().cloned().collect();
                        let k = self.below(keys.len());
                        m.remove(&keys[k]);
                    }
                }
                _ => {
                    if let Value::Object(m) = &mut spec {
                        m.insert("unknown_field".into(), json!(1));
                    }
                }
            }
        }
        let mut text = spec.to_string();
        for _ in 0..holes {
            let n = self.number();
            text = text.replacen(&format!("\"{}\"", Self::HOLE), &n, 1);
        }
        text
    }

    /// One request line (never containing a newline).
    fn line(&mut self) -> Vec<u8> {
        match self.below(12) {
            0..=6 => {
                let spec = self.spec_text();
                let v: Value = serde_json::from_str(&spec).unwrap_or(Value::Null);
                let task = v["task"].as_str().unwrap_or("push-t").to_string();
                let mut reset = format!("{{\"reset\": {{\"task\": {task:?}, ");
                if let Some(l) = v["letter"].as_str() {
                    reset += &format!("\"letter\": {l:?}, ");
                }
                reset += &format!("\"spec\": {spec}}}}}");
                if self.chance(0.1) {
                    let cut = self.below(reset.len());
                    reset.truncate(cut);
                }
                reset.into_bytes()
            }
            7 => {
                let vals: Vec<String> = (0..5).map(|_| self.number()).collect();
                format!("{{\"obs\": [{}]}}", vals.join(", ")).into_bytes()
            }
            8 => (0..self.below(200))
                .map(|_| self.rng.integers(0, 256).unwrap() as u8)
                .filter(|&b| b != b'\n')
                .collect(),
            9 => format!("{{\"pixels\": {}}}", self.number()).into_bytes(),
            10 => {
                let reqs = [
                    "{\"reset\": {\"task\": \"alphabet\"}}",
                    "{\"reset\": {\"task\": \"push-t\", \"obs\": \"radar\"}}",
                    "{\"reset\": {\"task\": \"push-t\", \"visibility\": 3}}",
                    "{\"reset\": null}",
                    "{\"reset\": {\"task\": \"alphabet\", \"letter\": \"\\u00e9\"}}",
                    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]",
                    "{\"obs\": [1, 2, 3, 4, 5], \"obs\": [1, 2, 3, 4, 5]}",
                    "\"just a string\"",
                ];
                reqs[self.below(reqs.len())].as_bytes().to_vec()
            }
            _ => b"{\"reset\": {\"task\": \"push-t\"}}".to_vec(),
        }
    }
}

/// Serves `input` with `controller`; returns the replies, failing on a hang (10 min), an
/// abnormal exit or a line that is not one well-formed reply.
fn serve(controller: &str, input: Vec<u8>) -> Vec<Value> {
    let args = ["policy", "--controller", controller];
    let out = common::pushbench_timed(&args, &input, Duration::from_secs(600));
    if !out.status.success() {
        let path = std::env::temp_dir().join(format!("pushbench-fuzz-{controller}.jsonl"));
        std::fs::write(&path, &input).unwrap();
        panic!(
            "{controller}: exit {:?} (input kept in {}): {}",
            out.status,
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let replies = common::json_lines(out);
    for v in &replies {
        let m = v.as_object().unwrap_or_else(|| panic!("{controller}: {v}"));
        assert_eq!(m.len(), 1, "{controller}: {v}");
        match m.iter().next().unwrap() {
            (k, Value::Bool(true)) if k == "ok" => {}
            (k, Value::Array(a)) if k == "action" => {
                let finite = a.iter().all(|x| x.as_f64().is_some_and(f64::is_finite));
                assert!(a.len() == 2 && finite, "{controller}: {v}");
            }
            (k, Value::String(e)) if k == "error" => {
                assert!(
                    !e.contains("panicked"),
                    "{controller}: a controller panicked: {e}"
                );
            }
            _ => panic!("{controller}: not a reply: {v}"),
        }
    }
    replies
}

fn fuzz_input(seed: u64, n: usize) -> (Vec<u8>, usize) {
    // Push-T, a letter with a hole, and one at visibility `shape`.
    let specs = [
        "--task push-t",
        "--task alphabet --letter B",
        "--task alphabet --letter R --visibility shape",
    ]
    .map(|args| {
        let mut a = vec!["spec"];
        a.extend(args.split(' '));
        serde_json::from_str(&common::ok(&a)).unwrap()
    })
    .to_vec();
    let mut f = Fuzz {
        rng: NumpyRng::from_seed(u128::from(seed)),
        specs,
    };
    let mut input = Vec::new();
    let mut requests = 0;
    for _ in 0..n {
        let line = f.line();
        let is_reset = line.starts_with(b"{\"reset\"");
        requests += usize::from(!String::from_utf8_lossy(&line).trim().is_empty());
        input.extend_from_slice(&line);
        input.push(b'\n');
        if is_reset {
            // Acting on whatever the reset left: an episode or none.
            for _ in 0..2 {
                input.extend_from_slice(b"{\"obs\": [100.0, 120.0, 250.0, 300.0, 0.5]}\n");
                requests += 1;
            }
        }
    }
    (input, requests)
}

#[test]
fn thousands_of_malformed_requests_never_kill_the_server() {
    // `hold` is cheap, so it takes the bulk; the planners get fewer, each reset followed by
    // observations that run them (mpc builds a Chipmunk twin from the spec).
    for (controller, seed, n) in [
        ("hold", 1, 4000),
        ("mpc", 2, 600),
        ("dubins", 3, 600),
        ("contact", 4, 600),
    ] {
        let (input, requests) = fuzz_input(seed, n);
        let replies = serve(controller, input);
        assert_eq!(
            replies.len(),
            requests,
            "{controller}: one reply per request"
        );
        let ok = replies.iter().filter(|r| r.get("ok").is_some()).count();
        let errors = replies.iter().filter(|r| r.get("error").is_some()).count();
        // The generator must reach both sides: some resets pass, most fail.
        assert!(
            ok > 0 && errors > requests / 4,
            "{controller}: {ok} ok, {errors} errors of {requests}"
        );
    }
}
