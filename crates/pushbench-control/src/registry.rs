//! Controllers by name: what `--controller NAME` resolves to.
//!
//! Every built-in controller is one line of [`ENTRIES`]; `ext:"CMD ARGS"` names an
//! [`ExternalController`] instead. The harness and `pushbench policy` build controllers only
//! through [`make`], so a controller registered here is usable everywhere at once.

use std::time::Duration;

use pushbench_sim::task::Task;

use crate::controller::{ControlError, Controller, ObsKind};
use crate::external::{DEFAULT_TIMEOUT_MS, ExternalController};
use crate::trivial::{Hold, Random};

/// Builds a fresh controller for one kind of observation.
pub type MakeFn = fn(ObsKind) -> Result<Box<dyn Controller>, ControlError>;

/// One registered controller.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// The name `--controller` takes.
    pub name: &'static str,
    /// One line for `--help` and error messages.
    pub about: &'static str,
    /// The constructor (errors on an observation kind it does not take).
    pub make: MakeFn,
}

/// Every built-in controller, in listing order. Register a new one with one line here.
pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "contact",
        about: "geometric hybrid contact controller: plan, approach, push, retreat (Push-T)",
        make: make_contact,
    },
    Entry {
        name: "mpc",
        about: "receding-horizon MPC over push primitives with a digital twin (alphabet and Push-T)",
        make: make_mpc,
    },
    Entry {
        name: "dubins",
        about: "classical baseline: Dubins pushing (Zhou, Hou, Mason) through the direct adapter",
        make: make_dubins,
    },
    Entry {
        name: "dubins-refined",
        about: "Dubins pushing, same algorithm, refined adapter (recovery and reachability)",
        make: make_dubins_refined,
    },
    Entry {
        name: "hold",
        about: "keeps the pusher where it started (baseline: the reset coverage)",
        make: Hold::boxed,
    },
    Entry {
        name: "random",
        about: "uniformly random targets, seeded from the first observation",
        make: Random::boxed,
    },
];

/// `contact` from state, or from pixels through the perception wrapper (the controller then
/// plans on the perceived state and never sees the true one).
fn make_contact(obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
    let inner: Box<dyn Controller> = Box::new(crate::contact::new());
    Ok(match obs {
        ObsKind::State => inner,
        ObsKind::Vision => Box::new(crate::vision::wrap(inner)),
    })
}

/// `dubins` (direct adapter), state observations only.
fn make_dubins(obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
    match obs {
        ObsKind::State => Ok(Box::new(crate::dubins::direct())),
        ObsKind::Vision => Err(ControlError::WrongObservation("vision")),
    }
}

/// `dubins-refined`, state observations only.
fn make_dubins_refined(obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
    match obs {
        ObsKind::State => Ok(Box::new(crate::dubins::refined())),
        ObsKind::Vision => Err(ControlError::WrongObservation("vision")),
    }
}

/// `mpc` from state, or from pixels through the perception wrapper.
fn make_mpc(obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
    let inner: Box<dyn Controller> = Box::new(crate::mpc::MpcController::new());
    Ok(match obs {
        ObsKind::State => inner,
        ObsKind::Vision => Box::new(crate::vision::wrap(inner)),
    })
}

/// Prefix of an external controller's name: `ext:"python3 policy.py"`.
pub const EXTERNAL_PREFIX: &str = "ext:";

/// The names of the built-in controllers.
pub fn names() -> Vec<&'static str> {
    ENTRIES.iter().map(|e| e.name).collect()
}

/// Whether `name` is a built-in controller.
pub fn is_registered(name: &str) -> bool {
    ENTRIES.iter().any(|e| e.name == name)
}

/// A fresh controller by name: a built-in one, or `ext:CMD` (default reply timeout).
pub fn make(name: &str, obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
    make_with_timeout(name, obs, Duration::from_millis(DEFAULT_TIMEOUT_MS))
}

/// As [`make`], with the per-reply timeout of an external controller.
pub fn make_with_timeout(
    name: &str,
    obs: ObsKind,
    ext_timeout: Duration,
) -> Result<Box<dyn Controller>, ControlError> {
    if let Some(cmd) = name.strip_prefix(EXTERNAL_PREFIX) {
        return Ok(Box::new(ExternalController::new(
            strip_quotes(cmd),
            obs,
            ext_timeout,
        )?));
    }
    let entry = ENTRIES.iter().find(|e| e.name == name).ok_or_else(|| {
        ControlError::Invalid(format!(
            "unknown controller {name:?} (built in: {}; or ext:\"CMD ARGS\" for an external one)",
            names().join(", ")
        ))
    })?;
    (entry.make)(obs)
}

/// Checks a controller name without building anything (for early argument errors).
pub fn validate_name(name: &str) -> Result<(), ControlError> {
    match name.strip_prefix(EXTERNAL_PREFIX) {
        Some(cmd) if strip_quotes(cmd).trim().is_empty() => Err(ControlError::Invalid(
            "ext: needs a command, e.g. ext:\"python3 policy.py\"".into(),
        )),
        Some(_) => Ok(()),
        None if is_registered(name) => Ok(()),
        None => make(name, ObsKind::State).map(drop),
    }
}

/// `ext:"CMD"` may reach us with its quotes intact (e.g. from a config file): drop one pair.
fn strip_quotes(cmd: &str) -> &str {
    let t = cmd.trim();
    for q in ['"', '\''] {
        if let Some(inner) = t.strip_prefix(q).and_then(|s| s.strip_suffix(q)) {
            return inner;
        }
    }
    t
}

/// The best registered state controller for a task: the default of `pushbench eval`.
///
/// Walks a preference list and takes the first registered name, so registering
/// `contact` (or `mpc`) makes it the default with no change here.
pub fn best_state_controller(task: Task) -> &'static str {
    const PUSH_T: &[&str] = &["contact", "hold"];
    const ALPHABET: &[&str] = &["mpc", "contact", "hold"];
    let preferred = match task {
        Task::PushT => PUSH_T,
        Task::Alphabet(_) => ALPHABET,
    };
    preferred
        .iter()
        .copied()
        .find(|n| is_registered(n))
        .unwrap_or("hold")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_registered_controllers_and_rejects_unknown_ones() {
        for name in names() {
            make(name, ObsKind::State).unwrap();
        }
        let e = make("nope", ObsKind::State).err().unwrap().to_string();
        assert!(
            e.contains("unknown controller \"nope\"") && e.contains("hold"),
            "{e}"
        );
        assert!(validate_name("ext:").is_err());
        assert!(validate_name("ext:\"\"").is_err());
        assert!(validate_name("ext:python3 x.py").is_ok());
        assert!(validate_name("hold").is_ok());
    }

    #[test]
    fn best_state_controller_is_registered() {
        for task in [Task::PushT, Task::Alphabet('B')] {
            assert!(is_registered(best_state_controller(task)));
        }
    }

    #[test]
    fn quotes_are_stripped_once() {
        assert_eq!(strip_quotes("\"python3 a.py\""), "python3 a.py");
        assert_eq!(strip_quotes("'x'"), "x");
        assert_eq!(strip_quotes("x"), "x");
    }
}
