//! The JSON-lines policy protocol of docs/contracts.md, both directions, in one place.
//!
//! The harness's [`crate::external::ExternalController`] writes requests and reads replies;
//! `pushbench policy` reads requests and writes replies. Keeping both here means the two
//! sides cannot drift apart. One request per line, one reply per request:
//!
//! - `{"reset": {"task": "push-t" | "alphabet", "letter": "B", "visibility": "full",
//!   "obs": "state" | "vision", "embodiment": "planar" | "franka" | "ur5e", "spec": {...}}}`
//!   → `{"ok": true}` (`embodiment` defaults to the spec's, else `planar`; a reset without
//!   `spec` may carry `"world": "perturbed"`, `"perturb": "NAME=VALUE,..."` and `"seed": N`:
//!   the server then builds the spec of that episode's world, docs/perturbed.md)
//! - `{"obs": [ax, ay, bx, by, theta]}` or `{"pixels": "<base64 PNG>"}` → `{"action": [x, y]}`
//! - anything malformed → `{"error": "what was wrong"}`
//!
//! Lines are read as raw bytes by [`read_line`], at most [`MAX_LINE_BYTES`] each, on both
//! sides: a line that is longer, or not UTF-8, is an error for that line only.

use std::io::BufRead;

use base64::Engine;
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use thiserror::Error;

use crate::controller::{Action, ObsKind};

/// A line that does not follow the protocol.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{0}")]
pub struct ProtocolError(pub String);

/// Longest line either side accepts, bytes (16 MiB, newline excluded): a runaway writer
/// cannot exhaust the reader's memory, and a 680 × 680 frame as base64 PNG fits many times.
pub const MAX_LINE_BYTES: usize = 16 << 20;

