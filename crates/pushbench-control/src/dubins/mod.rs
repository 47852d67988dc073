//! Dubins pushing: the classical baseline of the paper, Zhou, Hou and Mason's "Pushing
//! revisited: differential flatness, trajectory planning and stabilization" (IJRR 2019),
//! evaluated on Push-Alphabet through a benchmark adapter.
//!
//! The code keeps the two apart so the method can be read against the paper:
//! - [`algorithm`]: the method itself (limit surface, flatness, Dubins planning, stabilisation),
//!   unchanged between the two controllers.
//! - [`adapter`]: contact selection, collision-free approach, command conversion, probing
//!   identification of μ and re-engagement. Two presets: [`direct`] (`dubins`) and [`refined`]
//!   (`dubins-refined`, better recovery and reachability).
//!
//! See `docs/dubins.md` for the design and the measured results.

pub mod adapter;
pub mod algorithm;

use pushbench_sim::spec::TaskSpec;

use crate::{Action, ControlError, Controller, Observation};
use adapter::{Adapter, AdapterConfig};

/// Controller name of the direct adapter.
pub const DIRECT_NAME: &str = "dubins";
/// Controller name of the refined adapter.
pub const REFINED_NAME: &str = "dubins-refined";

/// Dubins pushing behind one adapter preset (a [`Controller`]; state observations only).
#[derive(Debug, Clone)]
pub struct DubinsController {
    config: AdapterConfig,
    adapter: Option<Adapter>,
}

impl DubinsController {
    /// A controller with an explicit adapter configuration.
    pub fn with_config(config: AdapterConfig) -> DubinsController {
        DubinsController {
            config,
            adapter: None,
        }
    }

    /// The controller's name (`dubins` or `dubins-refined`).
    pub fn name(&self) -> &'static str {
        self.config.name
    }

    /// The running adapter (after `reset`), for traces.
    pub fn adapter(&self) -> Option<&Adapter> {
        self.adapter.as_ref()
    }

    /// The adapter configuration.
    pub fn config(&self) -> &AdapterConfig {
        &self.config
    }
}

/// Dubins pushing with the initial benchmark adapter (controller `dubins`).
pub fn direct() -> DubinsController {
    DubinsController::with_config(AdapterConfig::direct())
}

/// Dubins pushing with the refined adapter (controller `dubins-refined`).
pub fn refined() -> DubinsController {
    DubinsController::with_config(AdapterConfig::refined())
}

/// The controller of a name (`dubins`, `dubins-refined`), if it is one of these.
pub fn by_name(name: &str) -> Option<DubinsController> {
    match name {
        DIRECT_NAME => Some(direct()),
        REFINED_NAME => Some(refined()),
        _ => None,
    }
}

impl Controller for DubinsController {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        self.adapter = None;
        crate::controller::check_spec(spec)?;
        self.adapter = Some(Adapter::new(self.config.clone(), spec)?);
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        let adapter = self.adapter.as_mut().ok_or(ControlError::NotReset)?;
        match obs {
            Observation::State(s) => adapter.act(s),
            Observation::Pixels(_) => Err(ControlError::WrongObservation("vision")),
        }
    }
}
