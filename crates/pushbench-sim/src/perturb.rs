//! Perturbed worlds (`--world perturbed`, `--perturb NAME=VALUE`): what a perturbed world
//! changes, as plain data, and how each episode's values are drawn.
//!
//! The nominal world is gym_pusht's and stays the default. A perturbed world is one a real
//! table could be: every episode draws, from its own seeded stream keyed by the episode seed
//! (so the reset draw of seed N, start state and goal, is the nominal one), a
//! [`Perturbation`] with one value per [`Axis`]:
//!
//! | axis | drawn | nominal | what it changes |
//! |---|---|---|---|
//! | `cog_offset_frac` | U[0, 0.15] | 0 | the block's centre of gravity moves by this fraction of the block's bounding box (x by its width, y by its height) ... |
//! | `cog_offset_angle_rad` | U[0, 2π) | 0 | ... in this direction of the body frame (x right, y down) |
//! | `moment_factor` | U[0.7, 1.4] | 1 | the moment about the new centre of gravity: the nominal moment moved there by the parallel-axis rule, times this |
//! | `pusher_friction` | U[0, 0.6] | 0 | Coulomb friction μ between pusher and block (set on the Chipmunk shapes) |
//! | `block_damping_tau_s` | U[0, 0.05] s | 0 | the block slides on: its velocity decays as exp(−t/τ) instead of vanishing every substep |
//! | `kp_factor`, `kv_factor` | U[0.7, 1.3] each | 1 | the pusher's PD gains kp (1/s²) and kv (1/s) |
//! | `latency_steps` | {0, 1, 2} | 0 | an action reaches the world this many control steps late |
//! | `obs_noise_px`, `obs_noise_deg` | fixed 1 px, 0.5° | 0 | Gaussian noise (σ) on the state observation's positions and angle |
//! | `camera_shift_x_px`, `camera_shift_y_px` | U[−2, 2] px each | 0 | the camera frame moves: a feature is seen this many px right / down |
//! | `camera_scale` | U[0.98, 1.02] | 1 | the camera zooms about the frame's centre by this factor |
//! | `brightness_levels` | U[−20, 20] | 0 | added to every channel, 8-bit levels |
//! | `color_gain_r`, `_g`, `_b` | U[0.9, 1.1] each | 1 | each channel multiplied by its gain |
//! | `image_noise_levels` | fixed 3 | 0 | Gaussian sensor noise (σ, 8-bit levels) on every channel of every pixel |
//!
//! The vision axes (the last eight, drawn after the others so every earlier axis keeps its
//! draw) change only the camera frame a vision controller is given (`--obs vision`).
//!
//! The block's mass stays (non-uniform density moves the centre of gravity, not the mass).
//! The damping range: a block sliding at 100 px/s coasts v·τ ≤ 5 px once the pusher leaves
//! it; a real block on a table (1 px = 1 mm, table friction μ ≈ 0.2–0.5) stops in 1–3 mm from
//! that speed, so the range spans quasi-static (gym_pusht) to a slippery table.
//!
//! The world applies the physical axes ([`Perturbation::world_parts`]); latency and noise sit
//! between the controller and the world, in the harness. Visibility `full` states the physical
//! values in the spec ([`Perturbation::state_in_spec`]); `shape` withholds them; latency and
//! noise are never stated. [`Overrides`] (`--perturb`) fix single axes: a drawn world with
//! some axes fixed, or the nominal world with some axes set (one-axis sweeps).

use std::fmt;

use pushbench_planar::constants::{DT_S, PD_GAINS, PUSHER_RADIUS_PX, SUBSTEPS};
use pushbench_planar::polygon::bounds;
use pushbench_planar::pusher::PusherModel;
use serde::{Deserialize, Serialize};

use crate::SimError;
use crate::block::BlockGeometry;
use crate::geometry::Point;
use crate::physics::WorldParts;
use crate::rng::NumpyRng;
use crate::spec::{TaskSpec, Visibility};
use crate::world::World;

