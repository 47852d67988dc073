//! The WebSocket messages between the page and its session: JSON text frames, each an
//! object with a `type`.
//!
//! Page → server: `configure` (start an episode with these settings), `pointer` (the action
//! target, world px), `restart`, `next_seed`, `pause`, `speed`, `record`, `ping`. Anything
//! else, or a field of the wrong type, gets an `error` frame and the session goes on.
//!
//! Server → page: `hello`, `scene` (an episode's fixed geometry), `frame` (the state after
//! a step), `target` (the action target as the server holds it, sent at once for each
//! pointer message in Play), `episode_end`, `record` (the dataset's status), `error`, `pong`.

use pushbench_control::ObsKind;
use pushbench_sim::env::Task;
use pushbench_sim::spec::Visibility;
use serde::{Deserialize, Serialize};

use crate::episode::{EpisodeSettings, Mode, WorldKind, parse_embodiment};
use crate::recorder::RecordStatus;
use crate::scene::Scene;

/// Largest seed the page may ask for (numpy's SeedSequence takes any, the page a u32).
pub const MAX_SEED: u64 = u32::MAX as u64;
/// Fastest Watch speed, × real time.
pub const MAX_SPEED: u32 = 10;

/// `configure`: the pickers' values.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Configure {
    /// `play` or `watch`.
    pub mode: String,
    /// `push-t` or `alphabet`.
    pub task: String,
    /// `A`–`Z` for the alphabet.
    #[serde(default)]
    pub letter: Option<String>,
    /// Reset seed.
    pub seed: u64,
    /// `full`, `shape` or `blind`.
    #[serde(default = "default_visibility")]
    pub visibility: String,
    /// `nominal`.
    #[serde(default = "default_world")]
    pub world: String,
    /// `planar`, `franka` or `ur5e`.
    #[serde(default = "default_embodiment")]
    pub embodiment: String,
    /// Watch: the controller's name.
    #[serde(default)]
    pub controller: Option<String>,
    /// Watch: `state` or `vision`.
    #[serde(default)]
    pub obs: Option<String>,
    /// Watch: ×1–×10.
    #[serde(default)]
    pub speed: Option<u32>,
}

fn default_visibility() -> String {
    "full".into()
}
fn default_world() -> String {
    "nominal".into()
}
fn default_embodiment() -> String {
    "planar".into()
}

/// `record`: recording on or off, into which dataset.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordRequest {
    /// Recording on.
    pub on: bool,
    /// Dataset name (a folder under the record root): letters, digits, `-`, `_`, `.`.
    #[serde(default)]
    pub dataset: Option<String>,
    /// `lerobot` (v3.0), `lerobot-v2.1` or `zarr` (for a new dataset).
    #[serde(default)]
    pub format: Option<String>,
    /// `successful` (default) or `all`.
    #[serde(default)]
    pub keep: Option<String>,
}

/// A message from the page.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ClientMsg {
    /// Start an episode with these settings.
    Configure(Configure),
    /// The pointer's position in world px: the action target while playing.
    Pointer {
        /// x, px.
        x: f64,
        /// y, px (down).
        y: f64,
        /// The page's sequence number, echoed in `target` and `frame` (latency).
        #[serde(default)]
        seq: u64,
    },
    /// The same seed again.
    Restart,
    /// The next seed.
    NextSeed,
    /// Pause or resume the clock.
    Pause {
        /// Paused.
        on: bool,
    },
    /// Watch speed.
    Speed {
        /// ×1–×10.
        value: u32,
    },
    /// Recording on or off.
    Record(RecordRequest),
    /// Echoed as `pong` (round-trip time).
    Ping {
        /// The page's clock, ms.
        t: f64,
    },
}

/// Parses one text frame from the page.
pub fn parse_client(text: &str) -> Result<ClientMsg, String> {
    serde_json::from_str(text).map_err(|e| format!("malformed message: {e}"))
}

