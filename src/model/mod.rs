//! The gear pair: parameters, stiffness models, backlash, excitation and validation.
//!
//! Pure: no I/O, no HTTP. The dimensionless equation of motion is
//! `x'' + 2ζ x' + k(τ) f(x) = fm + fah Ω² sin(Ωτ + φ) + Σ_j e_j (jΩ)² sin(jΩτ + φ_j)`.

pub mod gear_geometry;
pub mod iso6336;
pub mod physical;
mod stiffness;
pub mod validate;

pub use physical::{DimensionlessModel, PhysicalConversion, PhysicalGearPair};
pub use stiffness::{
    MeshStiffness, StiffnessFit, StiffnessHarmonic, MAX_HARMONICS, MAX_HARMONIC_ORDER,
};
pub use validate::{FieldProblem, Problems};

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use utoipa::ToSchema;
use validate::{check_finite, check_range};

/// A further harmonic of the transmission error, `e_j sin(jΩτ + φ_j)`; it forces the pair
/// with `e_j (jΩ)² sin(jΩτ + φ_j)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ExcitationHarmonic {
    /// Harmonic order j of the mesh frequency, 2 ≤ j ≤ 64 (order 1 is `fah`).
    pub order: u32,
    /// Amplitude e_j of the transmission error, in half-backlashes. Default 0.
    #[serde(default)]
    pub amplitude: f64,
    /// Phase φ_j in radians. Default 0.
    #[serde(default)]
    pub phase: f64,
}

/// The dimensionless gear pair. Every field defaults to the paper preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(
    default,
    deny_unknown_fields,
    from = "physical::ModelWire",
    into = "physical::ModelWire"
)]
pub struct GearPair {
    /// Mesh (excitation) frequency Ω, relative to the natural frequency; 0 < Ω ≤ 20. Default 0.7.
    pub omega: f64,
    /// Damping ratio ζ; 0 ≤ ζ ≤ 10. Default 0.02.
    pub zeta: f64,
    /// Mean load fm (dimensionless); |fm| ≤ 100. Default 0.1.
    pub fm: f64,
    /// Transmission-error amplitude fah (half-backlashes); 0 ≤ fah ≤ 100. Default 0.2.
    pub fah: f64,
    /// Transmission-error phase φ in radians; |φ| ≤ 1000. Default 0.
    pub phi: f64,
    /// Further harmonics of the transmission error (at most 32). Default none.
    pub excitation_harmonics: Vec<ExcitationHarmonic>,
    /// The mesh stiffness model. Default: the paper's rectangular wave.
    pub stiffness: MeshStiffness,
    /// A physical model (`"kind": "physical"` in the request) not yet resolved: `resolved()`
    /// replaces every field above by its conversion. The fields above hold defaults until
    /// then (the stiffness the geometry with its fit, so that checks of the stiffness kind
    /// see what the resolution gives).
    #[serde(skip)]
    pub physical: Option<Box<PhysicalGearPair>>,
}

impl Default for GearPair {
    fn default() -> Self {
        GearPair {
            omega: 0.7,
            zeta: 0.02,
            fm: 0.1,
            fah: 0.2,
            phi: 0.0,
            excitation_harmonics: Vec::new(),
            stiffness: MeshStiffness::default(),
            physical: None,
        }
    }
}

impl GearPair {
    /// The unresolved model of a physical pair (see `physical`).
    pub fn from_physical(p: PhysicalGearPair) -> GearPair {
        GearPair {
            stiffness: p.stiffness_placeholder(),
            physical: Some(Box::new(p)),
            ..GearPair::default()
        }
    }

    /// The physical model and its conversion, resolved once (`None` for a dimensionless
    /// model). Problems are named under `model.`.
    pub fn resolve_physical(&self) -> Option<Result<DimensionlessModel, Problems>> {
        self.physical.as_ref().map(|p| p.resolve("model"))
    }

    /// [`GearPair::resolved`], with a physical model's resolution besides (the model it maps
    /// to and its conversion; `None` for a dimensionless model), resolved once.
    pub fn resolved_physical(&self) -> Result<(GearPair, Option<DimensionlessModel>), Problems> {
        match self.resolve_physical() {
            Some(d) => {
                let d = d?;
                Ok((d.model.clone(), Some(d)))
            }
            None => Ok((self.resolved()?, None)),
        }
    }
}