/// The seed tag of the perturbation draw ("perturb"), xored into the episode seed's high
/// bits so the stream is neither the reset's nor the randomized goal's.
const DRAW_TAG: u128 = 0x0070_6572_7475_7262 << 64;
/// The seed tag of the observation-noise stream ("obsnoise").
const NOISE_TAG: u128 = 0x6f62_736e_6f69_7365 << 64;
/// The seed tag of the camera's sensor-noise stream ("imgnoise").
const IMAGE_NOISE_TAG: u128 = 0x696d_676e_6f69_7365 << 64;

/// One perturbed quantity (the names are `--perturb`'s and the `episodes.csv` columns').
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Centre-of-gravity offset, fraction of the block's bounding box per axis.
    CogOffsetFrac,
    /// Direction of the centre-of-gravity offset in the body frame, rad.
    CogOffsetAngleRad,
    /// Factor on the moment about the moved centre of gravity.
    MomentFactor,
    /// Pusher–block Coulomb friction coefficient.
    PusherFriction,
    /// Time constant of the block's velocity decay while it slides, s.
    BlockDampingTauS,
    /// Factor on the PD position gain kp.
    KpFactor,
    /// Factor on the PD velocity (derivative) gain kv.
    KvFactor,
    /// Action latency, control steps.
    LatencySteps,
    /// Standard deviation of the noise on observed positions, px.
    ObsNoisePx,
    /// Standard deviation of the noise on the observed block angle, degrees.
    ObsNoiseDeg,
    /// Camera shift: a feature appears this many px further right in the frame.
    CameraShiftXPx,
    /// Camera shift: a feature appears this many px further down in the frame.
    CameraShiftYPx,
    /// Camera zoom about the frame's centre (1: gym_pusht's).
    CameraScale,
    /// Brightness offset on every channel, 8-bit levels (of 255).
    BrightnessLevels,
    /// Gain on the red channel.
    ColorGainR,
    /// Gain on the green channel.
    ColorGainG,
    /// Gain on the blue channel.
    ColorGainB,
    /// σ of the Gaussian sensor noise on each channel of each pixel, 8-bit levels.
    ImageNoiseLevels,
}

/// What an axis is: its name, the range of its draw, the values `--perturb` accepts and its
/// nominal value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisInfo {
    /// snake_case name with its unit.
    pub name: &'static str,
    /// The drawn range `[lo, hi]` (`lo == hi`: a fixed value, not drawn).
    pub draw: [f64; 2],
    /// The values an override may take, `[lo, hi]`.
    pub limits: [f64; 2],
    /// The value of gym_pusht's world.
    pub nominal: f64,
    /// Whole numbers only.
    pub integer: bool,
}

impl Axis {
    /// Every axis, in the order of the draw and of the `episodes.csv` columns.
    pub const ALL: [Axis; 18] = [
        Axis::CogOffsetFrac,
        Axis::CogOffsetAngleRad,
        Axis::MomentFactor,
        Axis::PusherFriction,
        Axis::BlockDampingTauS,
        Axis::KpFactor,
        Axis::KvFactor,
        Axis::LatencySteps,
        Axis::ObsNoisePx,
        Axis::ObsNoiseDeg,
        Axis::CameraShiftXPx,
        Axis::CameraShiftYPx,
        Axis::CameraScale,
        Axis::BrightnessLevels,
        Axis::ColorGainR,
        Axis::ColorGainG,
        Axis::ColorGainB,
        Axis::ImageNoiseLevels,
    ];

    /// The axes of the camera frame, the last eight of [`Axis::ALL`] (they change only what
    /// a vision controller sees).
    pub const VISION: &'static [Axis] = Axis::ALL.split_at(10).1;

