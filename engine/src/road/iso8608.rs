//! ISO 8608 random roads, synthesised as a sum of sinusoids.
//!
//! Convention: the one-sided displacement PSD Gd(n) in m^3 (m^2 per cycle/m) over the spatial
//! frequency n >= 0 in cycles/m, whose integral over n is the variance of the height:
//! Gd(n) = Gd(n0) (n/n0)^-w with n0 = 0.1 cycles/m and waviness w = 2. The class sets Gd(n0), the
//! geometric mean of its ISO 8608 band: A 16e-6 m^3, and each further class four times more (B
//! 64e-6, ..., H 262144e-6).
//!
//! The band [n_min, n_max] (ISO 8608's 0.011 to 2.83 cycles/m by default) is cut into bins of
//! equal width on a log scale, since Gd falls as n^-2; each bin i of width dn_i gets one cosine at
//! a frequency drawn uniformly in the bin, amplitude sqrt(2 Gd(n_i) dn_i) (a cosine of amplitude
//! A has variance A^2/2) and a uniform random phase. The random frequencies keep the profile from
//! repeating; the seed makes it reproducible. The road is driven at a constant speed v,
//! x = v t, and shifted so it starts at height 0.

use std::f64::consts::PI;

use serde::Deserialize;

use super::RoadError;

/// The reference spatial frequency of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// ISO 8608 road classes, A (very good) to H (very poor); in a file, the letter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "String")]
pub enum RoadClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl RoadClass {
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Gd(n0) in m^3, the geometric mean of the class.
    pub fn gd0(self) -> f64 {
        let index = Self::ALL.iter().position(|&c| c == self).unwrap_or(0);
        16e-6 * 4f64.powi(index as i32)
    }

    /// From a letter, `A` to `H` (either case).
    pub fn from_letter(letter: &str) -> Option<Self> {
        let index = ["A", "B", "C", "D", "E", "F", "G", "H"]
            .iter()
            .position(|l| l.eq_ignore_ascii_case(letter))?;
        Some(Self::ALL[index])
    }
}

impl TryFrom<String> for RoadClass {
    type Error = String;

    fn try_from(letter: String) -> Result<Self, String> {
        Self::from_letter(&letter)
            .ok_or_else(|| format!("road class `{letter}` is not one of A to H"))
    }
}

/// How to synthesise a random road. In a file (`kind = "iso8608"`): `class` (A to H), `speed`
/// (m/s), `seed`, and optionally `waviness`, `n_min`, `n_max` (cycles/m) and `count`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(from = "Iso8608Keys")]
pub struct RandomRoadSpec {
    /// Gd(n0) in m^3.
    pub gd0: f64,
    /// Waviness w (2 in ISO 8608).
    pub waviness: f64,
    /// Driving speed in m/s.
    pub speed: f64,
    pub seed: u64,
    /// Spatial band in cycles/m.
    pub band: (f64, f64),
    /// Number of sinusoids.
    pub count: usize,
}

impl RandomRoadSpec {
    /// ISO 8608 defaults for a class: w = 2, band 0.011 to 2.83 cycles/m, 400 sinusoids.
    pub fn class(class: RoadClass, speed: f64, seed: u64) -> Self {
        Self {
            gd0: class.gd0(),
            waviness: 2.0,
            speed,
            seed,
            band: (0.011, 2.83),
            count: 400,
        }
    }
}

/// The keys of a random road in a file: a class instead of Gd(n0), the band as two keys.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Iso8608Keys {
    class: RoadClass,
    speed: f64,
    seed: u64,
    waviness: Option<f64>,
    n_min: Option<f64>,
    n_max: Option<f64>,
    count: Option<usize>,
}

impl From<Iso8608Keys> for RandomRoadSpec {
    fn from(keys: Iso8608Keys) -> Self {
        let mut spec = RandomRoadSpec::class(keys.class, keys.speed, keys.seed);
        spec.waviness = keys.waviness.unwrap_or(spec.waviness);
        spec.band = (
            keys.n_min.unwrap_or(spec.band.0),
            keys.n_max.unwrap_or(spec.band.1),
        );
        spec.count = keys.count.unwrap_or(spec.count);
        spec
    }
}

