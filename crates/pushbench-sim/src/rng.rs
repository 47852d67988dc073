//! numpy's `SeedSequence` → `PCG64` → `Generator`, reproduced bit for bit.
//!
//! gym_pusht resets with gymnasium's `seeding.np_random(seed)`, which builds
//! `np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))`, and then draws
//! `integers(50, 450)`, `integers(50, 450)`, `integers(100, 400)`, `integers(100, 400)` and
//! `uniform(-pi, pi)`. To start from the same states as the Python environment we need the
//! very same numbers, so this module follows numpy's C/Cython code path step for step:
//!
//! - [`SeedSequence`]: O'Neill's `seed_seq` variant from `numpy/random/bit_generator.pyx`
//!   (hashmix/mix, 4-word pool) and its `generate_state`.
//! - [`Pcg64`]: PCG XSL-RR 128/64 seeded like `pcg64_set_seed`, including numpy's buffered
//!   32-bit output (`pcg64_next32`).
//! - [`NumpyRng`]: the `Generator` methods we need (`integers` with Lemire's rejection as in
//!   `random_bounded_uint64_fill`, `uniform`, `random`).
//!
//! Everything is checked against numbers recorded from numpy 2.4.6 in `fixtures/rng.json`
//! (see `tools/record_rng_fixtures.py` and `tests/rng.rs`).

use crate::SimError;

/// Pool size of numpy's default `SeedSequence` (128 bits of pooled entropy).
const POOL_SIZE: usize = 4;
const INIT_A: u32 = 0x43b0_d7e5;
const MULT_A: u32 = 0x931e_8875;
const INIT_B: u32 = 0x8b51_f9dd;
const MULT_B: u32 = 0x58f3_8ded;
const MIX_MULT_L: u32 = 0xca01_f9dd;
const MIX_MULT_R: u32 = 0x4973_f715;
/// Half the bit width of a `u32`, the xor-shift used by hashmix and mix.
const XSHIFT: u32 = 16;

/// numpy's `hashmix`: hashes `value` with a multiplier that evolves on every call.
fn hashmix(value: u32, hash_const: &mut u32) -> u32 {
    let mut v = value ^ *hash_const;
    *hash_const = hash_const.wrapping_mul(MULT_A);
    v = v.wrapping_mul(*hash_const);
    v ^ (v >> XSHIFT)
}

/// numpy's `mix`: combines two pool words.
fn mix(x: u32, y: u32) -> u32 {
    let r = MIX_MULT_L
        .wrapping_mul(x)
        .wrapping_sub(MIX_MULT_R.wrapping_mul(y));
    r ^ (r >> XSHIFT)
}

/// Splits a non-negative integer into 32-bit words, least significant first, exactly like
/// numpy's `_int_to_uint32_array` (so `0` is the single word `[0]`, not an empty list).
pub fn int_to_u32_words(mut n: u128) -> Vec<u32> {
    if n == 0 {
        return vec![0];
    }
    let mut words = Vec::with_capacity(4);
    while n > 0 {
        words.push(n as u32);
        n >>= 32;
    }
    words
}

/// numpy's `SeedSequence` without spawn keys and with the default pool size of 4.
///
/// Only the mixed entropy pool is kept: it is all `generate_state` needs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SeedSequence {
    pool: [u32; POOL_SIZE],
}

impl SeedSequence {
    /// Pools a non-negative integer seed, as `SeedSequence(seed)` does for a Python int.
    pub fn new(seed: u128) -> Self {
        Self::from_words(&int_to_u32_words(seed))
    }

    /// Pools an already assembled entropy array (`SeedSequence(np.array(words, np.uint32))`).
    ///
    /// Useful for seeds wider than 128 bits; a Python int seed corresponds to
    /// [`int_to_u32_words`] of it. An empty slice behaves like numpy's empty entropy array.
    pub fn from_words(entropy: &[u32]) -> Self {
        let mut pool = [0u32; POOL_SIZE];
        let mut hash_const = INIT_A;
        // Fill the pool with the first words (hashing zeros once the entropy runs out).
        for (i, slot) in pool.iter_mut().enumerate() {
            let word = entropy.get(i).copied().unwrap_or(0);
            *slot = hashmix(word, &mut hash_const);
        }
        // Let every pool word influence every other one.
        for src in 0..POOL_SIZE {
            for dst in 0..POOL_SIZE {
                if src != dst {
                    let h = hashmix(pool[src], &mut hash_const);
                    pool[dst] = mix(pool[dst], h);
                }
            }
        }
        // Fold in any entropy beyond the pool size.
        for &word in entropy.iter().skip(POOL_SIZE) {
            for slot in pool.iter_mut() {
                let h = hashmix(word, &mut hash_const);
                *slot = mix(*slot, h);
            }
        }
        Self { pool }
    }