    /// The axis's name, ranges and nominal value (see the module docs for their meaning).
    pub fn info(self) -> AxisInfo {
        let tau = std::f64::consts::TAU;
        let (name, draw, limits, nominal, integer) = match self {
            Axis::CogOffsetFrac => ("cog_offset_frac", [0.0, 0.15], [0.0, 0.15], 0.0, false),
            Axis::CogOffsetAngleRad => ("cog_offset_angle_rad", [0.0, tau], [0.0, tau], 0.0, false),
            Axis::MomentFactor => ("moment_factor", [0.7, 1.4], [0.7, 1.4], 1.0, false),
            Axis::PusherFriction => ("pusher_friction", [0.0, 0.6], [0.0, 0.6], 0.0, false),
            Axis::BlockDampingTauS => ("block_damping_tau_s", [0.0, 0.05], [0.0, 0.05], 0.0, false),
            Axis::KpFactor => ("kp_factor", [0.7, 1.3], [0.7, 1.3], 1.0, false),
            Axis::KvFactor => ("kv_factor", [0.7, 1.3], [0.7, 1.3], 1.0, false),
            Axis::LatencySteps => ("latency_steps", [0.0, 2.0], [0.0, 4.0], 0.0, true),
            Axis::ObsNoisePx => ("obs_noise_px", [1.0, 1.0], [0.0, 5.0], 0.0, false),
            Axis::ObsNoiseDeg => ("obs_noise_deg", [0.5, 0.5], [0.0, 5.0], 0.0, false),
            Axis::CameraShiftXPx => ("camera_shift_x_px", [-2.0, 2.0], [-8.0, 8.0], 0.0, false),
            Axis::CameraShiftYPx => ("camera_shift_y_px", [-2.0, 2.0], [-8.0, 8.0], 0.0, false),
            Axis::CameraScale => ("camera_scale", [0.98, 1.02], [0.9, 1.1], 1.0, false),
            Axis::BrightnessLevels => (
                "brightness_levels",
                [-20.0, 20.0],
                [-60.0, 60.0],
                0.0,
                false,
            ),
            Axis::ColorGainR => ("color_gain_r", [0.9, 1.1], [0.5, 1.5], 1.0, false),
            Axis::ColorGainG => ("color_gain_g", [0.9, 1.1], [0.5, 1.5], 1.0, false),
            Axis::ColorGainB => ("color_gain_b", [0.9, 1.1], [0.5, 1.5], 1.0, false),
            Axis::ImageNoiseLevels => ("image_noise_levels", [3.0, 3.0], [0.0, 20.0], 0.0, false),
        };
        AxisInfo {
            name,
            draw,
            limits,
            nominal,
            integer,
        }
    }

    /// The axis's name (`pusher_friction`, ...).
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The axis called `name`; the error lists every name.
    pub fn parse(name: &str) -> Result<Axis, SimError> {
        Axis::ALL
            .into_iter()
            .find(|a| a.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Axis::ALL.iter().map(|a| a.name()).collect();
                SimError::Invalid(format!(
                    "unknown perturbation axis {name:?} (expected one of {})",
                    names.join(", ")
                ))
            })
    }

    /// `value` if this axis accepts it as an override, else why not.
    pub fn check(self, value: f64) -> Result<f64, SimError> {
        let info = self.info();
        let [lo, hi] = info.limits;
        if !value.is_finite() {
            return Err(SimError::Invalid(format!(
                "{}: must be finite, got {value}",
                info.name
            )));
        }
        if !(lo..=hi).contains(&value) {
            return Err(SimError::Invalid(format!(
                "{}: {value} is out of range [{lo}, {hi}]",
                info.name
            )));
        }
        if info.integer && value.fract() != 0.0 {
            return Err(SimError::Invalid(format!(
                "{}: must be a whole number of steps, got {value}",
                info.name
            )));
        }
        Ok(value)
    }
}