/// Backlash (dead-zone) function `f(x)`.
#[inline]
pub fn backlash(x: f64) -> f64 {
    if x > 1.0 {
        x - 1.0
    } else if x < -1.0 {
        x + 1.0
    } else {
        0.0
    }
}

/// Which side of the backlash the teeth are on: the three regimes of `f`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// `x < −1`: back-side (coast) contact, `f = x + 1`.
    Back,
    /// `|x| ≤ 1`: teeth separated, `f = 0`.
    Gap,
    /// `x > 1`: drive-side contact, `f = x − 1`.
    Drive,
}

impl Contact {
    /// The regime that contains `x` (the boundaries belong to the gap).
    #[inline]
    pub fn of(x: f64) -> Contact {
        if x > 1.0 {
            Contact::Drive
        } else if x < -1.0 {
            Contact::Back
        } else {
            Contact::Gap
        }
    }
    /// The regime a trajectory enters at `x` moving with velocity `v` (acceleration `a` when
    /// v vanishes): decides the side for states on, or rounding-close to, x = ±1. Both
    /// solvers use it after a located crossing.
    pub fn entered(x: f64, v: f64, a: f64) -> Contact {
        let near = |b: f64| (x - b).abs() <= 1e-12;
        let dir = if v != 0.0 { v } else { a };
        if near(1.0) {
            if dir > 0.0 {
                Contact::Drive
            } else {
                Contact::Gap
            }
        } else if near(-1.0) {
            if dir < 0.0 {
                Contact::Back
            } else {
                Contact::Gap
            }
        } else {
            Contact::of(x)
        }
    }
    /// `f(x)` evaluated with this regime's branch (continuous across the boundaries).
    #[inline]
    pub fn force(self, x: f64) -> f64 {
        match self {
            Contact::Drive => x - 1.0,
            Contact::Back => x + 1.0,
            Contact::Gap => 0.0,
        }
    }
    /// `f'(x)` in this regime: 1 in contact, 0 in the gap.
    #[inline]
    pub fn slope(self) -> f64 {
        match self {
            Contact::Gap => 0.0,
            _ => 1.0,
        }
    }
}

impl GearPair {
    /// The mesh period T = 2π/Ω.
    pub fn period(&self) -> f64 {
        TAU / self.omega
    }

    /// Every problem with these parameters, each under `at.<field>`.
    pub fn validate(&self, at: &str, problems: &mut Problems) {
        if let Some(physical) = &self.physical {
            // The dimensionless fields are placeholders until the model is resolved.
            physical.validate(at, problems);
            return;
        }
        let p = |f: &str| format!("{at}.{f}");
        if check_finite(problems, &p("omega"), self.omega)
            && !(self.omega > 0.0 && self.omega <= 20.0)
        {
            problems.push(
                p("omega"),
                format!("must satisfy 0 < omega ≤ 20, got {}", self.omega),
            );
        }
        check_range(problems, &p("zeta"), self.zeta, 0.0, 10.0);
        check_range(problems, &p("fm"), self.fm, -100.0, 100.0);
        check_range(problems, &p("fah"), self.fah, 0.0, 100.0);
        check_range(problems, &p("phi"), self.phi, -1000.0, 1000.0);
        if self.excitation_harmonics.len() > MAX_HARMONICS {
            problems.push(
                p("excitation_harmonics"),
                format!(
                    "at most {MAX_HARMONICS} harmonics are accepted, got {}",
                    self.excitation_harmonics.len()
                ),
            );
        }
        for (i, h) in self.excitation_harmonics.iter().enumerate() {
            let hp = format!("{at}.excitation_harmonics[{i}]");
            if h.order < 2 || h.order > MAX_HARMONIC_ORDER {
                problems.push(
                    format!("{hp}.order"),
                    format!(
                        "must satisfy 2 ≤ order ≤ {MAX_HARMONIC_ORDER} (order 1 is fah), got {}",
                        h.order
                    ),
                );
            }
            check_range(
                problems,
                &format!("{hp}.amplitude"),
                h.amplitude,
                -100.0,
                100.0,
            );
            check_range(problems, &format!("{hp}.phase"), h.phase, -1000.0, 1000.0);
        }
        self.stiffness.validate(&p("stiffness"), problems);
    }

    /// Validates on its own, with fields under `model.`.
    pub fn validated(&self) -> Result<(), Problems> {
        let mut problems = Problems::default();
        self.validate("model", &mut problems);
        problems.into_result()
    }