    /// The mixed entropy pool (numpy's `SeedSequence.pool`), exposed for cross-checks.
    pub fn pool(&self) -> [u32; POOL_SIZE] {
        self.pool
    }

    /// `generate_state(n_words, np.uint32)`: the seeding words a bit generator asks for.
    pub fn generate_state_u32(&self, n_words: usize) -> Vec<u32> {
        let mut hash_const = INIT_B;
        self.pool
            .iter()
            .cycle()
            .take(n_words)
            .map(|&word| {
                let mut v = word ^ hash_const;
                hash_const = hash_const.wrapping_mul(MULT_B);
                v = v.wrapping_mul(hash_const);
                v ^ (v >> XSHIFT)
            })
            .collect()
    }

    /// `generate_state(n_words, np.uint64)`: twice as many 32-bit words, paired little-endian
    /// (low word first), which is how PCG64 gets its four seeding words.
    pub fn generate_state_u64(&self, n_words: usize) -> Vec<u64> {
        self.generate_state_u32(2 * n_words)
            .chunks_exact(2)
            .map(|pair| u64::from(pair[0]) | (u64::from(pair[1]) << 32))
            .collect()
    }
}

/// The 128-bit LCG multiplier of PCG64 (`PCG_DEFAULT_MULTIPLIER_128`).
const PCG_MULTIPLIER: u128 = (2_549_297_995_355_413_924u128 << 64) | 4_865_540_595_714_422_341u128;

/// The complete state of a [`Pcg64`], field for field as numpy's `bit_generator.state` shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Pcg64State {
    /// The 128-bit LCG state (`state['state']['state']`).
    pub state: u128,
    /// The odd 128-bit increment (`state['state']['inc']`).
    pub inc: u128,
    /// Whether `uinteger` holds an unused upper half for the next 32-bit draw.
    pub has_uint32: bool,
    /// The buffered upper half; numpy leaves a stale value here after consuming it.
    pub uinteger: u32,
}

/// numpy's `PCG64` bit generator: PCG XSL-RR 128/64 plus numpy's 32-bit buffering.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pcg64 {
    state: u128,
    inc: u128,
    has_uint32: bool,
    uinteger: u32,
}

impl Pcg64 {
    /// `PCG64(seed_seq)`: seeds from `seed_seq.generate_state(4, np.uint64)`.
    pub fn from_seed_sequence(seed_seq: &SeedSequence) -> Self {
        let w = seed_seq.generate_state_u64(4);
        Self::from_seed_words([w[0], w[1], w[2], w[3]])
    }

    /// numpy's `pcg64_set_seed`: words 0–1 are the initial state (high, low), words 2–3 the
    /// stream selector (high, low); the 32-bit buffer starts empty.
    pub fn from_seed_words(words: [u64; 4]) -> Self {
        let init_state = (u128::from(words[0]) << 64) | u128::from(words[1]);
        let init_seq = (u128::from(words[2]) << 64) | u128::from(words[3]);
        let mut rng = Self {
            state: 0,
            inc: (init_seq << 1) | 1,
            has_uint32: false,
            uinteger: 0,
        };
        rng.step();
        rng.state = rng.state.wrapping_add(init_state);
        rng.step();
        rng
    }

    /// Restores a state captured with [`Pcg64::state`] (or copied from numpy's state dict).
    ///
    /// The increment is taken as given; numpy's own state setter does the same.
    pub fn from_state(s: Pcg64State) -> Self {
        Self {
            state: s.state,
            inc: s.inc,
            has_uint32: s.has_uint32,
            uinteger: s.uinteger,
        }
    }

    /// The full state, so streams can be saved, restored and compared with numpy's.
    pub fn state(&self) -> Pcg64State {
        Pcg64State {
            state: self.state,
            inc: self.inc,
            has_uint32: self.has_uint32,
            uinteger: self.uinteger,
        }
    }