/// One episode's world: a value for every [`Axis`] (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    /// Centre-of-gravity offset, fraction of the block's bounding box (x of its width, y of
    /// its height), [0, 0.15].
    pub cog_offset_frac: f64,
    /// Direction of the offset in the body frame (x right, y down), rad.
    pub cog_offset_angle_rad: f64,
    /// Factor on the moment about the moved centre of gravity, [0.7, 1.4].
    pub moment_factor: f64,
    /// Pusher–block Coulomb friction coefficient μ, [0, 0.6].
    pub pusher_friction: f64,
    /// Time constant of the block's velocity decay while it slides, s (0: quasi-static).
    pub block_damping_tau_s: f64,
    /// Factor on the PD position gain kp.
    pub kp_factor: f64,
    /// Factor on the PD velocity gain kv.
    pub kv_factor: f64,
    /// Action latency, control steps.
    pub latency_steps: u32,
    /// σ of the noise on observed positions (pusher and block), px.
    pub obs_noise_px: f64,
    /// σ of the noise on the observed block angle, degrees.
    pub obs_noise_deg: f64,
    /// The camera frame's shift along x (right), px of the frame: a feature appears this
    /// much further right (absent in files written before the vision axes: 0).
    #[serde(default)]
    pub camera_shift_x_px: f64,
    /// The camera frame's shift along y (down), px of the frame.
    #[serde(default)]
    pub camera_shift_y_px: f64,
    /// The camera's zoom about the frame's centre (1: none).
    #[serde(default = "one")]
    pub camera_scale: f64,
    /// Brightness offset on every channel, 8-bit levels.
    #[serde(default)]
    pub brightness_levels: f64,
    /// Gain on the red channel.
    #[serde(default = "one")]
    pub color_gain_r: f64,
    /// Gain on the green channel.
    #[serde(default = "one")]
    pub color_gain_g: f64,
    /// Gain on the blue channel.
    #[serde(default = "one")]
    pub color_gain_b: f64,
    /// σ of the Gaussian sensor noise on each channel of each pixel, 8-bit levels.
    #[serde(default)]
    pub image_noise_levels: f64,
}

/// serde's default of a factor: 1.
fn one() -> f64 {
    1.0
}

/// The block's mass properties in a perturbed world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass (the nominal block's).
    pub mass: f64,
    /// Moment of inertia about the centre of gravity, mass·px².
    pub moment: f64,
    /// Centre of gravity, body frame, px.
    pub center_of_gravity: Point,
}

impl Perturbation {
    /// gym_pusht's world: every axis at its nominal value.
    pub fn nominal() -> Perturbation {
        let mut p = Perturbation {
            cog_offset_frac: 0.0,
            cog_offset_angle_rad: 0.0,
            moment_factor: 0.0,
            pusher_friction: 0.0,
            block_damping_tau_s: 0.0,
            kp_factor: 0.0,
            kv_factor: 0.0,
            latency_steps: 0,
            obs_noise_px: 0.0,
            obs_noise_deg: 0.0,
            camera_shift_x_px: 0.0,
            camera_shift_y_px: 0.0,
            camera_scale: 0.0,
            brightness_levels: 0.0,
            color_gain_r: 0.0,
            color_gain_g: 0.0,
            color_gain_b: 0.0,
            image_noise_levels: 0.0,
        };
        for axis in Axis::ALL {
            p.set(axis, axis.info().nominal);
        }
        p
    }

    /// The perturbed world of episode `seed`: every axis drawn, in [`Axis::ALL`]'s order,
    /// from the episode's own stream (numpy's generator seeded with the seed and a fixed
    /// tag): uniform over the axis's range, latency uniform over {0, 1, 2}, the noise σ
    /// fixed. The reset draw of the seed is untouched.
    pub fn draw(seed: u64) -> Perturbation {
        let mut rng = NumpyRng::from_seed(u128::from(seed) ^ DRAW_TAG);
        let mut p = Perturbation::nominal();
        for axis in Axis::ALL {
            let info = axis.info();
            let [lo, hi] = info.draw;
            let v = if lo == hi {
                lo
            } else if info.integer {
                // A valid constant range: `integers` cannot fail.
                rng.integers(lo as i64, hi as i64 + 1).unwrap_or(0) as f64
            } else {
                rng.uniform(lo, hi)
            };
            p.set(axis, v);
        }
        p
    }

