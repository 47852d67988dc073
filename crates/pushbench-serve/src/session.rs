//! One browser tab's world: a thread that owns its environment (and, in Watch, its
//! controller), takes the page's messages and streams states back.
//!
//! Play follows gym_pusht's teleoperation (`PushTEnv.teleop_agent`): nothing moves until the
//! pointer comes within 30 px of the pusher; from then on, every 100 ms (10 Hz) the world
//! steps toward the pointer's latest position and the pusher follows with the world's PD
//! lag. Watch steps a controller at ×1–×10 of that rate (an arm at most ×[`ARM_MAX_SPEED`]).
//! The thread ends, and its world is freed, when the page's socket closes.
//!
//! The world is the harness's [`World`], the planar one or an arm's, and every step goes
//! through the harness's step core ([`step_world`], then [`judge`] for the ending rules), so
//! a live episode ends exactly where `pushbench eval`'s would. The planar world is drawn by
//! the page from the streamed state; an arm's frames come from the world's renderer
//! ([`crate::view`]), at most one pair every [`ARM_FRAME_INTERVAL_MS`].

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::time::{Duration, Instant};

use pushbench_harness::{Embodiment, Ending, World, judge, step_world};
use pushbench_sim::render::Rgb8Image;
use tokio::sync::mpsc::Sender;

use crate::config::ServeConfig;
use crate::episode::{CAMERA_SIZE_PX, ControllerRun, EpisodeSettings, Mode, make_world};
use crate::protocol::{
    ClientMsg, EpisodeEnd, FrameMsg, FrameTiming, MAX_SEED, RecordRequest, ServerMsg, SettingsEcho,
    check_speed,
};
use crate::recorder::{Keep, RecordStatus, RecordedEpisode, Recorder, Target};
use crate::scene::Scene;
use crate::view::{VIEW_PX, png_data_url};

/// Distance from the pusher within which the pointer takes it over, px (gym_pusht's 30).
pub const GRAB_RADIUS_PX: f64 = 30.0;
/// Control period at ×1, ms (gym_pusht's 10 Hz).
pub const CONTROL_PERIOD_MS: u64 = 100;
/// Fastest Watch speed of an arm, × real time: an arm step costs ~12 ms of CPU and its
/// frames ~5 ms more, so ×2 (20 steps/s) keeps a session near a quarter of a core.
pub const ARM_MAX_SPEED: u32 = 2;
/// Shortest time between two frame pairs (arena view and camera) of an arm, ms: at most
/// 12.5 a second; the frame that ends an episode is always sent.
pub const ARM_FRAME_INTERVAL_MS: u64 = 80;
/// Messages from the page queued for a session before further ones are refused.
pub const INBOX: usize = 256;

/// What all sessions share.
pub struct SessionContext {
    /// The server's configuration (which controllers are allowed).
    pub cfg: ServeConfig,
    /// Writes recordings.
    pub recorder: Recorder,
    active: AtomicUsize,
    next_id: AtomicU64,
}

impl SessionContext {
    /// A context for `cfg`, starting its recorder.
    pub fn new(cfg: ServeConfig) -> SessionContext {
        let recorder = Recorder::start(cfg.record_root.clone());
        SessionContext {
            cfg,
            recorder,
            active: AtomicUsize::new(0),
            next_id: AtomicU64::new(1),
        }
    }

    /// Sessions running now.
    pub fn active(&self) -> usize {
        self.active.load(Ordering::SeqCst)
    }

    /// A place for one more session, unless `max_sessions` are running.
    pub fn try_acquire(self: &Arc<Self>) -> Option<Slot> {
        let max = self.cfg.limits.max_sessions;
        self.active
            .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| {
                (n < max).then_some(n + 1)
            })
            .ok()?;
        Some(Slot {
            ctx: self.clone(),
            id: self.next_id.fetch_add(1, Ordering::SeqCst),
        })
    }
}

/// A session's place in the count; given back when dropped (the session's thread ends).
pub struct Slot {
    ctx: Arc<SessionContext>,
    id: u64,
}

impl Drop for Slot {
    fn drop(&mut self) {
        self.ctx.active.fetch_sub(1, Ordering::SeqCst);
    }
}

/// The page side's handle: messages go in; dropping it ends the session.
pub struct SessionHandle {
    inbox: SyncSender<ClientMsg>,
    playing: Arc<AtomicBool>,
}