    /// One LCG step.
    fn step(&mut self) {
        self.state = self
            .state
            .wrapping_mul(PCG_MULTIPLIER)
            .wrapping_add(self.inc);
    }

    /// Next 64-bit output (`random_raw`): step, then xor-fold and rotate the new state.
    ///
    /// Like numpy, this ignores (and keeps) any buffered 32-bit half.
    pub fn next_u64(&mut self) -> u64 {
        self.step();
        let hi = (self.state >> 64) as u64;
        let lo = self.state as u64;
        (hi ^ lo).rotate_right((hi >> 58) as u32)
    }

    /// Next 32-bit output as numpy's `pcg64_next32`: the low half of a fresh 64-bit draw,
    /// whose high half is buffered and returned by the following call.
    pub fn next_u32(&mut self) -> u32 {
        if self.has_uint32 {
            self.has_uint32 = false;
            return self.uinteger;
        }
        let next = self.next_u64();
        self.has_uint32 = true;
        self.uinteger = (next >> 32) as u32;
        next as u32
    }

    /// Next double in `[0, 1)` from the top 53 bits of a 64-bit draw (`uint64_to_double`).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }
}

/// numpy's `Generator` over [`Pcg64`], limited to the methods the environments use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NumpyRng {
    bit_generator: Pcg64,
}

impl NumpyRng {
    /// `np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))`, i.e. gymnasium's
    /// `seeding.np_random(seed)` for a non-negative integer seed.
    pub fn from_seed(seed: u128) -> Self {
        Self::from_bit_generator(Pcg64::from_seed_sequence(&SeedSequence::new(seed)))
    }

    /// Wraps an existing bit generator (e.g. one restored from a saved state).
    pub fn from_bit_generator(bit_generator: Pcg64) -> Self {
        Self { bit_generator }
    }

    /// The underlying bit generator (numpy's `Generator.bit_generator`).
    pub fn bit_generator(&self) -> &Pcg64 {
        &self.bit_generator
    }

    /// Mutable access to the bit generator, for raw draws that share the stream.
    pub fn bit_generator_mut(&mut self) -> &mut Pcg64 {
        &mut self.bit_generator
    }

    /// `integers(low, high)` with numpy's default `int64` dtype: uniform on `[low, high)`.
    ///
    /// Returns [`SimError::Invalid`] (and draws nothing) when `high <= low`, where numpy
    /// raises `ValueError: low >= high`.
    pub fn integers(&mut self, low: i64, high: i64) -> Result<i64, SimError> {
        if high <= low {
            return Err(SimError::Invalid(format!(
                "integers: low >= high ({low} >= {high})"
            )));
        }
        // Closed range [low, high - 1]; the width minus one always fits in u64.
        let rng = (i128::from(high) - 1 - i128::from(low)) as u64;
        Ok(self.bounded_u64(low as u64, rng) as i64)
    }

    /// `integers(low, high, endpoint=True)`: uniform on `[low, high]`.
    ///
    /// This is the only way to reach numpy's full-64-bit-range path (`rng == u64::MAX`),
    /// since `high = 2**63` is not an `i64`. Returns [`SimError::Invalid`] when `low > high`.
    pub fn integers_inclusive(&mut self, low: i64, high: i64) -> Result<i64, SimError> {
        if low > high {
            return Err(SimError::Invalid(format!(
                "integers: low > high ({low} > {high})"
            )));
        }
        let rng = (i128::from(high) - i128::from(low)) as u64;
        Ok(self.bounded_u64(low as u64, rng) as i64)
    }

    /// numpy's `random_bounded_uint64_fill` for one value (Lemire, never masked): `off` plus a
    /// uniform draw from `[0, rng]`, with numpy's choice of 32- or 64-bit draws.
    pub fn bounded_u64(&mut self, off: u64, rng: u64) -> u64 {
        let bg = &mut self.bit_generator;
        let draw = if rng == 0 {
            // A single possible value: numpy draws nothing at all.
            0
        } else if rng == u64::from(u32::MAX) {
            // Lemire-32 cannot take rng + 1 = 2**32; numpy uses a raw 32-bit draw.
            u64::from(bg.next_u32())
        } else if rng < u64::from(u32::MAX) {
            u64::from(lemire_u32(bg, rng as u32))
        } else if rng == u64::MAX {
            bg.next_u64()
        } else {
            lemire_u64(bg, rng)
        };
        off.wrapping_add(draw)
    }

