//! `pushbench policy`: serves a built-in controller over the JSON-lines policy protocol
//! (docs/contracts.md) on stdin → stdout, one reply per request, so any environment that speaks
//! gym_pusht's observation format (the real gym_pusht included) can drive it. A reset may
//! name an arm (`"embodiment": "franka" | "ur5e"`): without a spec the server then builds
//! that arms world's spec, so an external driver of an arm (e.g. the Python `PushArmEnv`)
//! gets the controller served for it. A reset without a spec may also name a perturbed
//! world (`"world": "perturbed"`, `"perturb": "NAME=VALUE,..."`, `"seed": N`): the spec the
//! server builds then states that episode's drawn physics as `eval` would (under `full`;
//! latency and noise are the driver's, between it and its world, and never stated).
//!
//! Malformed requests get `{"error": "..."}` and the server keeps serving; end of input
//! exits 0. Blank lines are not requests and get no reply. Input is read as raw bytes, at
//! most [`protocol::MAX_LINE_BYTES`] (16 MiB, the external-controller side's cap) per line:
//! a longer line, or one that is not UTF-8, is answered with an error like any other
//! malformed request.

use std::collections::HashMap;
use std::io::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};

use clap::Args;
use pushbench_control::protocol::{self, Reply, Request, ResetRequest};
use pushbench_control::{Controller, ObsKind, Observation, registry};
use pushbench_harness::{Embodiment, World};
use pushbench_sim::env::{EnvConfig, Task};
use pushbench_sim::perturb::{Overrides, WorldChoice, WorldKind};
use pushbench_sim::spec::{TaskSpec, Visibility};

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
    /// Specs built for resets that carried none, by embodiment, task and visibility (an
    /// arms world takes a while to build).
    specs: HashMap<(Embodiment, Task, Visibility), TaskSpec>,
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
        let spec_embodiment = r.spec.as_ref().and_then(|s| s.embodiment.as_deref());
        let embodiment = match r.embodiment.as_deref().or(spec_embodiment) {
            Some(name) => Embodiment::parse(name).map_err(|e| e.to_string())?,
            None => Embodiment::Planar,
        };
        let spec = match &r.spec {
            Some(s) => {
                let named = s.embodiment.as_deref().unwrap_or("planar");
                if Embodiment::parse(named).ok() != Some(embodiment) {
                    return Err(format!(
                        "the reset names embodiment {embodiment} but its spec {named:?}"
                    ));
                }
                consistent(r, s)?;
                s.clone()
            }
            None => {
                let task = task_of(r)?;
                let visibility = r.visibility.unwrap_or(self.default_visibility);
                let mut spec = self.built_spec(embodiment, task, visibility)?;
                if let Some(p) = world_of(r, embodiment)? {
                    let block = pushbench_sim::block::for_task(task).map_err(|e| e.to_string())?;
                    p.state_in_spec(block, &mut spec);
                }
                spec
            }
        };
        if r.spec.is_some() && (r.world.is_some() || r.perturb.is_some() || r.seed.is_some()) {
            return Err(
                "world, perturb and seed shape the spec the server builds: send them without a spec (a spec states its world itself)".into(),
            );
        }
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

    /// The benchmark spec (fixed goal, the task's step limit) of `task` in the world of
    /// `embodiment`.
    fn built_spec(
        &mut self,
        embodiment: Embodiment,
        task: Task,
        visibility: Visibility,
    ) -> Result<TaskSpec, String> {
        if let Some(s) = self.specs.get(&(embodiment, task, visibility)) {
            return Ok(s.clone());
        }
        let spec = match embodiment {
            Embodiment::Planar => TaskSpec::for_task(task, visibility).map_err(|e| e.to_string()),
            _ => World::new(embodiment, EnvConfig::benchmark(task))
                .and_then(|mut w| w.spec(visibility))
                .map_err(|e| e.to_string()),
        }?;
        self.specs
            .insert((embodiment, task, visibility), spec.clone());
        Ok(spec)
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
    // `blind` withholds the letter's name: a reset may name it, its spec does not.
    let withheld = spec.visibility == Visibility::Blind && spec.letter.is_none();
    if spec.letter != r.letter && !withheld {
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

/// The perturbed world a reset without a spec names (None: gym_pusht's): `world` and
/// `perturb` as `--world`/`--perturb`, drawn for `seed`.
fn world_of(
    r: &ResetRequest,
    embodiment: Embodiment,
) -> Result<Option<pushbench_sim::perturb::Perturbation>, String> {
    let kind = match r.world.as_deref() {
        Some(w) => WorldKind::parse(w).map_err(|e| e.to_string())?,
        None => WorldKind::Nominal,
    };
    let overrides =
        Overrides::parse(r.perturb.as_deref().unwrap_or("")).map_err(|e| e.to_string())?;
    let choice = WorldChoice { kind, overrides };
    if choice.is_nominal() {
        return Ok(None);
    }
    if embodiment != Embodiment::Planar {
        return Err("perturbed worlds are planar only so far (embodiment planar)".into());
    }
    let seed = r
        .seed
        .ok_or("a perturbed world needs the episode's seed (\"seed\": N)")?;
    Ok(choice.perturbation(seed))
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
        specs: HashMap::new(),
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