    /// The value of `axis` (latency as a number of steps).
    pub fn get(&self, axis: Axis) -> f64 {
        match axis {
            Axis::CogOffsetFrac => self.cog_offset_frac,
            Axis::CogOffsetAngleRad => self.cog_offset_angle_rad,
            Axis::MomentFactor => self.moment_factor,
            Axis::PusherFriction => self.pusher_friction,
            Axis::BlockDampingTauS => self.block_damping_tau_s,
            Axis::KpFactor => self.kp_factor,
            Axis::KvFactor => self.kv_factor,
            Axis::LatencySteps => f64::from(self.latency_steps),
            Axis::ObsNoisePx => self.obs_noise_px,
            Axis::ObsNoiseDeg => self.obs_noise_deg,
            Axis::CameraShiftXPx => self.camera_shift_x_px,
            Axis::CameraShiftYPx => self.camera_shift_y_px,
            Axis::CameraScale => self.camera_scale,
            Axis::BrightnessLevels => self.brightness_levels,
            Axis::ColorGainR => self.color_gain_r,
            Axis::ColorGainG => self.color_gain_g,
            Axis::ColorGainB => self.color_gain_b,
            Axis::ImageNoiseLevels => self.image_noise_levels,
        }
    }

    /// Sets `axis` to `value` (already checked: [`Axis::check`]).
    pub fn set(&mut self, axis: Axis, value: f64) {
        match axis {
            Axis::CogOffsetFrac => self.cog_offset_frac = value,
            Axis::CogOffsetAngleRad => self.cog_offset_angle_rad = value,
            Axis::MomentFactor => self.moment_factor = value,
            Axis::PusherFriction => self.pusher_friction = value,
            Axis::BlockDampingTauS => self.block_damping_tau_s = value,
            Axis::KpFactor => self.kp_factor = value,
            Axis::KvFactor => self.kv_factor = value,
            Axis::LatencySteps => self.latency_steps = value as u32,
            Axis::ObsNoisePx => self.obs_noise_px = value,
            Axis::ObsNoiseDeg => self.obs_noise_deg = value,
            Axis::CameraShiftXPx => self.camera_shift_x_px = value,
            Axis::CameraShiftYPx => self.camera_shift_y_px = value,
            Axis::CameraScale => self.camera_scale = value,
            Axis::BrightnessLevels => self.brightness_levels = value,
            Axis::ColorGainR => self.color_gain_r = value,
            Axis::ColorGainG => self.color_gain_g = value,
            Axis::ColorGainB => self.color_gain_b = value,
            Axis::ImageNoiseLevels => self.image_noise_levels = value,
        }
    }

    /// The centre-of-gravity offset, body frame, px: `cog_offset_frac` of the block's
    /// bounding box (width along x, height along y) in direction `cog_offset_angle_rad`.
    pub fn cog_offset_px(&self, block: &BlockGeometry) -> Point {
        let [x0, y0, x1, y1] = bounds(&block.exterior);
        let (s, c) = self.cog_offset_angle_rad.sin_cos();
        [
            self.cog_offset_frac * (x1 - x0) * c,
            self.cog_offset_frac * (y1 - y0) * s,
        ]
    }

    /// The block's mass properties: the mass stays, the centre of gravity moves by
    /// [`Perturbation::cog_offset_px`], and the moment about it is the nominal moment moved
    /// there by the parallel-axis rule (`I + m·|Δ|²`) times `moment_factor`.
    pub fn mass_properties(&self, block: &BlockGeometry) -> MassProperties {
        let d = self.cog_offset_px(block);
        let c = block.center_of_gravity;
        MassProperties {
            mass: block.mass,
            moment: self.moment_factor * (block.moment + block.mass * (d[0] * d[0] + d[1] * d[1])),
            center_of_gravity: [c[0] + d[0], c[1] + d[1]],
        }
    }

    /// The pusher's drive: gym_pusht's with kp and kv scaled.
    pub fn pusher(&self) -> PusherModel {
        let [kp, kv] = PD_GAINS;
        PusherModel::new(
            [kp * self.kp_factor, kv * self.kv_factor],
            DT_S,
            SUBSTEPS as u32,
            PUSHER_RADIUS_PX,
        )
    }