/// Reads one line of raw bytes (without its `\n` or `\r\n`) from `reader`, keeping at most
/// `max_bytes` of it: `Ok(None)` at end of input; `Ok(Some(Err(..)))` for a line longer than
/// `max_bytes` (the rest of it is read and discarded, so the next call starts on the next
/// line) or one that is not UTF-8. Only I/O failures are `Err`.
pub fn read_line(
    reader: &mut impl BufRead,
    max_bytes: usize,
) -> std::io::Result<Option<Result<String, ProtocolError>>> {
    let mut buf = Vec::new();
    let mut read_any = false;
    let mut too_long = false;
    loop {
        let avail = match reader.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if avail.is_empty() {
            break;
        }
        read_any = true;
        let newline = avail.iter().position(|&b| b == b'\n');
        let take = newline.map_or(avail.len(), |i| i + 1);
        let content = &avail[..newline.unwrap_or(take)];
        if !too_long {
            if buf.len() + content.len() > max_bytes + 1 {
                // One extra byte may be the `\r` of a `\r\n`: judged once the line is whole.
                too_long = true;
                buf = Vec::new();
            } else {
                buf.extend_from_slice(content);
            }
        }
        reader.consume(take);
        if newline.is_some() {
            break;
        }
    }
    if !read_any {
        return Ok(None);
    }
    if buf.last() == Some(&b'\r') {
        buf.pop();
    }
    if too_long || buf.len() > max_bytes {
        return Ok(Some(Err(err(format!(
            "line longer than {max_bytes} bytes"
        )))));
    }
    Ok(Some(String::from_utf8(buf).map_err(|e| {
        err(format!(
            "line is not UTF-8 (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })))
}

fn err(msg: impl Into<String>) -> ProtocolError {
    ProtocolError(msg.into())
}

/// The body of a `reset` request: which task, and optionally its full specification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResetRequest {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letter of an alphabet task.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub letter: Option<String>,
    /// The visibility level (default `full`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub visibility: Option<Visibility>,
    /// `state` or `vision` (default: what the server was started with).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obs: Option<String>,
    /// Who pushes: `planar` (gym_pusht's world), `franka` or `ur5e` (an arm on a table in
    /// 3-D); default: the spec's `embodiment`, else `planar`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub embodiment: Option<String>,
    /// The task specification; without it the server builds the named task's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<TaskSpec>,
    /// The world of the spec the server builds (a reset without `spec`): `nominal`
    /// (gym_pusht's, the default) or `perturbed` (docs/perturbed.md; needs `seed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world: Option<String>,
    /// Perturbation axes fixed, `NAME=VALUE[,...]` (as `--perturb`; needs `seed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perturb: Option<String>,
    /// The episode's seed, from which a perturbed world's values are drawn.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// One request from a driver to a controller.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// Start an episode.
    Reset(Box<ResetRequest>),
    /// A state observation `[ax px, ay px, bx px, by px, theta rad]`.
    Obs([f64; 5]),
    /// A camera frame.
    Pixels(Rgb8Image),
}

/// One reply from a controller.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// The reset was accepted.
    Ok,
    /// The next pusher target, px.
    Action(Action),
    /// The request could not be served.
    Error(String),
}

/// The object with exactly one key, and that key.
fn single_key(line: &str) -> Result<(String, Value), ProtocolError> {
    let value: Value =
        serde_json::from_str(line.trim()).map_err(|e| err(format!("not JSON: {e}")))?;
    let Value::Object(map) = value else {
        return Err(err("expected a JSON object"));
    };
    if map.len() != 1 {
        let keys: Vec<&str> = map.keys().map(String::as_str).collect();
        return Err(err(format!(
            "expected an object with exactly one key, got {keys:?}"
        )));
    }
    Ok(map.into_iter().next().expect("one key"))
}

/// A JSON array of exactly `N` finite numbers.
fn finite_array<const N: usize>(value: &Value, what: &str) -> Result<[f64; N], ProtocolError> {
    let bad = || {
        err(format!(
            "{what} must be an array of {N} finite numbers, got {value}"
        ))
    };
    let arr = value.as_array().ok_or_else(bad)?;
    if arr.len() != N {
        return Err(bad());
    }
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(arr) {
        *o = v.as_f64().filter(|f| f.is_finite()).ok_or_else(bad)?;
    }
    Ok(out)
}

/// Parses one request line.
pub fn parse_request(line: &str) -> Result<Request, ProtocolError> {
    let (key, value) = single_key(line)?;
    match key.as_str() {
        "reset" => {
            let reset: ResetRequest =
                serde_json::from_value(value).map_err(|e| err(format!("bad reset: {e}")))?;
            if let Some(obs) = &reset.obs {
                ObsKind::parse(obs).map_err(|e| err(format!("bad reset: {e}")))?;
            }
            Ok(Request::Reset(Box::new(reset)))
        }
        "obs" => {
            let state = finite_array::<5>(&value, "obs")?;
            crate::controller::check_state(&state).map_err(|e| err(e.to_string()))?;
            Ok(Request::Obs(state))
        }
        "pixels" => {
            let b64 = value
                .as_str()
                .ok_or_else(|| err("pixels must be a base64 PNG string"))?;
            Ok(Request::Pixels(decode_png_base64(b64)?))
        }
        other => Err(err(format!(
            "unknown request {other:?} (expected reset, obs or pixels)"
        ))),
    }
}

/// Parses one reply line.
pub fn parse_reply(line: &str) -> Result<Reply, ProtocolError> {
    let (key, value) = single_key(line)?;
    match key.as_str() {
        "ok" if value == Value::Bool(true) => Ok(Reply::Ok),
        "action" => Ok(Reply::Action(finite_array::<2>(&value, "action")?)),
        "error" => Ok(Reply::Error(
            value
                .as_str()
                .map_or_else(|| value.to_string(), str::to_string),
        )),
        other => Err(err(format!(
            "unknown reply {other:?} = {value} (expected ok: true, action or error)"
        ))),
    }
}

/// The request line of a reset (no trailing newline).
pub fn reset_line(spec: &TaskSpec, obs: ObsKind) -> String {
    let req = ResetRequest {
        task: spec.task.clone(),
        letter: spec.letter.clone(),
        visibility: Some(spec.visibility),
        obs: Some(obs.name().to_string()),
        embodiment: spec.embodiment.clone(),
        spec: Some(spec.clone()),
        world: None,
        perturb: None,
        seed: None,
    };
    json!({ "reset": req }).to_string()
}

/// The request line of a state observation.
pub fn obs_line(state: &[f64; 5]) -> String {
    json!({ "obs": state }).to_string()
}

/// The request line of a camera frame.
pub fn pixels_line(img: &Rgb8Image) -> Result<String, ProtocolError> {
    Ok(json!({ "pixels": encode_png_base64(img)? }).to_string())
}

/// The line of a reply.
pub fn reply_line(reply: &Reply) -> String {
    match reply {
        Reply::Ok => json!({ "ok": true }),
        Reply::Action(a) => json!({ "action": a }),
        Reply::Error(e) => json!({ "error": e }),
    }
    .to_string()
}

/// A frame as a base64 PNG (what the protocol carries).
pub fn encode_png_base64(img: &Rgb8Image) -> Result<String, ProtocolError> {
    use image::ImageEncoder;
    let (w, h) = (u32::try_from(img.width), u32::try_from(img.height));
    let (Ok(w), Ok(h)) = (w, h) else {
        return Err(err("frame too large"));
    };
    if img.data.len() != img.width * img.height * 3 {
        return Err(err("frame data does not match its size"));
    }
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&img.data, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| err(format!("PNG encoding failed: {e}")))?;
    Ok(base64::engine::general_purpose::STANDARD.encode(png))
}

/// A base64 PNG (any colour type) as an RGB frame.
pub fn decode_png_base64(b64: &str) -> Result<Rgb8Image, ProtocolError> {
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(b64.trim())
        .map_err(|e| err(format!("pixels: not base64: {e}")))?;
    let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .map_err(|e| err(format!("pixels: not a PNG: {e}")))?
        .to_rgb8();
    Ok(Rgb8Image {
        width: img.width() as usize,
        height: img.height() as usize,
        data: img.into_raw(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;

    #[test]
    fn requests_round_trip() {
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Shape).unwrap();
        match parse_request(&reset_line(&spec, ObsKind::Vision)).unwrap() {
            Request::Reset(r) => {
                assert_eq!(r.task, "push-t");
                assert_eq!(r.obs.as_deref(), Some("vision"));
                assert_eq!(r.spec, Some(spec));
            }
            other => panic!("{other:?}"),
        }
        let s = [1.0, 2.0, 3.0, 4.0, 0.5];
        assert_eq!(parse_request(&obs_line(&s)).unwrap(), Request::Obs(s));
        let img = Rgb8Image {
            width: 3,
            height: 2,
            data: (0..18).collect(),
        };
        assert_eq!(
            parse_request(&pixels_line(&img).unwrap()).unwrap(),
            Request::Pixels(img)
        );
        assert_eq!(
            parse_request(r#"{"reset": {"task": "push-t"}}"#).unwrap(),
            Request::Reset(Box::new(ResetRequest {
                task: "push-t".into(),
                letter: None,
                visibility: None,
                obs: None,
                embodiment: None,
                spec: None,
                world: None,
                perturb: None,
                seed: None,
            }))
        );
    }

    #[test]
    fn an_arm_spec_names_its_embodiment_in_the_reset() {
        let mut spec = TaskSpec::for_task(Task::Alphabet('B'), Visibility::Full).unwrap();
        assert!(!reset_line(&spec, ObsKind::State).contains("embodiment"));
        spec.embodiment = Some("franka".into());
        spec.block_height = Some(25.0);
        let line = reset_line(&spec, ObsKind::State);
        let v: Value = serde_json::from_str(&line).unwrap();
        assert_eq!(v["reset"]["embodiment"], "franka");
        assert_eq!(v["reset"]["spec"]["embodiment"], "franka");
        assert_eq!(v["reset"]["spec"]["block_height"], 25.0);
        match parse_request(&line).unwrap() {
            Request::Reset(r) => {
                assert_eq!(r.embodiment.as_deref(), Some("franka"));
                assert_eq!(r.spec, Some(spec));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn malformed_requests_are_errors() {
        for bad in [
            "",
            "garbage",
            "[1, 2]",
            "{}",
            r#"{"obs": [1, 2, 3]}"#,
            r#"{"obs": [1, 2, 3, 4, "x"]}"#,
            r#"{"obs": [-1e308, 1, 2, 3, 4]}"#,
            r#"{"obs": [1, 2, 3, 4, 1000000.5]}"#,
            r#"{"obs": [1, 2, 3, 4, 5], "reset": {}}"#,
            r#"{"pixels": "!!!"}"#,
            r#"{"pixels": "aGVsbG8="}"#,
            r#"{"reset": {"task": "push-t", "obs": "radar"}}"#,
            r#"{"reset": {"tusk": "push-t"}}"#,
            r#"{"jump": 1}"#,
        ] {
            assert!(parse_request(bad).is_err(), "{bad:?} parsed");
        }
    }

    /// Every line `read_line` yields from `input` with a cap of `max` bytes.
    fn lines(input: &[u8], max: usize) -> Vec<Result<String, ProtocolError>> {
        // A 3-byte buffer makes lines span several fills.
        let mut r = std::io::BufReader::with_capacity(3, input);
        std::iter::from_fn(|| read_line(&mut r, max).unwrap()).collect()
    }

    #[test]
    fn lines_are_read_as_bytes_with_a_cap() {
        let ok = |s: &str| Ok(s.to_string());
        assert_eq!(lines(b"", 8), vec![]);
        assert_eq!(lines(b"ab\ncd", 8), vec![ok("ab"), ok("cd")]);
        assert_eq!(lines(b"ab\r\n\n", 8), vec![ok("ab"), ok("")]);
        // Exactly at the cap (with or without \r), then one byte over.
        assert_eq!(lines(b"12345678\n", 8), vec![ok("12345678")]);
        assert_eq!(lines(b"12345678\r\nx", 8), vec![ok("12345678"), ok("x")]);
        let got = lines(b"123456789\nnext\n0123456789abcdef", 8);
        assert_eq!(got.len(), 3);
        assert!(
            got[0]
                .as_ref()
                .unwrap_err()
                .0
                .contains("longer than 8 bytes")
        );
        assert_eq!(got[1], ok("next"));
        assert!(got[2].is_err(), "an over-long last line without newline");
        let got = lines(b"a\xff\xfeb\n{}\n", 8);
        assert!(
            got[0].as_ref().unwrap_err().0.contains("not UTF-8"),
            "{got:?}"
        );
        assert_eq!(got[1], ok("{}"));
        assert_eq!(MAX_LINE_BYTES, 16 * 1024 * 1024);
    }

    #[test]
    fn replies_parse() {
        assert_eq!(parse_reply(r#"{"ok": true}"#).unwrap(), Reply::Ok);
        assert_eq!(
            parse_reply(r#"{"action": [1.5, 2]}"#).unwrap(),
            Reply::Action([1.5, 2.0])
        );
        assert_eq!(
            parse_reply(r#"{"error": "nope"}"#).unwrap(),
            Reply::Error("nope".into())
        );
        assert!(parse_reply(r#"{"action": [1]}"#).is_err());
        assert!(parse_reply(r#"{"action": [NaN, 1]}"#).is_err());
        assert!(parse_reply(r#"{"ok": false}"#).is_err());
        assert!(parse_reply("hello").is_err());
        for r in [
            Reply::Ok,
            Reply::Action([3.0, 4.0]),
            Reply::Error("x".into()),
        ] {
            assert_eq!(parse_reply(&reply_line(&r)).unwrap(), r);
        }
    }
}