impl SessionHandle {
    /// Queues a message; `false` when the session's inbox is full (the message is dropped).
    pub fn send(&self, msg: ClientMsg) -> bool {
        !matches!(self.inbox.try_send(msg), Err(TrySendError::Full(_)))
    }

    /// Whether the session plays an episode in Play mode: its pointer messages are action
    /// targets, acknowledged ([`ServerMsg::Target`]) by the socket as soon as they are
    /// queued, so the page's target never waits for a step or an arm's frames in progress.
    pub fn takes_pointer(&self) -> bool {
        self.playing.load(Ordering::SeqCst)
    }
}

/// The action target of a pointer at (`x`, `y`) px: the point clamped to the arena.
pub fn pointer_target(x: f64, y: f64) -> [f64; 2] {
    let [x0, y0, x1, y1] = pushbench_sim::env::ARENA;
    [x.clamp(x0, x1), y.clamp(y0, y1)]
}

/// Starts a session thread in `slot`, sending to `out`.
pub fn spawn(slot: Slot, out: Sender<ServerMsg>) -> std::io::Result<SessionHandle> {
    let (tx, rx) = sync_channel(INBOX);
    let playing = Arc::new(AtomicBool::new(false));
    let flag = playing.clone();
    std::thread::Builder::new()
        .name(format!("pb-session-{}", slot.id))
        .spawn(move || {
            let mut s = Session {
                ctx: slot.ctx.clone(),
                out,
                live: None,
                record: None,
                playing: flag,
            };
            let hello = ServerMsg::Hello {
                session: slot.id,
                version: env!("CARGO_PKG_VERSION"),
            };
            if s.send(hello).is_ok() {
                s.run(rx);
            }
            drop(slot);
        })?;
    Ok(SessionHandle { inbox: tx, playing })
}

#[derive(Debug, Clone, PartialEq)]
enum Status {
    Waiting,
    Running,
    Paused,
    Ended(Ending),
}

impl Status {
    fn name(&self) -> String {
        match self {
            Status::Waiting => "waiting".into(),
            Status::Running => "running".into(),
            Status::Paused => "paused".into(),
            Status::Ended(o) => o.kind().into(),
        }
    }
}

struct Live {
    settings: EpisodeSettings,
    env: World,
    status: Status,
    target: Option<[f64; 2]>,
    target_seq: u64,
    /// When the session took pointer message `target_seq`.
    target_at: Option<Instant>,
    actions: Vec<[f64; 2]>,
    controller: Option<ControllerRun>,
    next_tick: Option<Instant>,
    /// When the last arm frames were sent.
    last_frames: Option<Instant>,
}

impl Live {
    fn period(&self) -> Duration {
        let speed = match self.settings.mode {
            Mode::Play => 1,
            Mode::Watch => self.settings.speed.max(1),
        };
        Duration::from_millis(CONTROL_PERIOD_MS) / speed
    }
}

struct Session {
    ctx: Arc<SessionContext>,
    out: Sender<ServerMsg>,
    live: Option<Live>,
    record: Option<Target>,
    /// Set while the live episode is in Play mode ([`SessionHandle::takes_pointer`]).
    playing: Arc<AtomicBool>,
}

/// Set when the page is gone: the session ends.
struct Gone;

impl Session {
    fn send(&self, msg: ServerMsg) -> Result<(), Gone> {
        self.out.blocking_send(msg).map_err(|_| Gone)
    }

    /// Frames may be dropped when the page reads too slowly; everything else waits.
    fn send_frame(&self, msg: ServerMsg) -> Result<(), Gone> {
        match self.out.try_send(msg) {
            Err(tokio::sync::mpsc::error::TrySendError::Closed(_)) => Err(Gone),
            _ => Ok(()),
        }
    }

    fn run(&mut self, rx: Receiver<ClientMsg>) {
        loop {
            let next = self.live.as_ref().and_then(|l| l.next_tick);
            let got = match next {
                Some(t) => rx.recv_timeout(t.saturating_duration_since(Instant::now())),
                None => rx.recv().map_err(|_| RecvTimeoutError::Disconnected),
            };
            let r = match got {
                Ok(msg) => self.handle(msg),
                Err(RecvTimeoutError::Timeout) => self.tick(),
                Err(RecvTimeoutError::Disconnected) => return,
            };
            if r.is_err() {
                return;
            }
        }
    }