impl Configure {
    /// Checks every value; `allowed` says whether a controller name may be used.
    pub fn validate(&self, allowed: &dyn Fn(&str) -> bool) -> Result<EpisodeSettings, String> {
        let mode = match self.mode.as_str() {
            "play" => Mode::Play,
            "watch" => Mode::Watch,
            other => return Err(format!("unknown mode {other:?} (expected play or watch)")),
        };
        let task = match (self.task.as_str(), self.letter.as_deref()) {
            ("push-t", _) => Task::PushT,
            ("alphabet", Some(l)) => {
                let mut chars = l.chars();
                match (chars.next(), chars.next()) {
                    (Some(c), None) if c.is_ascii_alphabetic() => {
                        Task::Alphabet(c.to_ascii_uppercase())
                    }
                    _ => return Err(format!("letter {l:?} is not one of A–Z")),
                }
            }
            ("alphabet", None) => return Err("the alphabet task needs a letter".into()),
            (other, _) => {
                return Err(format!(
                    "unknown task {other:?} (expected push-t or alphabet)"
                ));
            }
        };
        if self.seed > MAX_SEED {
            return Err(format!("seed {} is above {MAX_SEED}", self.seed));
        }
        let visibility = Visibility::parse(&self.visibility).map_err(|e| e.to_string())?;
        let world = WorldKind::parse(&self.world)?;
        let embodiment = parse_embodiment(&self.embodiment)?;
        let controller = self.controller.clone().unwrap_or_else(|| {
            pushbench_control::registry::best_state_controller(task).to_string()
        });
        let obs = match self.obs.as_deref() {
            None => ObsKind::State,
            Some(s) => ObsKind::parse(s).map_err(|e| e.to_string())?,
        };
        let speed = self.speed.unwrap_or(1);
        check_speed(speed)?;
        if mode == Mode::Watch && !allowed(&controller) {
            return Err(format!(
                "controller {controller:?} is not offered by this server"
            ));
        }
        Ok(EpisodeSettings {
            mode,
            task,
            seed: self.seed,
            visibility,
            world,
            embodiment,
            controller,
            obs,
            speed,
        })
    }
}

/// Checks a Watch speed (×1–×10).
pub fn check_speed(speed: u32) -> Result<(), String> {
    if (1..=MAX_SPEED).contains(&speed) {
        Ok(())
    } else {
        Err(format!("speed {speed} is outside 1..={MAX_SPEED}"))
    }
}

/// The settings as the page shows them back.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettingsEcho {
    /// `play` or `watch`.
    pub mode: &'static str,
    /// Controller (Watch).
    pub controller: Option<String>,
    /// `state` or `vision` (Watch).
    pub obs: Option<&'static str>,
    /// `full`, `shape`, `blind`.
    pub visibility: &'static str,
    /// Watch speed.
    pub speed: u32,
}

impl SettingsEcho {
    /// The echo of validated settings.
    pub fn of(s: &EpisodeSettings) -> SettingsEcho {
        let watch = s.mode == Mode::Watch;
        SettingsEcho {
            mode: if watch { "watch" } else { "play" },
            controller: watch.then(|| s.controller.clone()),
            obs: watch.then(|| s.obs.name()),
            visibility: s.visibility.name(),
            speed: s.speed,
        }
    }
}

/// The state after a step (or after the reset, step 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameMsg {
    /// Control steps taken.
    pub step: u32,
    /// `[agent_x, agent_y, block_x, block_y, block_angle]`, px and rad (gym_pusht's state).
    pub obs: [f64; 5],
    /// The action of this step (None at step 0 and while waiting), px.
    pub action: Option<[f64; 2]>,
    /// Coverage of the goal, [0, 1].
    pub coverage: f64,
    /// Pushes counted by the simulator.
    pub pushes: u32,
    /// `waiting` (Play: until the pointer reaches the pusher), `running`, `paused`,
    /// or the outcome kind once it ended.
    pub status: String,
    /// The pointer sequence number the action came from (Play).
    pub seq: u64,
    /// A camera frame, a PNG data URL: the one a vision controller saw (Watch), and for an
    /// arm the calibrated 96 × 96 camera's with every view.
    pub camera: Option<String>,
    /// An arm's arena view, the overview camera's frame ([`crate::view::VIEW_PX`] px), a PNG
    /// data URL; None for the planar world (drawn from `obs`) and between an arm's frames.
    pub view: Option<String>,
    /// Where the server's time went for a frame that carries a view (None otherwise): the
    /// page adds its own stages and the browser test reports them (docs/serve.md, Latency).
    pub timing: Option<FrameTiming>,
}

/// The server's stages of an arm's frame, ms (wall clock, the session's thread).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrameTiming {
    /// From the session taking the pointer message `seq` to the start of the step that used
    /// it: the wait for the 10 Hz tick (None for a frame no step made).
    pub wait_ms: Option<f64>,
    /// The world's step (None for a frame no step made).
    pub step_ms: Option<f64>,
    /// Rendering the arena view (the overview camera).
    pub view_ms: f64,
    /// Rendering the calibrated camera.
    pub camera_ms: f64,
    /// Encoding both frames (PNG, base64 data URLs).
    pub encode_ms: f64,
    /// From the session taking the pointer message `seq` to this frame being queued for the
    /// socket (None before any pointer message).
    pub pointer_to_queued_ms: Option<f64>,
}

/// How an episode ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EpisodeEnd {
    /// Outcome kind (`success`, `timeout`, `escaped`, `controller error`, ...).
    pub outcome: &'static str,
    /// Its full text (with the error message).
    pub detail: String,
    /// Reached the success rule.
    pub success: bool,
    /// Steps taken.
    pub steps: u32,
    /// Final coverage, [0, 1].
    pub coverage: f64,
    /// Pushes.
    pub pushes: u32,
    /// Reset seed.
    pub seed: u64,
    /// With recording on: `writing` (handed to the recorder; a `record` message follows),
    /// or why it is not recorded.
    pub recorded: Option<String>,
}

