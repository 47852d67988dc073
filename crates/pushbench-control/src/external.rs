//! A controller in another process, spoken to over the JSON-lines policy protocol.
//!
//! `--controller ext:"CMD ARGS"` runs `CMD ARGS` through `sh -c` once per harness worker and
//! reuses it across episodes (one `reset` per episode). Every reply must arrive within a
//! per-step timeout: a reader thread forwards stdout lines over a channel and the controller
//! waits with `recv_timeout`. A crash, hang, malformed reply or non-finite action becomes a
//! [`ControlError::External`] (the harness records it as the episode's failure) and the
//! process is killed; the next `reset` starts a fresh one, so one bad episode never stops
//! a run.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Write};
use std::os::unix::process::CommandExt;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

use pushbench_sim::spec::TaskSpec;

use crate::controller::{Action, ControlError, Controller, ObsKind, Observation};
use crate::protocol::{self, Reply};

/// Default time an external controller gets for one reply, ms.
pub const DEFAULT_TIMEOUT_MS: u64 = 5000;
/// Lines of the process's stderr kept to explain a crash.
const STDERR_TAIL_LINES: usize = 8;
/// How long to wait for an exit status after the process closed its stdout, ms.
const EXIT_WAIT_MS: u64 = 500;
/// How long a healthy process gets to exit on end of input before it is killed, ms.
const GRACE_MS: u64 = 200;

/// An external controller (see the module docs).
pub struct ExternalController {
    command: String,
    obs: ObsKind,
    timeout: Duration,
    process: Option<Process>,
    /// The process accepted the last reset (else `act` has no episode to play).
    episode: bool,
}

impl std::fmt::Debug for ExternalController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExternalController")
            .field("command", &self.command)
            .field("obs", &self.obs)
            .finish()
    }
}

impl ExternalController {
    /// A controller that runs `command` (a shell command line) on first reset, feeding it
    /// `obs` observations and allowing `timeout` per reply.
    pub fn new(
        command: &str,
        obs: ObsKind,
        timeout: Duration,
    ) -> Result<ExternalController, ControlError> {
        let command = command.trim();
        if command.is_empty() {
            return Err(ControlError::Invalid(
                "ext: needs a command, e.g. ext:\"python3 policy.py\"".into(),
            ));
        }
        if timeout.is_zero() {
            return Err(ControlError::Invalid(
                "the external controller timeout must be positive".into(),
            ));
        }
        Ok(ExternalController {
            command: command.to_string(),
            obs,
            timeout,
            process: None,
            episode: false,
        })
    }

    /// The process id of the running controller process, if one is running (for tests).
    pub fn pid(&self) -> Option<u32> {
        self.process.as_ref().map(|p| p.child.id())
    }

    /// Kills the process at once (after a failure: it may be hung).
    fn kill(&mut self) {
        if let Some(mut p) = self.process.take() {
            p.kill_now();
        }
    }

    /// Sends one request and reads its reply; on any transport failure the process is
    /// killed so the next reset restarts it.
    fn exchange(&mut self, line: &str) -> Result<Reply, ControlError> {
        let process = self.process.as_mut().ok_or(ControlError::NotReset)?;
        let result = process.request(line, self.timeout);
        if result.is_err() {
            self.kill();
        }
        result
    }
}

impl Controller for ExternalController {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        self.episode = false;
        crate::controller::check_spec(spec)?;
        if self.process.as_mut().is_some_and(|p| !p.alive()) {
            self.process = None;
        }
        if self.process.is_none() {
            self.process = Some(Process::spawn(&self.command)?);
        }
        match self.exchange(&protocol::reset_line(spec, self.obs))? {
            Reply::Ok => {
                self.episode = true;
                Ok(())
            }
            Reply::Error(e) => Err(ControlError::External(format!("reset refused: {e}"))),
            Reply::Action(a) => {
                self.kill();
                Err(ControlError::External(format!(
                    "replied {a:?} to a reset instead of {{\"ok\": true}}"
                )))
            }
        }
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        if !self.episode {
            return Err(ControlError::NotReset);
        }
        let line = match (obs, self.obs) {
            (Observation::State(s), ObsKind::State) => protocol::obs_line(s),
            (Observation::Pixels(img), ObsKind::Vision) => {
                protocol::pixels_line(img).map_err(|e| ControlError::Invalid(e.to_string()))?
            }
            (Observation::State(_), ObsKind::Vision) => {
                return Err(ControlError::WrongObservation("state"));
            }
            (Observation::Pixels(_), ObsKind::State) => {
                return Err(ControlError::WrongObservation("vision"));
            }
        };
        match self.exchange(&line)? {
            Reply::Action(a) if a.iter().all(|v| v.is_finite()) => Ok(a),
            Reply::Action(a) => Err(ControlError::External(format!("non-finite action {a:?}"))),
            Reply::Error(e) => Err(ControlError::External(format!("replied error: {e}"))),
            Reply::Ok => {
                self.kill();
                Err(ControlError::External(
                    "replied {\"ok\": true} to an observation instead of an action".into(),
                ))
            }
        }
    }
}