    fn handle(&mut self, msg: ClientMsg) -> Result<(), Gone> {
        match msg {
            ClientMsg::Configure(c) => {
                let cfg = &self.ctx.cfg;
                match c.validate(&|name| cfg.controller_allowed(name)) {
                    Ok(settings) => self.start(settings),
                    Err(e) => self.send(ServerMsg::error(e)),
                }
            }
            ClientMsg::Restart => match self.live.as_ref().map(|l| l.settings.clone()) {
                Some(s) => self.start(s),
                None => self.send(ServerMsg::error("no episode to restart (configure first)")),
            },
            ClientMsg::NextSeed => match self.live.as_ref().map(|l| l.settings.clone()) {
                Some(mut s) => {
                    s.seed = if s.seed >= MAX_SEED { 0 } else { s.seed + 1 };
                    self.start(s)
                }
                None => self.send(ServerMsg::error("no episode yet (configure first)")),
            },
            ClientMsg::Pointer { x, y, seq } => self.pointer(x, y, seq),
            ClientMsg::Pause { on } => self.pause(on),
            ClientMsg::Speed { value } => {
                if let Err(e) = check_speed(value) {
                    return self.send(ServerMsg::error(e));
                }
                if let Some(l) = self.live.as_mut() {
                    l.settings.speed = speed_for(l.settings.embodiment, value);
                    let soonest = Instant::now() + l.period();
                    if let Some(t) = l.next_tick.as_mut() {
                        *t = (*t).min(soonest);
                    }
                }
                Ok(())
            }
            ClientMsg::Record(r) => self.record(r),
            ClientMsg::Ping { t } => self.send(ServerMsg::Pong { t }),
        }
    }

    fn start(&mut self, mut settings: EpisodeSettings) -> Result<(), Gone> {
        settings.speed = speed_for(settings.embodiment, settings.speed);
        // The same world again (restart, next seed) is reset, not rebuilt: an arm's MuJoCo
        // model takes a while to build.
        self.playing.store(false, Ordering::SeqCst);
        let reuse = self.live.take().filter(|l| {
            let (a, b) = (&l.settings, &settings);
            (a.task, a.world, a.embodiment) == (b.task, b.world, b.embodiment)
        });
        let mut env = match reuse {
            Some(l) => l.env,
            None => match make_world(settings.task, settings.world, settings.embodiment) {
                Ok(e) => e,
                Err(e) => return self.send(ServerMsg::error(e)),
            },
        };
        if let Err(e) = env.reset(settings.seed) {
            return self.send(ServerMsg::error(e.to_string()));
        }
        let scene = match Scene::of(&mut env, &settings) {
            Ok(s) => s,
            Err(e) => return self.send(ServerMsg::error(e)),
        };
        self.send(ServerMsg::Scene {
            settings: SettingsEcho::of(&settings),
            scene: Box::new(scene.clone()),
        })?;
        let mut live = Live {
            env,
            status: Status::Waiting,
            target: None,
            target_seq: 0,
            target_at: None,
            actions: Vec::new(),
            controller: None,
            next_tick: None,
            last_frames: None,
            settings,
        };
        let mut failed = None;
        if live.settings.mode == Mode::Watch {
            match ControllerRun::start(
                &live.settings.controller,
                live.settings.obs,
                CAMERA_SIZE_PX,
                &scene.spec,
            ) {
                Ok(run) => {
                    live.controller = Some(run);
                    live.status = Status::Running;
                    live.next_tick = Some(Instant::now() + live.period());
                }
                Err(o) => failed = Some(o),
            }
        }
        self.playing
            .store(live.settings.mode == Mode::Play, Ordering::SeqCst);
        self.live = Some(live);
        self.frame(None, None, None, true)?;
        match failed {
            Some(o) => self.end(o),
            None => Ok(()),
        }
    }

