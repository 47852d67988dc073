//! What `pushbench serve` serves: address, run folder, where recordings go, which external
//! controllers the page may start. Plain data, checked once at start.

use std::net::{IpAddr, Ipv4Addr};
use std::path::PathBuf;

use pushbench_control::registry::{self, EXTERNAL_PREFIX};

use crate::ServeError;
use crate::limits::Limits;

/// Default port of `pushbench serve`.
pub const DEFAULT_PORT: u16 = 8000;
/// Default folder (relative to the working directory) that recorded datasets go under.
pub const DEFAULT_RECORD_ROOT: &str = "pushbench-recordings";

/// The server's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ServeConfig {
    /// Address to listen on; loopback (127.0.0.1) unless the user says otherwise.
    pub host: IpAddr,
    /// Port; 0 picks a free one.
    pub port: u16,
    /// An `eval --out` folder to browse (Browse is off without one).
    pub run_dir: Option<PathBuf>,
    /// Folder under which the page's datasets are made (`ROOT/NAME`); the page names a
    /// dataset, never a path.
    pub record_root: PathBuf,
    /// `ext:"CMD"` controllers the page may start (Watch) and that run folders made with
    /// them may re-run (Browse). Only the command line can add one: a page, or a run folder
    /// from elsewhere, never starts a command of its own.
    pub ext_controllers: Vec<String>,
    /// Message sizes, rates and session count.
    pub limits: Limits,
}

impl Default for ServeConfig {
    fn default() -> Self {
        ServeConfig {
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: DEFAULT_PORT,
            run_dir: None,
            record_root: PathBuf::from(DEFAULT_RECORD_ROOT),
            ext_controllers: Vec::new(),
            limits: Limits::default(),
        }
    }
}

impl ServeConfig {
    /// Checks the values that need no file system (the run folder is opened at bind).
    pub fn validate(&self) -> Result<(), ServeError> {
        for name in &self.ext_controllers {
            if !name.starts_with(EXTERNAL_PREFIX) {
                return Err(ServeError::Config(format!(
                    "--controller {name:?}: only ext:\"CMD\" controllers are added this way \
                     (the built-in ones are always offered)"
                )));
            }
            registry::validate_name(name)
                .map_err(|e| ServeError::Config(format!("--controller {name:?}: {e}")))?;
        }
        self.limits.validate()?;
        if self.record_root.as_os_str().is_empty() {
            return Err(ServeError::Config("the record folder is empty".into()));
        }
        Ok(())
    }

    /// Whether only this machine can connect.
    pub fn is_loopback(&self) -> bool {
        self.host.is_loopback()
    }

    /// The warning to print when the server is reachable from other machines.
    pub fn exposure_warning(&self) -> Option<String> {
        (!self.is_loopback()).then(|| {
            format!(
                "warning: serving on {} — anyone who can reach this address can play, watch, \
                 start the listed controllers, write datasets under {} and read the run folder. \
                 There is no authentication; use --host 127.0.0.1 (the default) unless you \
                 mean it.",
                self.host,
                self.record_root.display()
            )
        })
    }

    /// The controller names the page may choose: every built-in one, then the allowed
    /// external ones.
    pub fn controller_names(&self) -> Vec<String> {
        registry::names()
            .into_iter()
            .map(String::from)
            .chain(self.ext_controllers.iter().cloned())
            .collect()
    }

    /// Whether the page (or a run folder) may use controller `name`.
    pub fn controller_allowed(&self, name: &str) -> bool {
        if name.starts_with(EXTERNAL_PREFIX) {
            self.ext_controllers.iter().any(|c| c == name)
        } else {
            registry::is_registered(name)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_ext_controllers_are_added_and_only_listed_ones_allowed() {
        let mut cfg = ServeConfig {
            ext_controllers: vec!["ext:python3 p.py".into()],
            ..ServeConfig::default()
        };
        cfg.validate().unwrap();
        assert!(cfg.controller_allowed("contact"));
        assert!(cfg.controller_allowed("ext:python3 p.py"));
        assert!(!cfg.controller_allowed("ext:rm -rf /"));
        assert!(!cfg.controller_allowed("nope"));
        assert!(cfg.is_loopback() && cfg.exposure_warning().is_none());
        cfg.ext_controllers = vec!["contact".into()];
        assert!(cfg.validate().is_err());
        cfg.ext_controllers = vec!["ext:".into()];
        assert!(cfg.validate().is_err());
        cfg.ext_controllers.clear();
        cfg.host = "0.0.0.0".parse().unwrap();
        assert!(
            cfg.exposure_warning()
                .unwrap()
                .contains("no authentication")
        );
    }
}