    /// Chipmunk's space damping for `block_damping_tau_s`: the fraction of velocity kept
    /// after 1 s, `exp(−1/τ)` (per substep `exp(−dt/τ)`); 0 for τ = 0 (gym_pusht's).
    pub fn space_damping(&self) -> f64 {
        if self.block_damping_tau_s > 0.0 {
            (-1.0 / self.block_damping_tau_s).exp()
        } else {
            0.0
        }
    }

    /// What the world of `block` is built from under this perturbation: its mass
    /// properties, pusher friction, damping and pusher drive, in gym_pusht's arena.
    pub fn world_parts(&self, block: &BlockGeometry) -> WorldParts {
        let m = self.mass_properties(block);
        let mut parts = WorldParts::in_arena(
            block.pieces.clone(),
            m.mass,
            m.moment,
            m.center_of_gravity,
            self.pusher(),
        );
        parts.pusher_friction = self.pusher_friction;
        parts.damping = self.space_damping();
        parts
    }

    /// States the drawn physics in `spec` when its visibility is `full` (mass, moment,
    /// centre of gravity, friction, PD gains, and `block_damping_tau` when the block slides);
    /// other levels state none of it. Latency and noise are never stated.
    pub fn state_in_spec(&self, block: &BlockGeometry, spec: &mut TaskSpec) {
        if spec.visibility != Visibility::Full {
            return;
        }
        let m = self.mass_properties(block);
        spec.mass = Some(m.mass);
        spec.moment = Some(m.moment);
        spec.center_of_gravity = Some(m.center_of_gravity);
        spec.friction = Some(self.pusher_friction);
        spec.pd_gains = Some(self.pusher().gains());
        spec.block_damping_tau =
            (self.block_damping_tau_s > 0.0).then_some(self.block_damping_tau_s);
    }

    /// σ of the angle noise, rad.
    pub fn obs_noise_rad(&self) -> f64 {
        self.obs_noise_deg.to_radians()
    }

    /// The observation-noise stream of episode `seed` (its own: neither the reset's nor the
    /// draw's).
    pub fn noise_stream(seed: u64) -> NumpyRng {
        NumpyRng::from_seed(u128::from(seed) ^ NOISE_TAG)
    }

    /// The camera's sensor-noise stream of episode `seed` (its own, beside the state
    /// noise's).
    pub fn image_noise_stream(seed: u64) -> NumpyRng {
        NumpyRng::from_seed(u128::from(seed) ^ IMAGE_NOISE_TAG)
    }

    /// Whether the camera frame is gym_pusht's: every vision axis at its nominal value.
    pub fn camera_is_nominal(&self) -> bool {
        Axis::VISION
            .iter()
            .all(|&a| self.get(a) == a.info().nominal)
    }
}

/// The state `[ax, ay, bx, by, θ]` that `reset_to_state`'s legacy order (position, then the
/// angle about the centre of gravity) turns, for a block whose centre of gravity is `cog`,
/// into the origin pose it gives the nominal block (centre of gravity `nominal_cog`): so a
/// seed's start state is the nominal one in every world.
pub fn legacy_state_for(state: [f64; 5], nominal_cog: Point, cog: Point) -> [f64; 5] {
    // The legacy order leaves the origin at (bx, by) + c − R(θ)·c.
    let (s, c) = state[4].sin_cos();
    let shift = |g: Point| [g[0] - (c * g[0] - s * g[1]), g[1] - (s * g[0] + c * g[1])];
    let (n, p) = (shift(nominal_cog), shift(cog));
    [
        state[0],
        state[1],
        state[2] + n[0] - p[0],
        state[3] + n[1] - p[1],
        state[4],
    ]
}

/// The world of an episode with `block` at `state` (`reset_to_state`'s legacy order, then
/// one settling substep): gym_pusht's exactly for `None`; else built from
/// [`Perturbation::world_parts`], the state carried over by [`legacy_state_for`] when the
/// centre of gravity moved, so the block starts where the nominal world starts it.
pub fn world_at(
    block: &BlockGeometry,
    perturbation: Option<&Perturbation>,
    state: [f64; 5],
) -> World {
    let Some(p) = perturbation else {
        let mut world = World::new(block);
        world.set_state(state);
        return world;
    };
    let parts = p.world_parts(block);
    let mut world = World::from_parts(&parts);
    let state = if parts.center_of_gravity == block.center_of_gravity {
        state
    } else {
        legacy_state_for(state, block.center_of_gravity, parts.center_of_gravity)
    };
    world.set_state(state);
    world
}

