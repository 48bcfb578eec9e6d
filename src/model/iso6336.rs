//! The dynamic factor K_v of ISO 6336-1, method B, for comparison with the simulated K_v.
//! Implemented: the expressions of ISO 6336-1:2006, clause 6.5 ("Determination using
//! method B") and its Table 8 (C_v1 … C_v7). Clause and equation numbers below are those of the
//! 2006 edition as the open implementation gfsReboucas/Drivetrain cites them (the printed
//! standard was not at hand); another open implementation, checked against the 2019 text,
//! cites the same clause 6.5 and numbers (6)–(9), (15)–(19), (30)–(32) for the 2019 edition.
//! Where the 2019 edition differs, this file follows 2006: 2019's eq. (17) takes
//! B_k = |1 − c' min(C_a1 + C_f2, C_a2 + C_f1)/(F_t K_A/b)| with root relief C_f (here
//! C_f = 0, so both agree) and, by a footnote, B_k = 1 for ISO 1328-1:2013 grades 6 and coarser
//! (not applied here: geardyn has no accuracy grade, its inputs are the deviations themselves).
//! Checked against the published K_v of ISO/TR 6336-30:2017 Annex A example 1 (tests/physical.rs).
//!
//! Method B in a few lines (symbols as in the standard, units as it states them):
//! - 6.5.3, eq. (6): resonance speed of the pinion `n_E1 = 30000/(π z₁) · √(c_γα / m_red)` in
//!   min⁻¹, with `c_γα` the mean mesh stiffness per unit face width in N/(mm·µm) and `m_red`
//!   the reduced mass of the pair per unit face width on the line of action in kg/mm
//!   (eq. (7), or the solid-disc approximation of 6.5.9, eq. (30));
//! - eq. (9): resonance ratio `N = n₁ / n_E1` (the pinion's speed);
//! - eq. (11), (12): lower limit of the main resonance range
//!   `N_S = 0.5 + 0.35 √(F_t K_A / (100 b))` when `F_t K_A / b < 100 N/mm`, else `N_S = 0.85`;
//! - eq. (15)–(17): `B_p = c' f_pb,eff / (F_t K_A / b)`, `B_f = c' f_fα,eff / (F_t K_A / b)`,
//!   `B_k = |1 − c' C_a / (F_t K_A / b)|` (c' the single stiffness in N/(mm·µm), the
//!   deviations and tip relief in µm); eq. (18), (19): `f_pb,eff = f_pb − y_p`,
//!   `f_fα,eff = f_fα − y_f` (geardyn takes the effective values as inputs);
//! - ranges: subcritical `N ≤ N_S` (6.5.4, eq. (13), (14)): `K_v = N K + 1` with
//!   `K = C_v1 B_p + C_v2 B_f + C_v3 B_k`; main resonance `N_S < N ≤ 1.15` (6.5.5, eq. (20)):
//!   `K_v = C_v1 B_p + C_v2 B_f + C_v4 B_k + 1`; supercritical `N ≥ 1.5` (6.5.6, eq. (21)):
//!   `K_v = C_v5 B_p + C_v6 B_f + C_v7`; intermediate `1.15 < N < 1.5` (6.5.7, eq. (22)):
//!   linear in N between the values at 1.15 and 1.5;
//! - the coefficients `C_v1 … C_v7` depend on the total contact ratio ε_γ (Table 8): for
//!   1 < ε_γ ≤ 2, C_v1 = 0.32,
//!   C_v2 = 0.34, C_v3 = 0.23, C_v4 = 0.90, C_v5 = 0.47, C_v6 = 0.47; for ε_γ > 2,
//!   C_v2 = 0.57/(ε_γ − 0.3), C_v3 = 0.096/(ε_γ − 1.56), C_v4 = (0.57 − 0.05 ε_γ)/(ε_γ − 1.44),
//!   C_v6 = 0.12/(ε_γ − 1.74); C_v7 = 0.75 for ε_γ ≤ 1.5, 0.125 sin(π (ε_γ − 2)) + 0.875 for
//!   1.5 < ε_γ ≤ 2.5, 1 above.
//!
//! What geardyn puts in: `c_γα` = the geometry's mean mesh stiffness k_m per face width,
//! `c'` = the largest single-pair stiffness of the geometry per face width (the standard's
//! definition of c'), `m_red` = the effective mass m_e per face width (the same reduced mass
//! the dynamic model uses), `F_t = 2000 T₁ / d₁` at the reference circle, ε_γ = ε_α (spur).
//! The standard's own empirical stiffness formulas (clause 9) are not used: the comparison is
//! for the same pair as the simulation.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Which speed range of method B a resonance ratio is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpeedRange {
    /// N ≤ N_S.
    Subcritical,
    /// N_S < N ≤ 1.15.
    MainResonance,
    /// 1.15 < N < 1.5 (linear interpolation).
    Intermediate,
    /// N ≥ 1.5.
    Supercritical,
}