    /// The model with a geometry-derived stiffness replaced by its fit (once per request);
    /// other models are returned as they are.
    pub fn resolved(&self) -> Result<GearPair, Problems> {
        if let Some(physical) = self.resolve_physical() {
            return physical.map(|d| d.model);
        }
        Ok(GearPair {
            stiffness: self.stiffness.resolved("model.stiffness")?,
            ..self.clone()
        })
    }

    /// The equation of motion in the form the solvers evaluate. A geometry-derived stiffness
    /// is fitted here when the model was not `resolved` first (that costs a stiffness
    /// computation per call; jobs resolve once).
    pub fn equation(&self) -> GearEquation {
        if self.physical.is_some() || matches!(self.stiffness, MeshStiffness::GearGeometry { .. }) {
            if let Ok(m) = self.resolved() {
                return m.equation();
            }
        }
        let omega = self.omega;
        let mut forcing = vec![Sinusoid {
            amplitude: self.fah * omega * omega,
            frequency: omega,
            phase: self.phi,
        }];
        for h in &self.excitation_harmonics {
            let w = h.order as f64 * omega;
            forcing.push(Sinusoid {
                amplitude: h.amplitude * w * w,
                frequency: w,
                phase: h.phase,
            });
        }
        forcing.retain(|s| s.amplitude != 0.0);
        let stiffness = match &self.stiffness {
            MeshStiffness::Rectangular {
                contact_ratio,
                a,
                b,
                phase,
            } => StiffnessLaw::Rectangular {
                k_double: 1.0 + a,
                k_single: 1.0 - b,
                double_end: contact_ratio - 1.0,
                phase: *phase,
            },
            MeshStiffness::Constant { k0 } => StiffnessLaw::Constant(*k0),
            // Only reached when the geometry is invalid (validation reports it first).
            MeshStiffness::GearGeometry { .. } => StiffnessLaw::Constant(1.0),
            MeshStiffness::Fourier { k0, harmonics } => StiffnessLaw::Fourier {
                k0: *k0,
                terms: harmonics
                    .iter()
                    .map(|h| Sinusoid {
                        amplitude: h.amplitude,
                        frequency: h.order as f64 * omega,
                        phase: h.phase,
                    })
                    .filter(|s| s.amplitude != 0.0)
                    .collect(),
            },
        };
        GearEquation {
            omega,
            period: self.period(),
            two_zeta: 2.0 * self.zeta,
            fm: self.fm,
            forcing,
            stiffness,
        }
    }
}

/// `amplitude · sin(frequency · τ + phase)` (forcing) or `· cos(…)` (stiffness harmonics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    pub amplitude: f64,
    pub frequency: f64,
    pub phase: f64,
}

/// The stiffness law as the solvers evaluate it.
#[derive(Debug, Clone, PartialEq)]
pub enum StiffnessLaw {
    /// `k_double` for mesh phase θ < `double_end`, else `k_single`; θ = frac(τ/T + phase).
    Rectangular {
        k_double: f64,
        k_single: f64,
        double_end: f64,
        phase: f64,
    },
    Constant(f64),
    /// `k0 + Σ amplitude cos(frequency τ + phase)`.
    Fourier {
        k0: f64,
        terms: Vec<Sinusoid>,
    },
}

/// The equation of motion, precomputed for evaluation:
/// `x'' = fm + Σ forcing − 2ζ x' − k(τ) f(x)`.
#[derive(Debug, Clone, PartialEq)]
pub struct GearEquation {
    pub omega: f64,
    pub period: f64,
    pub two_zeta: f64,
    pub fm: f64,
    pub forcing: Vec<Sinusoid>,
    pub stiffness: StiffnessLaw,
}

impl GearEquation {
    /// The external force `F(τ) = fm + Σ a sin(w τ + φ)`.
    #[inline]
    pub fn force(&self, t: f64) -> f64 {
        let mut f = self.fm;
        for s in &self.forcing {
            f += s.amplitude * (s.frequency * t + s.phase).sin();
        }
        f
    }

    /// The mesh stiffness at time τ.
    #[inline]
    pub fn stiffness_at(&self, t: f64) -> f64 {
        match &self.stiffness {
            StiffnessLaw::Rectangular {
                k_double,
                k_single,
                double_end,
                phase,
            } => {
                let u = t / self.period + phase;
                let theta = u - u.floor();
                if theta < *double_end {
                    *k_double
                } else {
                    *k_single
                }
            }
            StiffnessLaw::Constant(k) => *k,
            StiffnessLaw::Fourier { k0, terms } => {
                let mut k = *k0;
                for s in terms {
                    k += s.amplitude * (s.frequency * t + s.phase).cos();
                }
                k
            }
        }
    }