/// One running controller process with its reply channel and stderr tail.
struct Process {
    child: Child,
    stdin: Option<ChildStdin>,
    /// Killed and reaped: its pid (and group id) may belong to someone else now.
    reaped: bool,
    replies: Receiver<std::io::Result<String>>,
    stderr_tail: Arc<Mutex<VecDeque<String>>>,
}

impl Process {
    /// Starts `sh -c command` in its own process group (so a kill reaches its children).
    fn spawn(command: &str) -> Result<Process, ControlError> {
        let mut child = Command::new("sh")
            .arg("-c")
            .arg(command)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()
            .map_err(|e| ControlError::External(format!("cannot start `sh -c {command}`: {e}")))?;
        let (Some(stdin), Some(stdout), Some(stderr)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(ControlError::External("child process has no pipes".into()));
        };
        let (tx, replies) = channel();
        thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            loop {
                // Capped at protocol::MAX_LINE_BYTES; an over-long or non-UTF-8 reply is an
                // error of its own (the process is then killed by `exchange`).
                match protocol::read_line(&mut reader, protocol::MAX_LINE_BYTES) {
                    Ok(None) => break,
                    Ok(Some(line)) => {
                        let line = line.map_err(|e| std::io::Error::other(format!("reply {e}")));
                        if tx.send(line).is_err() {
                            break;
                        }
                    }
                    Err(e) => {
                        let _ = tx.send(Err(e));
                        break;
                    }
                }
            }
        });
        let stderr_tail = Arc::new(Mutex::new(VecDeque::new()));
        let tail = Arc::clone(&stderr_tail);
        thread::spawn(move || {
            for line in BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if let Ok(mut t) = tail.lock() {
                    if t.len() == STDERR_TAIL_LINES {
                        t.pop_front();
                    }
                    t.push_back(line);
                }
            }
        });
        Ok(Process {
            child,
            stdin: Some(stdin),
            reaped: false,
            replies,
            stderr_tail,
        })
    }

    fn alive(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }

    fn request(&mut self, line: &str, timeout: Duration) -> Result<Reply, ControlError> {
        // Drain replies nobody asked for (they would desynchronise the stream).
        if let Ok(extra) = self.replies.try_recv() {
            let extra = extra.map(|l| l.trim().to_string()).unwrap_or_default();
            return Err(ControlError::External(format!(
                "unrequested output {:?}",
                clip(&extra)
            )));
        }
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(ControlError::External("its input is closed".into()));
        };
        let written = stdin
            .write_all(line.as_bytes())
            .and_then(|()| stdin.write_all(b"\n"))
            .and_then(|()| stdin.flush());
        if written.is_err() {
            return Err(ControlError::External(self.death_note()));
        }
        match self.replies.recv_timeout(timeout) {
            Ok(Ok(reply)) => protocol::parse_reply(&reply).map_err(|e| {
                ControlError::External(format!("malformed reply {:?}: {e}", clip(reply.trim())))
            }),
            Ok(Err(e)) => Err(ControlError::External(format!(
                "reading its output failed: {e}"
            ))),
            Err(RecvTimeoutError::Timeout) => Err(ControlError::External(format!(
                "no reply within {} ms (hung?)",
                timeout.as_millis()
            ))),
            Err(RecvTimeoutError::Disconnected) => Err(ControlError::External(self.death_note())),
        }
    }

    /// Why the process stopped talking: its exit status (waited for briefly) and stderr tail.
    fn death_note(&mut self) -> String {
        let deadline = Instant::now() + Duration::from_millis(EXIT_WAIT_MS);
        let status = loop {
            match self.child.try_wait() {
                Ok(Some(s)) => break Some(s),
                Ok(None) if Instant::now() < deadline => thread::sleep(Duration::from_millis(5)),
                _ => break None,
            }
        };
        // Give the stderr reader a moment to collect the last lines.
        thread::sleep(Duration::from_millis(20));
        let tail = self
            .stderr_tail
            .lock()
            .map(|t| t.iter().cloned().collect::<Vec<_>>().join(" | "))
            .unwrap_or_default();
        let mut note = match status {
            Some(s) => format!("process exited ({s})"),
            None => "process closed its output".to_string(),
        };
        if !tail.is_empty() {
            note.push_str(&format!("; stderr: {}", clip(&tail)));
        }
        note
    }
}