    /// Sends the state; `camera` is the frame a vision controller saw, `stepped` when and
    /// how long the step that made this state took. An arm's frames go with it when
    /// `force`d or at most every [`ARM_FRAME_INTERVAL_MS`].
    fn frame(
        &mut self,
        action: Option<[f64; 2]>,
        camera: Option<Rgb8Image>,
        stepped: Option<Stepped>,
        force: bool,
    ) -> Result<(), Gone> {
        let Some(l) = self.live.as_mut() else {
            return Ok(());
        };
        let arm = l.settings.embodiment != Embodiment::Planar;
        let now = Instant::now();
        let (view, camera, timing) = if arm && (force || frames_due(l.last_frames, now)) {
            l.last_frames = Some(now);
            let t = Instant::now();
            let view = l.env.figure_frame(VIEW_PX);
            let view_ms = ms_since(t);
            let t = Instant::now();
            let camera = camera.unwrap_or_else(|| l.env.observation_frame(CAMERA_SIZE_PX));
            let camera_ms = ms_since(t);
            let t = Instant::now();
            let urls = (png_data_url(&view), png_data_url(&camera));
            let timing = FrameTiming {
                wait_ms: stepped
                    .zip(l.target_at)
                    .map(|(s, p)| ms_between(p, s.started)),
                step_ms: stepped.map(|s| s.step_ms),
                view_ms,
                camera_ms,
                encode_ms: ms_since(t),
                // The frame is queued right after.
                pointer_to_queued_ms: l.target_at.map(ms_since),
            };
            (urls.0, urls.1, Some(timing))
        } else {
            (None, camera.and_then(|f| png_data_url(&f)), None)
        };
        let msg = ServerMsg::Frame(FrameMsg {
            step: l.env.steps(),
            obs: l.env.obs(),
            action,
            coverage: l.env.coverage(),
            pushes: l.env.pushes(),
            status: l.status.name(),
            seq: l.target_seq,
            camera,
            view,
            timing,
        });
        self.send_frame(msg)
    }

    fn pointer(&mut self, x: f64, y: f64, seq: u64) -> Result<(), Gone> {
        let Some(l) = self.live.as_mut() else {
            return Ok(());
        };
        if l.settings.mode != Mode::Play {
            return Ok(());
        }
        let target = pointer_target(x, y);
        l.target = Some(target);
        l.target_seq = seq;
        l.target_at = Some(Instant::now());
        let mut engaged = false;
        if l.status == Status::Waiting {
            let a = l.env.obs();
            if (target[0] - a[0]).hypot(target[1] - a[1]) < GRAB_RADIUS_PX {
                l.status = Status::Running;
                l.next_tick = Some(Instant::now() + l.period());
                engaged = true;
            }
        }
        // The socket acknowledged the target when it queued the message.
        if engaged {
            self.frame(None, None, None, false)
        } else {
            Ok(())
        }
    }

    fn pause(&mut self, on: bool) -> Result<(), Gone> {
        let Some(l) = self.live.as_mut() else {
            return Ok(());
        };
        match (&l.status, on) {
            (Status::Running, true) => {
                l.status = Status::Paused;
                l.next_tick = None;
            }
            (Status::Paused, false) => {
                l.status = Status::Running;
                l.next_tick = Some(Instant::now() + l.period());
            }
            _ => return Ok(()),
        }
        self.frame(None, None, None, true)
    }

    fn tick(&mut self) -> Result<(), Gone> {
        let Some(l) = self.live.as_mut() else {
            return Ok(());
        };
        if l.status != Status::Running {
            l.next_tick = None;
            return Ok(());
        }
        let (action, camera) = match l.controller.as_mut() {
            Some(run) => match run.act(&mut l.env) {
                Ok(got) => got,
                Err(o) => return self.end(o),
            },
            None => {
                let a = l.env.obs();
                (l.target.unwrap_or([a[0], a[1]]), None)
            }
        };
        let started = Instant::now();
        let step = match step_world(&mut l.env, action) {
            Ok(s) => s,
            Err(f) => return self.end(Ending::Failed(f)),
        };
        l.actions.push(action);
        let period = l.period();
        let now = Instant::now();
        l.next_tick = l.next_tick.map(|t| (t + period).max(now));
        // The step that ends the episode carries its final status.
        let ending = judge(&step);
        if let Some(o) = &ending {
            l.status = Status::Ended(o.clone());
        }
        let stepped = Stepped {
            started,
            step_ms: ms_since(started),
        };
        self.frame(Some(action), camera, Some(stepped), ending.is_some())?;
        match ending {
            Some(o) => self.end(o),
            None => Ok(()),
        }
    }

    fn end(&mut self, outcome: Ending) -> Result<(), Gone> {
        let Some(l) = self.live.as_mut() else {
            return Ok(());
        };
        // Ended by a step: its frame said so. Otherwise (the controller failed) say it now.
        let stepped_frame_said_it = l.status == Status::Ended(outcome.clone());
        l.status = Status::Ended(outcome.clone());
        l.next_tick = None;
        l.controller = None;
        let recorded = self.submit(&outcome);
        if !stepped_frame_said_it {
            self.frame(None, None, None, true)?;
        }
        let l = self.live.as_ref().expect("checked above");
        self.send(ServerMsg::EpisodeEnd(EpisodeEnd {
            outcome: outcome.kind(),
            detail: outcome.describe(),
            success: outcome.is_success(),
            steps: l.env.steps(),
            coverage: l.env.coverage(),
            pushes: l.env.pushes(),
            seed: l.settings.seed,
            recorded,
        }))
    }

