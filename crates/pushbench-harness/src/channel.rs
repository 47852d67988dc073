//! The channel between a controller and the world: where a perturbed world's action latency,
//! state-observation noise and camera (shift, zoom, brightness, colour, sensor noise) live
//! ([`pushbench_sim::perturb`]).
//!
//! The world stays honest (its state, coverage, pushes and hooks are the truth); only what
//! the controller sees and what reaches the world pass through here. In gym_pusht's world
//! the channel is ideal: observations and actions pass unchanged.

use std::collections::VecDeque;

use pushbench_control::Action;
use pushbench_planar::geometry::Point;
use pushbench_sim::env::python_mod;
use pushbench_sim::perturb::Perturbation;
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::rng::NumpyRng;
use rand_distr::{Distribution, Normal};

/// One episode's channel: a delay line for actions and a noise source for state observations.
#[derive(Debug, Clone)]
pub struct Channel {
    /// Actions on their way to the world, oldest first: `latency_steps` of them between steps.
    in_flight: VecDeque<Action>,
    /// Gaussian noise on state observations (None: exact observations).
    noise: Option<Noise>,
    /// What the camera does to a vision controller's frames (None: gym_pusht's camera).
    camera: Option<Camera>,
}

/// A perturbed camera: the frame's geometry (shift, zoom about its centre), its colour
/// (brightness, per-channel gains) and its sensor noise, from the episode's own stream.
#[derive(Debug, Clone)]
struct Camera {
    shift_px: [f64; 2],
    scale: f64,
    brightness_levels: f64,
    gains: [f64; 3],
    noise: Option<(NumpyRng, Normal<f64>)>,
}

/// The noise of state observations: σ on positions (px) and on the angle (rad), from the
/// episode's own stream.
#[derive(Debug, Clone)]
struct Noise {
    rng: NumpyRng,
    position_px: Normal<f64>,
    angle_rad: Normal<f64>,
}

impl Channel {
    /// The ideal channel: every observation exact, every action applied at once.
    pub fn ideal() -> Channel {
        Channel {
            in_flight: VecDeque::new(),
            noise: None,
            camera: None,
        }
    }

    /// The channel of a perturbed episode `seed`: `p.latency_steps` actions in flight, the
    /// first of them holding the pusher at `hold` (px, its position at the reset: the world
    /// gets no new target before the controller's first action arrives), and noise of σ
    /// `p.obs_noise_px` / `p.obs_noise_deg` drawn from the episode's noise stream.
    pub fn of(p: &Perturbation, seed: u64, hold: Point) -> Channel {
        let in_flight = std::iter::repeat_n(hold, p.latency_steps as usize).collect();
        let noisy = p.obs_noise_px > 0.0 || p.obs_noise_deg > 0.0;
        // Validated σ (finite, ≥ 0): `Normal::new` cannot fail.
        let noise = match (
            noisy,
            Normal::new(0.0, p.obs_noise_px),
            Normal::new(0.0, p.obs_noise_rad()),
        ) {
            (true, Ok(position_px), Ok(angle_rad)) => Some(Noise {
                rng: Perturbation::noise_stream(seed),
                position_px,
                angle_rad,
            }),
            _ => None,
        };
        let camera = (!p.camera_is_nominal()).then(|| Camera {
            shift_px: [p.camera_shift_x_px, p.camera_shift_y_px],
            scale: p.camera_scale,
            brightness_levels: p.brightness_levels,
            gains: [p.color_gain_r, p.color_gain_g, p.color_gain_b],
            noise: Normal::new(0.0, p.image_noise_levels)
                .ok()
                .filter(|_| p.image_noise_levels > 0.0)
                .map(|n| (Perturbation::image_noise_stream(seed), n)),
        });
        Channel {
            in_flight,
            noise,
            camera,
        }
    }

    /// The channel of episode `seed` in the world `perturbation` picks: [`Channel::ideal`]
    /// for gym_pusht's (None), else [`Channel::of`]. Every driver of an episode (the
    /// harness's runner, `rollout`, the Python environments) builds its channel here.
    pub fn for_episode(perturbation: Option<&Perturbation>, seed: u64, hold: Point) -> Channel {
        perturbation.map_or_else(Channel::ideal, |p| Channel::of(p, seed, hold))
    }

    /// Actions delayed on the way (the latency), control steps.
    pub fn latency_steps(&self) -> usize {
        self.in_flight.len()
    }

    /// What the controller sees of the state observation `obs` `[ax, ay, bx, by, θ]`: each
    /// position plus N(0, σ_px²), the angle plus N(0, σ_rad²) wrapped to [0, 2π); drawn in
    /// that order, one draw per value.
    pub fn state(&mut self, obs: [f64; 5]) -> [f64; 5] {
        let Some(n) = self.noise.as_mut() else {
            return obs;
        };
        let mut out = obs;
        for v in &mut out[..4] {
            *v += n.position_px.sample(&mut n.rng);
        }
        out[4] = python_mod(
            obs[4] + n.angle_rad.sample(&mut n.rng),
            std::f64::consts::TAU,
        );
        out
    }