    /// Whether k(τ) is constant between switch times (so a segment has one stiffness).
    pub fn piecewise_constant_stiffness(&self) -> bool {
        !matches!(self.stiffness, StiffnessLaw::Fourier { .. })
    }

    /// The `j`-th stiffness switch time (j = 0, 1, 2, …, increasing), or `None` when the
    /// stiffness never switches. Even j: θ = 0 (start of double contact); odd j: θ = ε − 1.
    /// Computed from integers so that equal instants compare equal.
    #[inline]
    pub fn switch_time(&self, j: i64) -> Option<f64> {
        match &self.stiffness {
            StiffnessLaw::Rectangular {
                double_end, phase, ..
            } => {
                let m = j.div_euclid(2) as f64;
                let s = if j.rem_euclid(2) == 1 {
                    *double_end
                } else {
                    0.0
                };
                Some((m + s - phase) * self.period)
            }
            _ => None,
        }
    }

    /// Index of the first switch strictly after `t + guard`.
    pub fn first_switch_after(&self, t: f64, guard: f64) -> Option<i64> {
        let StiffnessLaw::Rectangular { phase, .. } = &self.stiffness else {
            return None;
        };
        let mut j = 2 * ((t / self.period + phase).floor() as i64) - 2;
        while self.switch_time(j)? <= t + guard {
            j += 1;
        }
        Some(j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_preset_is_valid_and_has_the_papers_stiffness() {
        let g = GearPair::default();
        assert!(g.validated().is_ok());
        let e = g.equation();
        let t = g.period();
        // θ < ε − 1 = 0.68: double contact, k = 1.116; afterwards 1 − 0.414.
        assert_eq!(e.stiffness_at(0.1 * t), 1.116);
        assert_eq!(e.stiffness_at(0.9 * t), 1.0 - 0.414);
        assert!((e.switch_time(1).unwrap() - 0.68 * t).abs() < 1e-12);
        assert_eq!(e.switch_time(2).unwrap(), t);
    }

    #[test]
    fn switch_index_search_is_strict() {
        let g = GearPair::default();
        let e = g.equation();
        let t = g.period();
        let j = e.first_switch_after(t, 0.0).unwrap();
        assert!((e.switch_time(j).unwrap() - 1.68 * t).abs() < 1e-12);
        let j = e.first_switch_after(0.5 * t, 0.0).unwrap();
        assert!((e.switch_time(j).unwrap() - 0.68 * t).abs() < 1e-12);
    }

    #[test]
    fn invalid_parameters_are_named_by_field() {
        let g = GearPair {
            omega: -1.0,
            zeta: f64::NAN,
            stiffness: MeshStiffness::Rectangular {
                contact_ratio: 2.5,
                a: 0.1,
                b: 1.2,
                phase: 0.0,
            },
            ..GearPair::default()
        };
        let err = g.validated().unwrap_err();
        let fields: Vec<_> = err.0.iter().map(|p| p.field.as_str()).collect();
        assert_eq!(
            fields,
            [
                "model.omega",
                "model.zeta",
                "model.stiffness.contact_ratio",
                "model.stiffness.b"
            ]
        );
    }

    #[test]
    fn fourier_stiffness_must_stay_positive() {
        let g = GearPair {
            stiffness: MeshStiffness::Fourier {
                k0: 1.0,
                harmonics: vec![
                    StiffnessHarmonic {
                        order: 1,
                        amplitude: 0.6,
                        phase: 0.0,
                    },
                    StiffnessHarmonic {
                        order: 2,
                        amplitude: -0.5,
                        phase: 0.0,
                    },
                ],
            },
            ..GearPair::default()
        };
        let err = g.validated().unwrap_err();
        assert_eq!(err.0.len(), 1);
        assert_eq!(err.0[0].field, "model.stiffness.k0");
    }

    #[test]
    fn backlash_is_a_dead_zone() {
        assert_eq!(backlash(1.5), 0.5);
        assert_eq!(backlash(0.3), 0.0);
        assert_eq!(backlash(-1.25), -0.25);
        for x in [-3.0, -1.0, 0.0, 1.0, 2.0] {
            assert_eq!(Contact::of(x).force(x), backlash(x));
        }
    }
}
