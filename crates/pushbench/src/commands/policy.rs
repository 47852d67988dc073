//! `pushbench policy`: serves a built-in controller over the JSON-lines policy protocol
//! (DESIGN.md) on stdin → stdout, one reply per request, so any environment that speaks
//! gym_pusht's observation format (the real gym_pusht included) can drive it.
//!
//! Malformed requests get `{"error": "..."}` and the server keeps serving; end of input
//! exits 0. Blank lines are not requests and get no reply. Input is read as raw bytes, at
//! most [`protocol::MAX_LINE_BYTES`] (16 MiB, the external-controller side's cap) per line:
//! a longer line, or one that is not UTF-8, is answered with an error like any other
//! malformed request.

use std::io::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};

use clap::Args;
use pushbench_control::protocol::{self, Reply, Request, ResetRequest};
use pushbench_control::{Controller, ObsKind, Observation, registry};
use pushbench_sim::env::Task;
use pushbench_sim::spec::TaskSpec;

use crate::args::{ObsArg, VisibilityArg};

/// Arguments of `pushbench policy`.
#[derive(Debug, Args)]
pub struct PolicyArgs {
    /// The built-in controller to serve [default: the best registered state controller].
    #[arg(long)]
    pub controller: Option<String>,
    /// Observation kind when a reset does not say.
    #[arg(long, value_enum, default_value = "state")]
    pub obs: ObsArg,
    /// Visibility of the spec built when a reset carries none and names no visibility.
    #[arg(long, value_enum, default_value = "full")]
    pub visibility: VisibilityArg,
}

/// The server's state between requests.
struct Server {
    name: String,
    default_obs: ObsKind,
    default_visibility: pushbench_sim::spec::Visibility,
    obs: ObsKind,
    controller: Option<Box<dyn Controller>>,
    ready: bool,
}

impl Server {
    fn handle(&mut self, line: &str) -> Reply {
        match protocol::parse_request(line) {
            Err(e) => Reply::Error(e.to_string()),
            Ok(Request::Reset(r)) => self.reset(&r).map_or_else(Reply::Error, |()| Reply::Ok),
            Ok(Request::Obs(s)) => self.act(Observation::State(s), ObsKind::State),
            Ok(Request::Pixels(img)) => self.act(Observation::Pixels(img), ObsKind::Vision),
        }
    }

    fn reset(&mut self, r: &ResetRequest) -> Result<(), String> {
        self.ready = false;
        let obs = match &r.obs {
            Some(o) => ObsKind::parse(o).map_err(|e| e.to_string())?,
            None => self.default_obs,
        };
        let task = task_of(r)?;
        let spec = match &r.spec {
            Some(s) => {
                consistent(r, s)?;
                s.clone()
            }
            None => TaskSpec::for_task(task, r.visibility.unwrap_or(self.default_visibility))
                .map_err(|e| e.to_string())?,
        };
        // The one validation boundary, before any controller (or Chipmunk) sees the spec.
        spec.validate().map_err(|e| e.to_string())?;
        if self.controller.is_none() || obs != self.obs {
            self.controller = None;
            self.controller = Some(registry::make(&self.name, obs).map_err(|e| e.to_string())?);
            self.obs = obs;
        }
        let c = self.controller.as_mut().ok_or("no controller")?;
        match catch_unwind(AssertUnwindSafe(|| c.reset(&spec))) {
            Ok(Ok(())) => {
                self.ready = true;
                Ok(())
            }
            Ok(Err(e)) => Err(e.to_string()),
            Err(_) => {
                self.controller = None;
                Err("the controller panicked in reset".into())
            }
        }
    }

    fn act(&mut self, obs: Observation, kind: ObsKind) -> Reply {
        if !self.ready {
            return Reply::Error(
                "no episode: send a reset first (none was sent, or the last one failed)".into(),
            );
        }
        if kind != self.obs {
            let want = if self.obs == ObsKind::State {
                "obs"
            } else {
                "pixels"
            };
            return Reply::Error(format!(
                "this episode was reset for {} observations: send {want}",
                self.obs.name()
            ));
        }
        let Some(c) = self.controller.as_mut() else {
            return Reply::Error("send a reset first".into());
        };
        match catch_unwind(AssertUnwindSafe(|| c.act(&obs))) {
            Ok(Ok(a)) if a.iter().all(|v| v.is_finite()) => Reply::Action(a),
            Ok(Ok(a)) => Reply::Error(format!("the controller produced a non-finite action {a:?}")),
            Ok(Err(e)) => Reply::Error(e.to_string()),
            Err(_) => {
                self.controller = None;
                self.ready = false;
                Reply::Error("the controller panicked; send a reset".into())
            }
        }
    }
}

/// A reset's `spec` must describe what the reset names: its task, letter and visibility.
fn consistent(r: &ResetRequest, spec: &TaskSpec) -> Result<(), String> {
    if spec.task != r.task {
        return Err(format!(
            "the reset names task {:?} but its spec is for {:?}",
            r.task, spec.task
        ));
    }
    if spec.letter != r.letter {
        return Err(format!(
            "the reset names letter {:?} but its spec is for {:?}",
            r.letter, spec.letter
        ));
    }
    if let Some(v) = r.visibility
        && v != spec.visibility
    {
        return Err(format!(
            "the reset names visibility {} but its spec is redacted to {}",
            v.name(),
            spec.visibility.name()
        ));
    }
    Ok(())
}

/// The task a reset names.
fn task_of(r: &ResetRequest) -> Result<Task, String> {
    match (r.task.as_str(), r.letter.as_deref()) {
        ("push-t", None) => Ok(Task::PushT),
        ("push-t", Some(_)) => Err("push-t takes no letter".into()),
        ("alphabet", Some(l)) => crate::args::parse_letter(l)
            .map(Task::Alphabet)
            .map_err(|e| e.to_string()),
        ("alphabet", None) => Err("alphabet needs a letter".into()),
        (other, _) => Err(format!(
            "unknown task {other:?} (expected push-t or alphabet)"
        )),
    }
}

/// Serves until end of input.
pub fn run(args: &PolicyArgs) -> anyhow::Result<()> {
    let name = args
        .controller
        .clone()
        .unwrap_or_else(|| registry::best_state_controller(Task::PushT).to_string());
    // Fail at start-up, not on the first reset, for a name that cannot work.
    drop(registry::make(&name, args.obs.kind())?);
    let mut server = Server {
        name,
        default_obs: args.obs.kind(),
        default_visibility: args.visibility.visibility(),
        obs: args.obs.kind(),
        controller: None,
        ready: false,
    };
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    while let Some(line) = protocol::read_line(&mut input, protocol::MAX_LINE_BYTES)? {
        let reply = match line {
            Ok(l) if l.trim().is_empty() => continue,
            Ok(l) => server.handle(&l),
            Err(e) => Reply::Error(e.to_string()),
        };
        writeln!(out, "{}", protocol::reply_line(&reply))?;
        out.flush()?;
    }
    Ok(())
}
