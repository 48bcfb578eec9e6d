//! The stepper's state between two steps, for a job that resumes after a restart: what the
//! next [`Continuation::step`](super::Continuation::step) needs, with every float kept as
//! its bits (a resumed continuation must compute exactly what an uninterrupted one does).

use std::collections::{BTreeMap, VecDeque};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A value's stored form: floats as `u64` bits, everything else as it is.
pub(super) trait AsBits: Sized {
    type Stored: Serialize + for<'de> Deserialize<'de>;
    fn to_stored(&self) -> Self::Stored;
    fn from_stored(s: Self::Stored) -> Self;
}

impl AsBits for f64 {
    type Stored = u64;
    fn to_stored(&self) -> u64 {
        self.to_bits()
    }
    fn from_stored(s: u64) -> f64 {
        f64::from_bits(s)
    }
}

impl AsBits for u64 {
    type Stored = u64;
    fn to_stored(&self) -> u64 {
        *self
    }
    fn from_stored(s: u64) -> u64 {
        s
    }
}

impl<T: AsBits> AsBits for [T; 2] {
    type Stored = [T::Stored; 2];
    fn to_stored(&self) -> Self::Stored {
        [self[0].to_stored(), self[1].to_stored()]
    }
    fn from_stored([a, b]: Self::Stored) -> Self {
        [T::from_stored(a), T::from_stored(b)]
    }
}

impl<A: AsBits, B: AsBits> AsBits for (A, B) {
    type Stored = (A::Stored, B::Stored);
    fn to_stored(&self) -> Self::Stored {
        (self.0.to_stored(), self.1.to_stored())
    }
    fn from_stored((a, b): Self::Stored) -> Self {
        (A::from_stored(a), B::from_stored(b))
    }
}

impl<T: AsBits> AsBits for Vec<T> {
    type Stored = Vec<T::Stored>;
    fn to_stored(&self) -> Self::Stored {
        self.iter().map(AsBits::to_stored).collect()
    }
    fn from_stored(s: Self::Stored) -> Self {
        s.into_iter().map(T::from_stored).collect()
    }
}

impl<T: AsBits> AsBits for Option<T> {
    type Stored = Option<T::Stored>;
    fn to_stored(&self) -> Self::Stored {
        self.as_ref().map(AsBits::to_stored)
    }
    fn from_stored(s: Self::Stored) -> Self {
        s.map(T::from_stored)
    }
}

impl<T: AsBits> AsBits for BTreeMap<String, T> {
    type Stored = BTreeMap<String, T::Stored>;
    fn to_stored(&self) -> Self::Stored {
        self.iter()
            .map(|(k, v)| (k.clone(), v.to_stored()))
            .collect()
    }
    fn from_stored(s: Self::Stored) -> Self {
        s.into_iter().map(|(k, v)| (k, T::from_stored(v))).collect()
    }
}

/// `#[serde(with = "bits")]`: a field of floats stored as their bits.
pub(super) mod bits {
    use super::*;

    pub fn serialize<T: AsBits, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        v.to_stored().serialize(s)
    }

    pub fn deserialize<'de, T: AsBits, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        T::Stored::deserialize(d).map(T::from_stored)
    }
}

/// Everything [`Continuation`](super::Continuation) carries from one step to the next,
/// apart from the settings (the request gives them again), and the start the settings do
/// not hold: the initial state and period the start simulation found.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Snapshot {
    #[serde(with = "bits")]
    pub(super) initial: [f64; 2],
    pub(super) period: u32,
    /// The counters so far (integers only).
    pub stats: super::ContinuationStats,
    pub(super) started: bool,
    pub(super) track: Option<super::Track>,
    pub(super) queue: VecDeque<super::Queued>,
    pub(super) merges: Vec<super::Merge>,
    pub(super) curve_queue: VecDeque<(u32, super::Node, u32)>,
    /// The track's last point line is held back (it is the track's point line, rebuilt).
    pub(super) track_held: bool,
    pub(super) curve_started: bool,
    pub(super) curve_condition: Option<super::Test>,
    pub(super) next_branch: u32,
    pub(super) next_curve: u32,
    pub(super) points: u64,
    pub(super) bifurcations: u64,
    pub(super) finished: bool,
}