/// The inputs of method B that do not depend on the speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodB {
    /// Total contact ratio ε_γ (dimensionless).
    pub contact_ratio: f64,
    /// Single stiffness c', N/(mm·µm).
    pub single_stiffness: f64,
    /// Line load F_t K_A / b, N/mm.
    pub line_load: f64,
    /// Effective base pitch deviation f_pb,eff, µm.
    pub base_pitch_deviation_um: f64,
    /// Effective profile form deviation f_fα,eff, µm.
    pub profile_form_deviation_um: f64,
    /// Tip relief C_a, µm.
    pub tip_relief_um: f64,
}

/// The coefficients C_v1 … C_v7 of Table 8 for a total contact ratio ε_γ > 1.
pub fn coefficients(eps_gamma: f64) -> [f64; 7] {
    let (c2, c3, c4, c6) = if eps_gamma <= 2.0 {
        (0.34, 0.23, 0.90, 0.47)
    } else {
        (
            0.57 / (eps_gamma - 0.3),
            0.096 / (eps_gamma - 1.56),
            (0.57 - 0.05 * eps_gamma) / (eps_gamma - 1.44),
            0.12 / (eps_gamma - 1.74),
        )
    };
    let c7 = if eps_gamma <= 1.5 {
        0.75
    } else if eps_gamma <= 2.5 {
        0.125 * (std::f64::consts::PI * (eps_gamma - 2.0)).sin() + 0.875
    } else {
        1.0
    };
    [0.32, c2, c3, c4, 0.47, c6, c7]
}

/// Resonance speed of the pinion n_E1 in min⁻¹ (rpm), eq. (6): `30000/(π z₁) · √(c_γα/m_red)`,
/// `c_γα` in N/(mm·µm), `m_red` in kg/mm.
pub fn resonance_speed_rpm(z1: u32, mesh_stiffness: f64, reduced_mass_kg_per_mm: f64) -> f64 {
    30000.0 / (std::f64::consts::PI * z1 as f64) * (mesh_stiffness / reduced_mass_kg_per_mm).sqrt()
}

impl MethodB {
    /// N_S, the lower limit of the main resonance range, eq. (11), (12).
    pub fn main_resonance_start(&self) -> f64 {
        if self.line_load < 100.0 {
            0.5 + 0.35 * (self.line_load / 100.0).sqrt()
        } else {
            0.85
        }
    }

    /// (B_p, B_f, B_k), eq. (15)–(17).
    pub fn b_factors(&self) -> (f64, f64, f64) {
        let w = self.line_load;
        (
            self.single_stiffness * self.base_pitch_deviation_um / w,
            self.single_stiffness * self.profile_form_deviation_um / w,
            (1.0 - self.single_stiffness * self.tip_relief_um / w).abs(),
        )
    }

    /// The range of resonance ratio `n`.
    pub fn range(&self, n: f64) -> SpeedRange {
        if n <= self.main_resonance_start() {
            SpeedRange::Subcritical
        } else if n <= 1.15 {
            SpeedRange::MainResonance
        } else if n < 1.5 {
            SpeedRange::Intermediate
        } else {
            SpeedRange::Supercritical
        }
    }

    /// K_v at resonance ratio `n = n₁/n_E1`, eq. (14), (20), (21), (22).
    pub fn dynamic_factor(&self, n: f64) -> f64 {
        let c = coefficients(self.contact_ratio);
        let (bp, bf, bk) = self.b_factors();
        let main = c[0] * bp + c[1] * bf + c[3] * bk + 1.0;
        let supercritical = c[4] * bp + c[5] * bf + c[6];
        match self.range(n) {
            SpeedRange::Subcritical => n * (c[0] * bp + c[1] * bf + c[2] * bk) + 1.0,
            SpeedRange::MainResonance => main,
            SpeedRange::Intermediate => supercritical + (main - supercritical) * (1.5 - n) / 0.35,
            SpeedRange::Supercritical => supercritical,
        }
    }
}