impl Process {
    /// SIGKILL to the whole process group (the shell and whatever it started), then reap.
    fn kill_now(&mut self) {
        self.stdin = None;
        if std::mem::replace(&mut self.reaped, true) {
            return;
        }
        if let Ok(pid) = i32::try_from(self.child.id()) {
            // SAFETY: kill(2) on the process group created for this child; no memory is touched.
            unsafe {
                libc::kill(-pid, libc::SIGKILL);
            }
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Process {
    /// A normal end: close its input (the protocol's end of input), give it a moment to
    /// exit by itself, then kill whatever is left of its process group.
    fn drop(&mut self) {
        self.stdin = None;
        let deadline = Instant::now() + Duration::from_millis(GRACE_MS);
        while Instant::now() < deadline && matches!(self.child.try_wait(), Ok(None)) {
            thread::sleep(Duration::from_millis(5));
        }
        self.kill_now();
    }
}

/// At most 200 characters of `s`, for error messages.
fn clip(s: &str) -> String {
    const MAX_CHARS: usize = 200;
    if s.chars().count() <= MAX_CHARS {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(MAX_CHARS).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::spec::Visibility;

    fn spec() -> TaskSpec {
        TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap()
    }

    fn ext(cmd: &str) -> ExternalController {
        ExternalController::new(cmd, ObsKind::State, Duration::from_millis(2000)).unwrap()
    }

    const ECHO: &str = r#"while read -r line; do case "$line" in *reset*) echo '{"ok": true}';; *) echo '{"action": [1, 2]}';; esac; done"#;

    #[test]
    fn talks_to_a_shell_controller_and_reuses_it() {
        let mut c = ext(ECHO);
        c.reset(&spec()).unwrap();
        let pid = c.pid();
        assert_eq!(c.act(&Observation::State([0.0; 5])).unwrap(), [1.0, 2.0]);
        c.reset(&spec()).unwrap();
        assert_eq!(c.pid(), pid, "the process is reused across episodes");
    }

    #[test]
    fn crash_garbage_and_hang_become_errors_and_restart() {
        let mut c = ext("exit 3");
        let e = c.reset(&spec()).unwrap_err().to_string();
        assert!(e.contains("exit status: 3"), "{e}");
        let mut c = ext("read -r line; echo garbage; sleep 100");
        let e = c.reset(&spec()).unwrap_err().to_string();
        assert!(e.contains("malformed reply \"garbage\""), "{e}");
        let mut c =
            ExternalController::new("sleep 100", ObsKind::State, Duration::from_millis(100))
                .unwrap();
        let e = c.reset(&spec()).unwrap_err().to_string();
        assert!(e.contains("no reply within 100 ms"), "{e}");
        assert_eq!(c.pid(), None, "a hung process is killed");
        let e2 = c.reset(&spec()).unwrap_err().to_string();
        assert!(
            e2.contains("no reply within"),
            "restarted and timed out again: {e2}"
        );
    }

    #[test]
    fn non_finite_and_wrong_replies() {
        let mut c = ext(
            r#"read -r l; echo '{"ok": true}'; read -r l; echo '{"action": [NaN, 1]}'; sleep 100"#,
        );
        c.reset(&spec()).unwrap();
        let e = c
            .act(&Observation::State([0.0; 5]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("malformed reply"), "{e}");
        let mut c = ext(r#"read -r l; echo '{"error": "no spec"}'"#);
        assert!(
            c.reset(&spec())
                .unwrap_err()
                .to_string()
                .contains("reset refused: no spec")
        );
    }

    #[test]
    fn empty_command_is_rejected() {
        assert!(ExternalController::new("  ", ObsKind::State, Duration::from_millis(1)).is_err());
    }
}