/// One cosine of the sum.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    amplitude: f64,
    /// Spatial frequency in cycles/m.
    frequency: f64,
    phase: f64,
}

/// A synthesised ISO 8608 road; read from a file as its [`RandomRoadSpec`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RandomRoadSpec")]
pub struct RandomRoad {
    spec: RandomRoadSpec,
    components: Vec<Component>,
    offset: f64,
}

impl RandomRoad {
    pub fn new(spec: RandomRoadSpec) -> Result<Self, RoadError> {
        validate(&spec)?;
        let (low, high) = spec.band;
        let ratio = (high / low).ln() / spec.count as f64;
        let mut random = SplitMix64(spec.seed);
        let components = (0..spec.count)
            .map(|i| {
                let start = low * (ratio * i as f64).exp();
                let end = low * (ratio * (i + 1) as f64).exp();
                let frequency = start + random.uniform() * (end - start);
                let phase = 2.0 * PI * random.uniform();
                let gd = spec.gd0 * (frequency / N0).powf(-spec.waviness);
                Component {
                    amplitude: (2.0 * gd * (end - start)).sqrt(),
                    frequency,
                    phase,
                }
            })
            .collect();
        let mut road = Self {
            spec,
            components,
            offset: 0.0,
        };
        road.offset = road.raw(0.0);
        Ok(road)
    }

    pub fn spec(&self) -> &RandomRoadSpec {
        &self.spec
    }

    /// The target one-sided PSD Gd(n) in m^3.
    pub fn psd(&self, n: f64) -> f64 {
        self.spec.gd0 * (n / N0).powf(-self.spec.waviness)
    }

    fn raw(&self, x: f64) -> f64 {
        self.components.iter().fold(0.0, |sum, c| {
            sum + c.amplitude * (2.0 * PI * c.frequency * x + c.phase).cos()
        })
    }

    /// Height in m at distance `x` m.
    pub fn height_at(&self, x: f64) -> f64 {
        self.raw(x) - self.offset
    }

    /// Slope dz/dx at distance `x` m.
    pub fn slope_at(&self, x: f64) -> f64 {
        self.components
            .iter()
            .map(|c| {
                let k = 2.0 * PI * c.frequency;
                -c.amplitude * k * (k * x + c.phase).sin()
            })
            .sum()
    }

    pub fn height(&self, time: f64) -> f64 {
        self.height_at(self.spec.speed * time)
    }

    pub fn rate(&self, time: f64) -> f64 {
        self.spec.speed * self.slope_at(self.spec.speed * time)
    }
}

fn validate(spec: &RandomRoadSpec) -> Result<(), RoadError> {
    let problem = if !(spec.gd0.is_finite() && spec.gd0 > 0.0) {
        Some(format!("Gd(n0) must be positive, not {} m^3", spec.gd0))
    } else if !spec.waviness.is_finite() {
        Some(format!(
            "the waviness must be finite, not {}",
            spec.waviness
        ))
    } else if !(spec.speed.is_finite() && spec.speed > 0.0) {
        Some(format!(
            "the speed must be positive, not {} m/s",
            spec.speed
        ))
    } else if !(spec.band.0 > 0.0 && spec.band.1 > spec.band.0 && spec.band.1.is_finite()) {
        Some(format!(
            "the band must satisfy 0 < n_min < n_max, not {} to {} cycles/m",
            spec.band.0, spec.band.1
        ))
    } else if spec.count == 0 {
        Some("a random road needs at least one sinusoid".to_owned())
    } else {
        None
    };
    problem.map_or(Ok(()), |p| Err(RoadError::Parameter(p)))
}

impl TryFrom<RandomRoadSpec> for RandomRoad {
    type Error = RoadError;

    fn try_from(spec: RandomRoadSpec) -> Result<Self, RoadError> {
        Self::new(spec)
    }
}

/// SplitMix64 (Steele, Lea, Flood 2014): tiny, and the same sequence on every platform and
/// version, which a seeded road needs more than statistical refinement.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}