/// `--perturb NAME=VALUE[,NAME=VALUE]`: axes fixed to a value, each at most once.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides(Vec<(Axis, f64)>);

impl Overrides {
    /// Parses `NAME=VALUE[,NAME=VALUE]` (an empty text: none). Errors name the axis and
    /// say what is wrong: an unknown name, a value that is no number, non-finite or out of
    /// the axis's limits, a fractional latency, an axis given twice.
    pub fn parse(text: &str) -> Result<Overrides, SimError> {
        let mut out: Vec<(Axis, f64)> = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item.split_once('=').ok_or_else(|| {
                SimError::Invalid(format!("--perturb: {item:?} is not NAME=VALUE"))
            })?;
            let axis = Axis::parse(name.trim())?;
            let v: f64 = value.trim().parse().map_err(|_| {
                SimError::Invalid(format!(
                    "{}: {:?} is not a number",
                    axis.name(),
                    value.trim()
                ))
            })?;
            let v = axis.check(v)?;
            if out.iter().any(|&(a, _)| a == axis) {
                return Err(SimError::Invalid(format!(
                    "{}: given more than once",
                    axis.name()
                )));
            }
            out.push((axis, v));
        }
        Ok(Overrides(out))
    }

    /// No axis fixed.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The fixed axes and their values, in the order given.
    pub fn values(&self) -> &[(Axis, f64)] {
        &self.0
    }

    /// `p` with the fixed axes set.
    pub fn apply(&self, mut p: Perturbation) -> Perturbation {
        for &(axis, v) in &self.0 {
            p.set(axis, v);
        }
        p
    }
}

impl fmt::Display for Overrides {
    /// The canonical `NAME=VALUE,...` form (parses back to the same overrides).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (axis, v)) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}={v}", axis.name())?;
        }
        Ok(())
    }
}

/// `--world`: the base of every episode's world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WorldKind {
    /// gym_pusht's world (every axis nominal).
    #[default]
    Nominal,
    /// Every axis drawn per episode.
    Perturbed,
}

impl WorldKind {
    /// `nominal` or `perturbed`.
    pub fn name(self) -> &'static str {
        match self {
            WorldKind::Nominal => "nominal",
            WorldKind::Perturbed => "perturbed",
        }
    }

    /// The kind named `name` (`nominal` or `perturbed`), else a clear error.
    pub fn parse(name: &str) -> Result<WorldKind, SimError> {
        [WorldKind::Nominal, WorldKind::Perturbed]
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                SimError::Invalid(format!(
                    "unknown world {name:?} (expected \"nominal\" or \"perturbed\")"
                ))
            })
    }
}

/// `--world` and `--perturb` together: how the world of each episode is chosen.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorldChoice {
    /// Drawn or nominal values...
    pub kind: WorldKind,
    /// ... with these axes fixed.
    pub overrides: Overrides,
}

impl WorldChoice {
    /// gym_pusht's world, nothing fixed.
    pub fn nominal() -> WorldChoice {
        WorldChoice::default()
    }

    /// Whether every episode runs in gym_pusht's world exactly (no perturbation at all).
    pub fn is_nominal(&self) -> bool {
        self.kind == WorldKind::Nominal && self.overrides.is_empty()
    }

    /// The world of episode `seed`: None for the exact nominal world, else the draw (or the
    /// nominal values) with the overrides applied.
    pub fn perturbation(&self, seed: u64) -> Option<Perturbation> {
        if self.is_nominal() {
            return None;
        }
        let base = match self.kind {
            WorldKind::Nominal => Perturbation::nominal(),
            WorldKind::Perturbed => Perturbation::draw(seed),
        };
        Some(self.overrides.apply(base))
    }
}