/// What the server sends.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ServerMsg {
    /// First message of a session.
    Hello {
        /// The session's number.
        session: u64,
        /// pushbench version.
        version: &'static str,
    },
    /// A new episode's geometry.
    Scene {
        /// The settings in force.
        settings: SettingsEcho,
        /// The geometry.
        scene: Box<Scene>,
    },
    /// A state.
    Frame(FrameMsg),
    /// The action target as the server now holds it: sent for each pointer message in Play
    /// as soon as the session has it queued (it takes it before its next step).
    Target {
        /// The pointer message's sequence number.
        seq: u64,
        /// The target, px (clamped to the arena).
        action: [f64; 2],
    },
    /// The episode ended.
    EpisodeEnd(EpisodeEnd),
    /// The recording's status.
    Record(RecordStatus),
    /// Something the page sent was refused (the session goes on).
    Error {
        /// What was wrong.
        message: String,
    },
    /// Reply to `ping`.
    Pong {
        /// The page's clock, as sent.
        t: f64,
    },
}

impl ServerMsg {
    /// The JSON text frame.
    pub fn to_text(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            format!(r#"{{"type":"error","message":"cannot encode a message: {e}"}}"#)
        })
    }

    /// An error frame.
    pub fn error(message: impl Into<String>) -> ServerMsg {
        ServerMsg::Error {
            message: message.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn any(_: &str) -> bool {
        true
    }

    #[test]
    fn parses_every_message_and_refuses_malformed_ones() {
        let m = parse_client(r#"{"type":"pointer","x":1.5,"y":2,"seq":7}"#).unwrap();
        assert_eq!(
            m,
            ClientMsg::Pointer {
                x: 1.5,
                y: 2.0,
                seq: 7
            }
        );
        assert_eq!(
            parse_client(r#"{"type":"restart"}"#).unwrap(),
            ClientMsg::Restart
        );
        for bad in [
            "",
            "nope",
            "[]",
            r#"{"type":"warp"}"#,
            r#"{"type":"pointer","x":"1","y":2}"#,
            r#"{"type":"pointer","x":1}"#,
            r#"{"type":"pointer","x":1,"y":2,"z":3}"#,
            r#"{"type":"speed","value":-1}"#,
            r#"{"type":"configure","mode":"play","task":"push-t","seed":-4}"#,
            r#"{"type":"configure","mode":"play","task":"push-t","seed":1,"extra":1}"#,
            r#"{"type":"pointer","x":1e999,"y":2}"#,
        ] {
            assert!(parse_client(bad).is_err(), "{bad} was accepted");
        }
    }

    #[test]
    fn configure_checks_every_value() {
        let ok = |s: &str| match parse_client(s).unwrap() {
            ClientMsg::Configure(c) => c.validate(&any),
            other => panic!("{other:?}"),
        };
        let s = ok(r#"{"type":"configure","mode":"play","task":"alphabet","letter":"b","seed":3}"#)
            .unwrap();
        assert_eq!((s.task, s.seed, s.speed), (Task::Alphabet('B'), 3, 1));
        assert_eq!(s.embodiment, pushbench_harness::Embodiment::Planar);
        let s = ok(
            r#"{"type":"configure","mode":"play","task":"push-t","seed":0,"embodiment":"franka"}"#,
        )
        .unwrap();
        assert_eq!(s.embodiment, pushbench_harness::Embodiment::Franka);
        for bad in [
            r#"{"type":"configure","mode":"fly","task":"push-t","seed":1}"#,
            r#"{"type":"configure","mode":"play","task":"alphabet","seed":1}"#,
            r#"{"type":"configure","mode":"play","task":"alphabet","letter":"AB","seed":1}"#,
            r#"{"type":"configure","mode":"play","task":"alphabet","letter":"7","seed":1}"#,
            r#"{"type":"configure","mode":"play","task":"push-t","seed":99999999999}"#,
            r#"{"type":"configure","mode":"play","task":"push-t","seed":1,"visibility":"x"}"#,
            r#"{"type":"configure","mode":"play","task":"push-t","seed":1,"world":"perturbed"}"#,
            r#"{"type":"configure","mode":"play","task":"push-t","seed":1,"embodiment":"kuka"}"#,
            r#"{"type":"configure","mode":"watch","task":"push-t","seed":1,"speed":11}"#,
            r#"{"type":"configure","mode":"watch","task":"push-t","seed":1,"obs":"x"}"#,
        ] {
            assert!(ok(bad).is_err(), "{bad} was accepted");
        }
        let c = match parse_client(
            r#"{"type":"configure","mode":"watch","task":"push-t","seed":1,"controller":"ext:sh"}"#,
        )
        .unwrap()
        {
            ClientMsg::Configure(c) => c,
            _ => unreachable!(),
        };
        let err = c.validate(&|n| !n.starts_with("ext:")).unwrap_err();
        assert!(err.contains("not offered"), "{err}");
    }
}