    /// `uniform(low, high)`: `low + (high - low) * random()`, evaluated exactly as numpy does.
    ///
    /// Never fails and always draws once; numpy would raise for a negative or non-finite
    /// `high - low` (see [`NumpyRng::try_uniform`]), here the formula's value is returned.
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        let range = high - low;
        low + range * self.bit_generator.next_f64()
    }

    /// `uniform(low, high)` with numpy's argument checks: an error, without drawing, when
    /// `high - low` is not finite (numpy's `OverflowError`) or has its sign bit set (numpy's
    /// `ValueError: high - low < 0`, which includes `uniform(0.0, -0.0)`).
    pub fn try_uniform(&mut self, low: f64, high: f64) -> Result<f64, SimError> {
        let range = high - low;
        if !range.is_finite() {
            return Err(SimError::Invalid(format!(
                "uniform: high - low range exceeds valid bounds ({low}, {high})"
            )));
        }
        if range.is_sign_negative() {
            return Err(SimError::Invalid(format!(
                "uniform: high - low < 0 ({low}, {high})"
            )));
        }
        Ok(self.uniform(low, high))
    }

    /// `random()`: a double in `[0, 1)` with 53 random bits.
    pub fn random(&mut self) -> f64 {
        self.bit_generator.next_f64()
    }
}

/// The generator as a `rand_core` source (for distributions numpy's subset here lacks, e.g.
/// `rand_distr::Normal` for observation noise): 32- and 64-bit draws straight from the
/// PCG64 stream.
impl rand_core::RngCore for NumpyRng {
    fn next_u32(&mut self) -> u32 {
        self.bit_generator.next_u32()
    }

    fn next_u64(&mut self) -> u64 {
        self.bit_generator.next_u64()
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        rand_core::impls::fill_bytes_via_next(self, dst)
    }
}

/// numpy's `buffered_bounded_lemire_uint32`: uniform on `[0, rng]` from 32-bit draws.
/// `rng` must be below `u32::MAX`.
fn lemire_u32(bg: &mut Pcg64, rng: u32) -> u32 {
    let rng_excl = rng + 1;
    let mut m = u64::from(bg.next_u32()) * u64::from(rng_excl);
    let mut leftover = m as u32;
    if leftover < rng_excl {
        // 2**32 mod rng_excl: the number of low products that would bias the result.
        let threshold = (u32::MAX - rng) % rng_excl;
        while leftover < threshold {
            m = u64::from(bg.next_u32()) * u64::from(rng_excl);
            leftover = m as u32;
        }
    }
    (m >> 32) as u32
}

/// numpy's `bounded_lemire_uint64`: uniform on `[0, rng]` from 64-bit draws.
/// `rng` must be below `u64::MAX`.
fn lemire_u64(bg: &mut Pcg64, rng: u64) -> u64 {
    let rng_excl = rng + 1;
    let mut m = u128::from(bg.next_u64()) * u128::from(rng_excl);
    let mut leftover = m as u64;
    if leftover < rng_excl {
        let threshold = (u64::MAX - rng) % rng_excl;
        while leftover < threshold {
            m = u128::from(bg.next_u64()) * u128::from(rng_excl);
            leftover = m as u64;
        }
    }
    (m >> 64) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_of_python_ints() {
        assert_eq!(int_to_u32_words(0), vec![0]);
        assert_eq!(int_to_u32_words(1), vec![1]);
        assert_eq!(int_to_u32_words((1u128 << 32) + 5), vec![5, 1]);
        assert_eq!(int_to_u32_words(u128::MAX), vec![u32::MAX; 4]);
    }

    #[test]
    fn seed_zero_matches_numpy() {
        // np.random.SeedSequence(0).generate_state(4, np.uint64)
        let w = SeedSequence::new(0).generate_state_u64(4);
        assert_eq!(
            w,
            vec![
                15_793_235_383_387_715_774,
                12_390_638_538_380_655_177,
                2_361_836_109_651_742_017,
                3_188_717_715_514_472_916
            ]
        );
        // np.random.PCG64(0).state
        let s = Pcg64::from_seed_sequence(&SeedSequence::new(0)).state();
        assert_eq!(s.state, 35_399_562_948_360_463_058_890_781_895_381_311_971);
        assert_eq!(s.inc, 87_136_372_517_582_989_555_478_159_403_783_844_777);
        assert!(!s.has_uint32);
    }
}