    /// Hands the finished episode to the recorder if recording is on and it qualifies;
    /// says what happened.
    fn submit(&self, outcome: &Ending) -> Option<String> {
        let target = self.record.as_ref()?;
        let l = self.live.as_ref()?;
        if l.actions.is_empty() {
            return Some("not recorded: no step was taken".into());
        }
        if target.keep == Keep::Successful && !outcome.is_success() {
            return Some(format!("not recorded: {}", outcome.kind()));
        }
        let task = l.settings.task;
        let source = match l.settings.mode {
            Mode::Play => "human".to_string(),
            Mode::Watch => l.settings.controller.clone(),
        };
        self.ctx.recorder.append(
            target.clone(),
            RecordedEpisode {
                task: task.kind_name().to_string(),
                letter: task.letter(),
                seed: l.settings.seed,
                source,
                world: l.settings.world.name().to_string(),
                embodiment: l.settings.embodiment,
                actions: l.actions.clone(),
                success: outcome.is_success(),
                outcome: outcome.kind().to_string(),
                final_coverage: l.env.coverage(),
                pushes: l.env.pushes(),
            },
            self.out.clone(),
        );
        Some("writing".into())
    }

    fn record(&mut self, r: RecordRequest) -> Result<(), Gone> {
        if !r.on {
            self.record = None;
            return self.send(ServerMsg::Record(RecordStatus {
                keep: Keep::Successful.name().into(),
                ..RecordStatus::default()
            }));
        }
        let keep = match Keep::parse(r.keep.as_deref().unwrap_or("successful")) {
            Ok(k) => k,
            Err(e) => return self.send(ServerMsg::error(e)),
        };
        let name = r.dataset.unwrap_or_default();
        let format = r.format.unwrap_or_else(|| "lerobot".into());
        match self.ctx.recorder.target(&name, &format, keep) {
            Ok(t) => {
                self.record = Some(t.clone());
                self.ctx.recorder.status(t, None, self.out.clone());
                Ok(())
            }
            Err(e) => {
                self.record = None;
                self.send(ServerMsg::error(format!("recording not started: {e}")))
            }
        }
    }
}

/// When a step started and how long it took.
#[derive(Debug, Clone, Copy)]
struct Stepped {
    started: Instant,
    step_ms: f64,
}

/// Wall time since `t`, ms.
fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Wall time from `a` to `b` (0 if `b` is earlier), ms.
fn ms_between(a: Instant, b: Instant) -> f64 {
    b.saturating_duration_since(a).as_secs_f64() * 1e3
}

/// Whether an arm's frames are due at `now`, the last pair having gone at `last`: at most
/// one pair every [`ARM_FRAME_INTERVAL_MS`].
pub fn frames_due(last: Option<Instant>, now: Instant) -> bool {
    last.is_none_or(|t| {
        now.saturating_duration_since(t) >= Duration::from_millis(ARM_FRAME_INTERVAL_MS)
    })
}

/// The Watch speed an embodiment runs at: as asked, an arm at most ×[`ARM_MAX_SPEED`].
pub fn speed_for(embodiment: Embodiment, asked: u32) -> u32 {
    match embodiment {
        Embodiment::Planar => asked,
        Embodiment::Franka | Embodiment::Ur5e => asked.min(ARM_MAX_SPEED),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arms_frames_and_speed_are_bounded() {
        let t0 = Instant::now();
        let ms = Duration::from_millis;
        assert!(frames_due(None, t0));
        assert!(!frames_due(Some(t0), t0 + ms(ARM_FRAME_INTERVAL_MS - 1)));
        assert!(frames_due(Some(t0), t0 + ms(ARM_FRAME_INTERVAL_MS)));
        assert_eq!(speed_for(Embodiment::Planar, 10), 10);
        assert_eq!(speed_for(Embodiment::Franka, 10), ARM_MAX_SPEED);
        assert_eq!(speed_for(Embodiment::Ur5e, 1), 1);
    }
}