    /// What a vision controller sees of the camera frame `frame` (the world's truth, which
    /// recordings keep): gym_pusht's camera returns it unchanged; a perturbed one resamples
    /// it (bilinear, the `image` crate's, edges repeated) so a feature at `p` appears at
    /// `c + scale·(p − c) + shift` (`c` the frame's centre), then maps each channel `v` to
    /// `gain·v + brightness` plus N(0, σ²) sensor noise (one draw per channel and pixel,
    /// row by row), rounded and clamped to 0..=255.
    pub fn image(&mut self, frame: Rgb8Image) -> Rgb8Image {
        match self.camera.as_mut() {
            None => frame,
            Some(c) => c.apply(&frame),
        }
    }

    /// The controller issues `action`; returns the action that reaches the world now (the
    /// one issued `latency_steps` steps ago).
    pub fn send(&mut self, action: Action) -> Action {
        self.in_flight.push_back(action);
        self.in_flight.pop_front().unwrap_or(action)
    }
}

impl Camera {
    fn apply(&mut self, frame: &Rgb8Image) -> Rgb8Image {
        let (w, h) = (frame.width, frame.height);
        let Some(src) = image::ImageBuffer::<image::Rgb<u8>, &[u8]>::from_raw(
            w as u32,
            h as u32,
            &frame.data[..],
        ) else {
            return frame.clone();
        };
        let moved = self.shift_px != [0.0; 2] || self.scale != 1.0;
        let centre = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
        let mut data = Vec::with_capacity(frame.data.len());
        for y in 0..h {
            for x in 0..w {
                let rgb = if moved {
                    // The scene point this output pixel shows (the inverse of the camera's map).
                    let at = |k: usize, v: usize, n: usize| {
                        let p = centre[k] + (v as f64 - self.shift_px[k] - centre[k]) / self.scale;
                        p.clamp(0.0, (n - 1) as f64) as f32
                    };
                    image::imageops::interpolate_bilinear(&src, at(0, x, w), at(1, y, h))
                        .map_or([0; 3], |p| p.0)
                } else {
                    src.get_pixel(x as u32, y as u32).0
                };
                for (k, &v) in rgb.iter().enumerate() {
                    let mut out = f64::from(v) * self.gains[k] + self.brightness_levels;
                    if let Some((rng, normal)) = self.noise.as_mut() {
                        out += normal.sample(rng);
                    }
                    data.push(out.round().clamp(0.0, 255.0) as u8);
                }
            }
        }
        Rgb8Image {
            width: w,
            height: h,
            data,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn perturbation(latency: u32, px: f64, deg: f64) -> Perturbation {
        Perturbation {
            latency_steps: latency,
            obs_noise_px: px,
            obs_noise_deg: deg,
            ..Perturbation::nominal()
        }
    }

    #[test]
    fn the_ideal_channel_changes_nothing() {
        let mut c = Channel::ideal();
        let obs = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(c.state(obs), obs);
        assert_eq!(c.send([7.0, 8.0]), [7.0, 8.0]);
        let mut c = Channel::of(&Perturbation::nominal(), 3, [0.0, 0.0]);
        assert_eq!(c.state(obs), obs);
        assert_eq!(c.send([7.0, 8.0]), [7.0, 8.0]);
    }

    /// A frame with a 1 px white dot at `(x, y)` on a mid-grey ground, `n` px square.
    fn dot(n: usize, x: usize, y: usize) -> Rgb8Image {
        let mut img = Rgb8Image {
            width: n,
            height: n,
            data: vec![100; n * n * 3],
        };
        let i = (y * n + x) * 3;
        img.data[i..i + 3].copy_from_slice(&[255, 255, 255]);
        img
    }

    fn camera(axes: &str) -> Channel {
        let p = pushbench_sim::perturb::Overrides::parse(axes)
            .unwrap()
            .apply(Perturbation::nominal());
        Channel::of(&p, 7, [0.0, 0.0])
    }

    #[test]
    fn a_nominal_camera_gives_the_frame_bit_for_bit() {
        let frame = dot(16, 5, 9);
        assert_eq!(Channel::ideal().image(frame.clone()), frame);
        assert_eq!(camera("").image(frame.clone()), frame);
        let zeroed = "camera_shift_x_px=0,camera_shift_y_px=0,camera_scale=1,brightness_levels=0,\
                      color_gain_r=1,color_gain_g=1,color_gain_b=1,image_noise_levels=0";
        let p = pushbench_sim::perturb::Overrides::parse(zeroed)
            .unwrap()
            .apply(Perturbation::draw(3));
        assert_eq!(Channel::of(&p, 3, [0.0, 0.0]).image(frame.clone()), frame);
    }

    #[test]
    fn a_camera_shift_moves_a_feature_by_whole_pixels_and_scale_about_the_centre() {
        let frame = dot(16, 5, 9);
        let at = |img: &Rgb8Image| {
            let i = img
                .data
                .chunks(3)
                .position(|p| p == [255, 255, 255])
                .unwrap();
            (i % 16, i / 16)
        };
        assert_eq!(
            at(&camera("camera_shift_x_px=1").image(frame.clone())),
            (6, 9)
        );
        assert_eq!(
            at(&camera("camera_shift_y_px=-2").image(frame.clone())),
            (5, 7)
        );
        let both = camera("camera_shift_x_px=1,camera_shift_y_px=1").image(frame.clone());
        assert_eq!(at(&both), (6, 10));
        // The ground stays the ground (edges repeated, nothing dark comes in).
        assert!(both.data.iter().all(|&v| v == 100 || v == 255));
        // Half a pixel splits the dot between two columns, bilinearly.
        let half = camera("camera_shift_x_px=0.5").image(frame.clone());
        let px = |x: usize| half.data[(9 * 16 + x) * 3];
        assert_eq!((px(5), px(6)), (178, 178), "(100 + 255) / 2, rounded");
        // Zoom about the centre (7.5, 7.5): the centre pixel's neighbourhood stays, a point
        // 4.5 px out moves 4.5·0.1 px further out.
        let z = camera("camera_scale=1.1").image(dot(16, 3, 7));
        let row: Vec<u8> = (0..16).map(|x| z.data[(7 * 16 + x) * 3]).collect();
        assert!(row[3] > 100 && row[2] > 100 && row[3] >= row[2], "{row:?}");
    }

    #[test]
    fn colour_and_sensor_noise_change_the_levels_reproducibly() {
        let frame = dot(8, 1, 1);
        let lit = camera("brightness_levels=10,color_gain_r=0.5").image(frame.clone());
        assert_eq!(&lit.data[..3], &[60, 110, 110], "100·0.5 + 10, 100 + 10");
        assert_eq!(&lit.data[(8 + 1) * 3..(8 + 1) * 3 + 3], &[138, 255, 255]);
        let mut a = camera("image_noise_levels=3");
        let mut b = camera("image_noise_levels=3");
        let (x, y) = (a.image(frame.clone()), b.image(frame.clone()));
        assert_eq!(x, y, "the episode's own stream");
        assert_ne!(x, a.image(frame.clone()), "a fresh draw per frame");
        let diffs: Vec<f64> = x
            .data
            .iter()
            .zip(&frame.data)
            .filter(|&(_, &f)| f == 100)
            .map(|(&v, &f)| f64::from(v) - f64::from(f))
            .collect();
        let sd = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
        assert!((2.4..3.6).contains(&sd), "σ ≈ 3 levels, got {sd}");
    }

    #[test]
    fn latency_delays_every_action_by_exactly_k_steps() {
        for k in 0..=4u32 {
            let hold = [11.0, 12.0];
            let mut c = Channel::of(&perturbation(k, 0.0, 0.0), 0, hold);
            assert_eq!(c.latency_steps(), k as usize);
            let sent: Vec<Action> = (0..10).map(|i| [f64::from(i), 0.0]).collect();
            let got: Vec<Action> = sent.iter().map(|&a| c.send(a)).collect();
            for (t, g) in got.iter().enumerate() {
                let want = if t < k as usize {
                    hold
                } else {
                    sent[t - k as usize]
                };
                assert_eq!(*g, want, "k = {k}, step {t}");
            }
        }
    }

    #[test]
    fn noise_has_the_stated_sigma_and_is_reproducible() {
        let p = perturbation(0, 1.0, 0.5);
        let obs = [100.0, 200.0, 300.0, 400.0, 3.0];
        let n = 20_000;
        let mut c = Channel::of(&p, 42, [0.0, 0.0]);
        let draws: Vec<[f64; 5]> = (0..n).map(|_| c.state(obs)).collect();
        let mut again = Channel::of(&p, 42, [0.0, 0.0]);
        assert_eq!(again.state(obs), draws[0], "same seed, same noise");
        let mut other = Channel::of(&p, 43, [0.0, 0.0]);
        assert_ne!(other.state(obs), draws[0], "another seed, other noise");
        let sigma = |k: usize, scale: f64| {
            let e: Vec<f64> = draws.iter().map(|d| (d[k] - obs[k]) * scale).collect();
            let mean = e.iter().sum::<f64>() / n as f64;
            let var = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            (mean, var.sqrt())
        };
        // The standard error of σ over 20 000 draws is σ/√(2n) ≈ 0.5%: 3% is > 5 SE.
        for k in 0..4 {
            let (mean, s) = sigma(k, 1.0);
            assert!(
                mean.abs() < 0.03 && (s - 1.0).abs() < 0.03,
                "{k}: {mean} {s}"
            );
        }
        let (mean, s) = sigma(4, 1.0_f64.to_degrees());
        assert!(
            mean.abs() < 0.015 && (s - 0.5).abs() < 0.015,
            "angle: {mean} {s}"
        );
        // Wrapped to [0, 2π) near 0.
        let mut c = Channel::of(&p, 1, [0.0, 0.0]);
        for _ in 0..1000 {
            let a = c.state([0.0, 0.0, 0.0, 0.0, 0.0])[4];
            assert!((0.0..std::f64::consts::TAU).contains(&a), "{a}");
        }
    }
}
