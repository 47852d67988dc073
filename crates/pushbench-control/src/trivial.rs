//! Two trivial controllers that exist to exercise the harness, not to solve the task.
//!
//! - `hold` keeps the pusher where it first was: the block never moves (unless the reset
//!   left the two overlapping), so an episode ends at its reset coverage. A known baseline.
//! - `random` sends uniformly random targets inside the arena. It seeds itself from a hash
//!   of the episode's first observation, so it is deterministic per episode without any
//!   episode seed in the task specification.

use pushbench_planar::constants::ARENA_SIDE_PX;
use pushbench_sim::render::{ROYAL_BLUE, Rgb8Image};
use pushbench_sim::spec::TaskSpec;

use crate::controller::{Action, ControlError, Controller, ObsKind, Observation};

/// gym_pusht's pusher colour (pygame's `RoyalBlue`), how `hold` finds the pusher in a frame.
const PUSHER_RGB: [u8; 3] = ROYAL_BLUE;
/// Largest summed |channel difference| still counted as pusher colour (resizing blends edges).
const PUSHER_RGB_TOLERANCE: u32 = 60;

/// Keeps the pusher where it was at the first observation of the episode.
#[derive(Debug, Default)]
pub struct Hold {
    target: Option<Action>,
    reset: bool,
}

impl Hold {
    /// A boxed `hold` for either observation kind (in vision it finds the blue pusher disc).
    pub fn boxed(_obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
        Ok(Box::new(Hold::default()))
    }
}

impl Controller for Hold {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        self.target = None;
        self.reset = false;
        crate::controller::check_spec(spec)?;
        self.reset = true;
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        if !self.reset {
            return Err(ControlError::NotReset);
        }
        if let Some(t) = self.target {
            return Ok(t);
        }
        let t = match obs {
            Observation::State(s) => [s[0], s[1]],
            Observation::Pixels(img) => pusher_in_frame(img)?,
        };
        self.target = Some(t);
        Ok(t)
    }
}

/// The centroid of the pusher-coloured pixels of a frame, in arena px.
fn pusher_in_frame(img: &Rgb8Image) -> Result<Action, ControlError> {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for (i, px) in img.data.chunks_exact(3).enumerate() {
        let diff: u32 = px
            .iter()
            .zip(PUSHER_RGB)
            .map(|(&a, b)| u32::from(a.abs_diff(b)))
            .sum();
        if diff <= PUSHER_RGB_TOLERANCE {
            sx += (i % img.width) as f64 + 0.5;
            sy += (i / img.width) as f64 + 0.5;
            n += 1.0;
        }
    }
    if n == 0.0 || img.width == 0 || img.height == 0 {
        return Err(ControlError::Perception(
            "no pusher-coloured pixels in the frame".into(),
        ));
    }
    Ok([
        sx / n * ARENA_SIDE_PX / img.width as f64,
        sy / n * ARENA_SIDE_PX / img.height as f64,
    ])
}

/// Uniformly random targets in the arena, seeded from the episode's first observation.
#[derive(Debug, Default)]
pub struct Random {
    arena: Option<[f64; 4]>,
    rng: Option<SplitMix64>,
}

impl Random {
    /// A boxed `random` for either observation kind.
    pub fn boxed(_obs: ObsKind) -> Result<Box<dyn Controller>, ControlError> {
        Ok(Box::new(Random::default()))
    }
}

impl Controller for Random {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        self.arena = None;
        self.rng = None;
        crate::controller::check_spec(spec)?;
        self.arena = Some(spec.arena);
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        let [x0, y0, x1, y1] = self.arena.ok_or(ControlError::NotReset)?;
        let rng = self
            .rng
            .get_or_insert_with(|| SplitMix64(observation_hash(obs)));
        Ok([x0 + rng.unit() * (x1 - x0), y0 + rng.unit() * (y1 - y0)])
    }
}

/// FNV-1a (64 bit) of an observation's bytes: stable across runs and platforms.
pub fn observation_hash(obs: &Observation) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut h = OFFSET;
    let mut feed = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(PRIME);
        }
    };
    match obs {
        Observation::State(s) => s.iter().for_each(|v| feed(&v.to_bits().to_le_bytes())),
        Observation::Pixels(img) => feed(&img.data),
    }
    h
}

/// SplitMix64: a tiny, well-mixed generator (enough for a test controller).
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::spec::Visibility;

    fn spec() -> TaskSpec {
        TaskSpec::for_task(Task::PushT, Visibility::Full).expect("push-t spec")
    }

    #[test]
    fn hold_keeps_the_first_position() {
        let mut c = Hold::default();
        c.reset(&spec()).unwrap();
        let a = c
            .act(&Observation::State([10.0, 20.0, 0.0, 0.0, 0.0]))
            .unwrap();
        let b = c
            .act(&Observation::State([30.0, 40.0, 0.0, 0.0, 0.0]))
            .unwrap();
        assert_eq!(a, [10.0, 20.0]);
        assert_eq!(b, [10.0, 20.0]);
    }

    #[test]
    fn hold_needs_reset() {
        let mut c = Hold::default();
        assert_eq!(
            c.act(&Observation::State([0.0; 5])),
            Err(ControlError::NotReset)
        );
    }

    #[test]
    fn hold_finds_the_pusher_in_a_frame() {
        let (w, h) = (64, 64);
        let mut data = vec![255u8; w * h * 3];
        for y in 30..34 {
            for x in 10..14 {
                data[(y * w + x) * 3..][..3].copy_from_slice(&PUSHER_RGB);
            }
        }
        let a = pusher_in_frame(&Rgb8Image {
            width: w,
            height: h,
            data,
        })
        .unwrap();
        assert!(
            (a[0] - 12.0 * 8.0).abs() < 1e-9 && (a[1] - 32.0 * 8.0).abs() < 1e-9,
            "{a:?}"
        );
        let blank = Rgb8Image {
            width: w,
            height: h,
            data: vec![255; w * h * 3],
        };
        assert!(matches!(
            pusher_in_frame(&blank),
            Err(ControlError::Perception(_))
        ));
    }

    #[test]
    fn random_is_deterministic_per_first_observation() {
        let run = |first: [f64; 5]| {
            let mut c = Random::default();
            c.reset(&spec()).unwrap();
            (0..5)
                .map(|_| c.act(&Observation::State(first)).unwrap())
                .collect::<Vec<_>>()
        };
        let a = run([1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(a, run([1.0, 2.0, 3.0, 4.0, 5.0]));
        assert_ne!(a, run([1.0, 2.0, 3.0, 4.0, 5.5]));
        assert!(
            a.iter()
                .all(|p| (0.0..512.0).contains(&p[0]) && (0.0..512.0).contains(&p[1]))
        );
    }
}
