//! The exact piecewise-analytic solver.
//!
//! Between events the equation of motion (docs/model.md §1) is linear with constant
//! coefficients. With `u = x − c` (`c = 1` in drive-side contact, `−1` in back-side contact,
//! `0` in the gap) and `κ = k` in contact, `κ = 0` in the gap,
//!
//! ```text
//! u'' + 2ζ u' + κ u = fm + Σ_i a_i sin(w_i τ + φ_i)
//! ```
//!
//! whose solution from `(u0, u0')` at the segment start `τ0` is, with `s = τ − τ0`,
//!
//! ```text
//! u(s) = fm/κ + Σ_i p_i(s) + Φ11(s) h0 + Φ12(s) h1        (contact)
//! u(s) = fm R(s) + Σ_i p_i(s) + Φ11(s) h0 + Φ12(s) h1     (gap, Φ11 = 1)
//! ```
//!
//! - `Φ(s)` is the transition matrix of the homogeneous equation (also the transition of every
//!   tangent column): `Φ = [[E(C + ζS), ES], [−κ ES, E(C − ζS)]]` with `E = e^{−ζs}`,
//!   `C = cos ωd s`, `S = sin(ωd s)/ωd`, `ωd² = κ − ζ²` (underdamped); `S = s`, `C = 1`
//!   (critical); and for the overdamped case the two-exponential form with
//!   `μ1 = −κ/(ζ + γ)`, `μ2 = −(ζ + γ)`, `γ² = ζ² − κ`, written with `(1 − e^{−2γs})/(2γ)`
//!   (via `expm1`, smooth as γ → 0). The gap is `Φ = [[1, (1 − e^{−2ζs})/(2ζ)], [0, e^{−2ζs}]]`,
//!   again via `expm1` and a series for small `2ζs`, and `s`, `1` at ζ = 0.
//! - `p_i` is the particular solution of each sinusoid,
//!   `a_i/(D² + E²) (D sin θ − E cos θ)` with `D = κ − w_i²`, `E = 2ζ w_i`; at an exact
//!   undamped resonance (`ζ = 0`, `κ = w_i²`) the secular `−a_i s cos θ / (2 w_i)`.
//! - `R(s) = s² ψ(2ζs)`, `ψ(z) = (e^{−z} − 1 + z)/z²` (series for `z < 1`), is the gap's
//!   response to the constant force; `R = s²/2` at ζ = 0.
//! - `h0, h1` are chosen so that the segment starts at the given state.
//!
//! A segment runs from an event to the next stiffness switch or Poincaré instant (known
//! times, the same breakpoints as dopri5) or to the first crossing of x = ±1 inside it.
//!
//! **Never missing a crossing.** x is monotone between consecutive zeros of v, so every
//! crossing of x = ±1 is bracketed once all turning points (zeros of v) are known. They are
//! found on a grid of spacing `(π/4)/f`, `f` the fastest rate present (every forcing frequency
//! and `√κ + 2ζ`), and each grid interval is *certified*: with rigorous bounds `B_n ≥ |x^{(n)}|`
//! over the segment (from the closed form: `Σ |amplitude_i| w_i^n`, `(√κ + 2ζ)^{n−1}` times the
//! energy norm `√(κ h0² + h1²)`, which never grows, and the gap's force term), an interval
//! has no zero of v when the cubic Hermite interpolant of v (from v and a = x'' at its ends)
//! stays farther from zero than its error bound `B5 h⁴/384`, and at most one zero when
//! a = v' keeps one sign (its ends have the same sign and are larger than `B4 h²/8`).
//! Intervals that cannot be certified are bisected. So a local extreme of x that reaches past
//! ±1 between two grid points (a grazing contact) is found too. Roots are refined by
//! safeguarded Newton (bisection fallback), started from the root of the cubic Hermite
//! interpolant, to about one ulp of τ. The bound |x| ≤ `x_bound` is checked at segment ends
//! and at every local extreme.
//!
//! **Grazing contacts** counted in `stats.grazings`: crossings found at a local extreme of x
//! whose grid interval has both ends inside the regime (x dips across ±1 and returns within
//! one grid interval: invisible to sampling alone), and extremes that touch ±1 to within
//! 1e-12 without crossing.
//!
//! No allocation in the segment loop: the per-regime coefficients and the per-segment
//! forcing coefficients live in buffers sized once per run.

use std::f64::consts::FRAC_PI_4;
use std::ops::ControlFlow;

use super::{Dense, Observer, RunLimits, RunOutcome, SolverStats, StopReason};
use crate::model::{Contact, GearEquation, Sinusoid, StiffnessLaw};

/// `(1 − e^{−z})/z` for `z ≥ 0`, accurate for small z (1 at z = 0).
#[inline]
fn one_minus_exp_over(z: f64) -> f64 {
    if z < 1e-4 {
        1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0))
    } else {
        -(-z).exp_m1() / z
    }
}

/// `1/(n + 2)!` for n = 0, 1, …, 15: the Taylor coefficients of ψ.
const PSI_COEFFICIENTS: [f64; 16] = {
    let mut c = [0.0; 16];
    let mut f = 2.0;
    let mut n = 0;
    while n < 16 {
        c[n] = 1.0 / f;
        f *= (n + 3) as f64;
        n += 1;
    }
    c
};

/// `ψ(z) = (e^{−z} − 1 + z)/z²` for `z ≥ 0` (1/2 at z = 0): its Taylor series below 1/2
/// (16 terms, remainder below 1e-19), else the closed form (which loses at most a few ulps
/// there to the cancellation in `e^{−z} − 1 + z`).
#[inline]
fn psi2(z: f64) -> f64 {
    if z < 0.5 {
        // Estrin's scheme in y = −z (short dependency chains; the terms fall fast).
        let c = &PSI_COEFFICIENTS;
        let y = -z;
        let y2 = y * y;
        let y4 = y2 * y2;
        let y8 = y4 * y4;
        let p = |i: usize| c[i] + c[i + 1] * y;
        let q0 = p(0) + y2 * p(2);
        let q1 = p(4) + y2 * p(6);
        let q2 = p(8) + y2 * p(10);
        let q3 = p(12) + y2 * p(14);
        (q0 + y4 * q1) + y8 * (q2 + y4 * q3)
    } else {
        ((-z).exp_m1() + z) / (z * z)
    }
}

/// The homogeneous regime `u'' + 2ζu' + κu = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// κ = 0: `u' = u0' e^{−2ζs}`.
    Gap,
    /// 0 < ζ² < κ (or ζ = 0): oscillating with `ωd = √(κ − ζ²)`.
    Under { wd: f64 },
    /// κ = ζ²: `(u0 + (u0' + ζu0)s) e^{−ζs}`.
    Critical,
    /// κ < ζ²: real rates `μ1 = −κ/(ζ + γ)` (slow) and `μ2 = −(ζ + γ)` (fast).
    Over { gamma: f64, mu1: f64, mu2: f64 },
}

/// Transition matrix of `u'' + 2ζu' + κu = 0` (and so of every tangent column of a regime).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modal {
    zeta: f64,
    kappa: f64,
    kind: Kind,
    /// `√κ + 2ζ`: bounds the norm of the system matrix in the energy norm, and is the
    /// fastest homogeneous rate.
    rate: f64,
}

impl Modal {
    /// The regime with stiffness `kappa ≥ 0` (0: the gap) and damping ratio `zeta ≥ 0`.
    pub fn new(kappa: f64, zeta: f64) -> Modal {
        let sk = kappa.sqrt();
        let kind = if kappa == 0.0 {
            Kind::Gap
        } else {
            // κ − ζ² as a product, without cancellation.
            let q = (sk - zeta) * (sk + zeta);
            if q > 0.0 {
                Kind::Under { wd: q.sqrt() }
            } else if q == 0.0 {
                Kind::Critical
            } else {
                let gamma = (-q).sqrt();
                Kind::Over {
                    gamma,
                    mu1: -kappa / (zeta + gamma),
                    mu2: -(zeta + gamma),
                }
            }
        };
        Modal {
            zeta,
            kappa,
            kind,
            rate: sk + 2.0 * zeta,
        }
    }

    /// `Φ(s)` as `[Φ11, Φ12, Φ21, Φ22]`: `(u, u')(s) = Φ(s) (u, u')(0)`.
    #[inline]
    pub fn transition(&self, s: f64) -> [f64; 4] {
        let z = self.zeta;
        match self.kind {
            Kind::Gap => {
                let z2 = 2.0 * z * s;
                if z2 < 1e-4 {
                    // 1 − e^{−z2} and e^{−z2} by their series.
                    [
                        1.0,
                        s * one_minus_exp_over(z2),
                        0.0,
                        1.0 - z2 * one_minus_exp_over(z2),
                    ]
                } else if z2 < 1.0 {
                    // One expm1 for both: e^{−z2} = 1 + expm1(−z2) ≥ 1/e, no relative loss.
                    let em = (-z2).exp_m1();
                    [1.0, -em / (2.0 * z), 0.0, 1.0 + em]
                } else {
                    [1.0, s * one_minus_exp_over(z2), 0.0, (-z2).exp()]
                }
            }
            Kind::Under { wd } => {
                let e = (-z * s).exp();
                let (sn, cs) = (wd * s).sin_cos();
                let es = e * (sn / wd);
                let ec = e * cs;
                [ec + z * es, es, -self.kappa * es, ec - z * es]
            }
            Kind::Critical => {
                let e = (-z * s).exp();
                let es = e * s;
                [e + z * es, es, -self.kappa * es, e - z * es]
            }
            Kind::Over { gamma, mu1, mu2 } => {
                let d = 2.0 * gamma;
                let e1 = (mu1 * s).exp();
                let es = e1 * s * one_minus_exp_over(d * s);
                let e2 = (mu2 * s).exp();
                if gamma >= 0.5 * z {
                    [
                        (-mu2 * e1 + mu1 * e2) / d,
                        es,
                        -self.kappa * es,
                        (mu1 * e1 - mu2 * e2) / d,
                    ]
                } else {
                    let ec = 0.5 * (e1 + e2);
                    [ec + z * es, es, -self.kappa * es, ec - z * es]
                }
            }
        }
    }
}

/// One forcing sinusoid's particular solution in one regime, in absolute time:
/// `P sin θ + Q cos θ` (`θ = wτ + φ`), or the secular `ρ s cos θ` at an exact undamped
/// resonance (then `P = Q = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Particular {
    w: f64,
    phase: f64,
    p: f64,
    q: f64,
    rho: f64,
}

impl Particular {
    fn new(s: &Sinusoid, kappa: f64, zeta: f64) -> Particular {
        let w = s.frequency;
        let d = kappa - w * w;
        let e = 2.0 * zeta * w;
        let den = d * d + e * e;
        if den > 0.0 && den.is_finite() {
            Particular {
                w,
                phase: s.phase,
                p: s.amplitude * d / den,
                q: -s.amplitude * e / den,
                rho: 0.0,
            }
        } else {
            Particular {
                w,
                phase: s.phase,
                p: 0.0,
                q: 0.0,
                rho: -s.amplitude / (2.0 * w),
            }
        }
    }
}

/// A forcing term of one segment in the segment's own time `s`:
/// `p(s) = (α + γs) sin ws + (β + δs) cos ws`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Term {
    w: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    delta: f64,
}

/// Everything that depends on the regime (contact side or gap, and the stiffness value)
/// but not on the segment.
#[derive(Debug, Clone, PartialEq)]
struct Regime {
    kappa: f64,
    modal: Modal,
    /// `fm/κ` in contact, 0 in the gap.
    static_offset: f64,
    /// `fm` in the gap (the `fm R(s)` term), 0 in contact.
    fm_gap: f64,
    particulars: Vec<Particular>,
}

impl Regime {
    fn new(eq: &GearEquation, kappa: f64) -> Regime {
        let zeta = 0.5 * eq.two_zeta;
        Regime {
            kappa,
            modal: Modal::new(kappa, zeta),
            static_offset: if kappa > 0.0 { eq.fm / kappa } else { 0.0 },
            fm_gap: if kappa > 0.0 { 0.0 } else { eq.fm },
            particulars: eq
                .forcing
                .iter()
                .map(|s| Particular::new(s, kappa, zeta))
                .collect(),
        }
    }
}

/// The state, velocity and acceleration of a segment at `s`, with the transition matrix.
#[derive(Debug, Clone, Copy)]
struct Eval {
    /// `x − c`.
    rel: f64,
    v: f64,
    a: f64,
    phi: [f64; 4],
    /// Energy norm `√(κ u_h² + u_h'²)` of the homogeneous part (non-increasing in s).
    energy: f64,
}

/// One closed-form segment of the trajectory over `[t0, t1]`: the piece the exact solver
/// hands to [`Observer::step`]. Evaluating it is evaluating the closed form.
#[derive(Debug, Clone, Copy)]
pub struct ExactSegment<'a, const N: usize> {
    t0: f64,
    t1: f64,
    modal: &'a Modal,
    terms: &'a [Term],
    /// `c`: 1 (drive), −1 (back) or 0 (gap).
    c: f64,
    static_offset: f64,
    fm_gap: f64,
    h0: f64,
    h1: f64,
    y0: [f64; N],
}

impl<'a, const N: usize> ExactSegment<'a, N> {
    /// The segment of `regime` (contact side `mode`) from state `y` at `t0`, to end no later
    /// than `t1`; `terms` (one per forcing sinusoid) receives the forcing in segment time.
    fn start(
        regime: &'a Regime,
        mode: Contact,
        terms: &'a mut [Term],
        t0: f64,
        t1: f64,
        y: [f64; N],
    ) -> Self {
        let c = mode_offset(mode);
        // The particular solution at the start, and so the homogeneous part's start.
        let mut p0 = regime.static_offset;
        let mut dp0 = 0.0;
        for (term, par) in terms.iter_mut().zip(&regime.particulars) {
            let (sn, cs) = (par.w * t0 + par.phase).sin_cos();
            *term = Term {
                w: par.w,
                alpha: par.p * cs - par.q * sn,
                beta: par.p * sn + par.q * cs,
                gamma: -par.rho * sn,
                delta: par.rho * cs,
            };
            p0 += term.beta;
            dp0 += term.delta + term.w * term.alpha;
        }
        ExactSegment {
            t0,
            t1,
            modal: &regime.modal,
            terms,
            c,
            static_offset: regime.static_offset,
            fm_gap: regime.fm_gap,
            h0: (y[0] - c) - p0,
            h1: y[1] - dp0,
            y0: y,
        }
    }

    #[inline]
    fn eval(&self, s: f64) -> Eval {
        self.combine(s, self.modal.transition(s), f64::sin_cos)
    }

    /// `eval(0.0)` without transcendental functions (Φ(0) = I, sin 0 = 0, cos 0 = 1).
    #[inline]
    fn eval_start(&self) -> Eval {
        self.combine(0.0, [1.0, 0.0, 0.0, 1.0], |_| (0.0, 1.0))
    }

    #[inline(always)]
    fn combine(&self, s: f64, phi: [f64; 4], trig: impl Fn(f64) -> (f64, f64)) -> Eval {
        let uh = phi[0] * self.h0 + phi[1] * self.h1;
        let vh = phi[2] * self.h0 + phi[3] * self.h1;
        let mut rel = self.static_offset + uh;
        let mut v = vh;
        let mut a = -2.0 * self.modal.zeta * vh - self.modal.kappa * uh;
        for t in self.terms {
            let (sn, cs) = trig(t.w * s);
            let am = t.alpha + t.gamma * s;
            let bm = t.beta + t.delta * s;
            let p = am * sn + bm * cs;
            rel += p;
            v += t.gamma * sn + t.delta * cs + t.w * (am * cs - bm * sn);
            a += 2.0 * t.w * (t.gamma * cs - t.delta * sn) - t.w * t.w * p;
        }
        if self.fm_gap != 0.0 {
            rel += self.fm_gap * s * s * psi2(2.0 * self.modal.zeta * s);
            v += self.fm_gap * phi[1];
            a += self.fm_gap * phi[3];
        }
        Eval {
            rel,
            v,
            a,
            phi,
            energy: (self.modal.kappa * uh * uh + vh * vh).sqrt(),
        }
    }

    /// The full state (tangent columns included) from an evaluation.
    #[inline]
    fn state(&self, e: &Eval) -> [f64; N] {
        let mut y = [0.0; N];
        y[0] = self.c + e.rel;
        y[1] = e.v;
        let p = &e.phi;
        let mut i = 2;
        while i + 1 < N {
            let (dx, dv) = (self.y0[i], self.y0[i + 1]);
            y[i] = p[0] * dx + p[1] * dv;
            y[i + 1] = p[2] * dx + p[3] * dv;
            i += 2;
        }
        y
    }
}

impl<const N: usize> Dense<N> for ExactSegment<'_, N> {
    fn t0(&self) -> f64 {
        self.t0
    }
    fn t1(&self) -> f64 {
        self.t1
    }
    fn at(&self, t: f64) -> [f64; N] {
        let s = (t - self.t0).clamp(0.0, self.t1 - self.t0);
        self.state(&self.eval(s))
    }
}

/// Signed distance to leaving `mode` (positive inside) from `rel = x − c`, and its
/// derivative from v. In the gap (c = 0), the nearer boundary.
#[inline]
fn inside(mode: Contact, rel: f64, v: f64) -> (f64, f64) {
    match mode {
        Contact::Drive => (rel, v),
        Contact::Back => (-rel, -v),
        Contact::Gap => {
            if rel > 0.0 {
                (1.0 - rel, -v)
            } else {
                (rel + 1.0, v)
            }
        }
    }
}

/// The distance to leaving `mode` across one boundary, and its derivative: in contact the
/// only one; in the gap the upper one when x moves up (`up`), else the lower one.
#[inline]
fn branch(mode: Contact, up: bool, rel: f64, v: f64) -> (f64, f64) {
    match mode {
        Contact::Drive => (rel, v),
        Contact::Back => (-rel, -v),
        Contact::Gap => {
            if up {
                (1.0 - rel, -v)
            } else {
                (rel + 1.0, v)
            }
        }
    }
}

/// The smallest f64 above `t` (for `t ≥ 0`, finite).
#[inline]
fn next_up(t: f64) -> f64 {
    if t == 0.0 {
        f64::from_bits(1)
    } else if t > 0.0 {
        f64::from_bits(t.to_bits() + 1)
    } else {
        f64::from_bits(t.to_bits() - 1)
    }
}

/// A starting point for a root on `[lo, hi]` where `f` changes sign: the root of the cubic
/// Hermite interpolant of the end values `f0`, `f1` and derivatives `d0`, `d1` (a few
/// bracketed Newton steps on the cubic, from the secant point). Pure arithmetic; it saves
/// the closed-form evaluations Newton would otherwise spend getting close.
fn hermite_guess(lo: f64, hi: f64, f0: f64, d0: f64, f1: f64, d1: f64) -> f64 {
    let h = hi - lo;
    let (c1, c2, c3) = (
        h * d0,
        3.0 * (f1 - f0) - h * (2.0 * d0 + d1),
        2.0 * (f0 - f1) + h * (d0 + d1),
    );
    let f0_negative = f0 < 0.0;
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let mut th = f0 / (f0 - f1);
    if !(th > 0.0 && th < 1.0) {
        th = 0.5;
    }
    for _ in 0..6 {
        let p = f0 + th * (c1 + th * (c2 + th * c3));
        let dp = c1 + th * (2.0 * c2 + 3.0 * c3 * th);
        if (p < 0.0) == f0_negative {
            a = th;
        } else {
            b = th;
        }
        let n = th - p / dp;
        th = if n > a && n < b { n } else { 0.5 * (a + b) };
    }
    lo + th * h
}

/// A root of `f` in `[lo, hi]` with `f(lo)`, `f(hi)` of opposite signs (or one zero),
/// from `guess`: Newton's method on the derivative `f` returns, kept inside the shrinking
/// bracket and replaced by bisection whenever it leaves it or does not halve the bracket
/// (Numerical Recipes' `rtsafe`). Stops when the step or the bracket is below `tol`.
fn safe_newton(
    mut f: impl FnMut(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    flo: f64,
    fhi: f64,
    guess: f64,
    tol: f64,
) -> f64 {
    if flo == 0.0 {
        return lo;
    }
    if fhi == 0.0 {
        return hi;
    }
    let lo_negative = flo < 0.0;
    let mut x = guess;
    if !(x > lo && x < hi) {
        x = lo - flo * (hi - lo) / (fhi - flo);
    }
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    let mut dx_old = hi - lo;
    let mut dx = dx_old;
    // The previous Newton step (NaN after a bisection).
    let mut prev = f64::NAN;
    for _ in 0..100 {
        let (fx, dfx) = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == lo_negative {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / dfx;
        let bisect = !(newton > lo && newton < hi) || (2.0 * fx).abs() > (dx_old * dfx).abs();
        let x_new = if bisect {
            dx_old = dx;
            dx = 0.5 * (hi - lo);
            lo + dx
        } else {
            dx_old = dx;
            dx = newton - x;
            newton
        };
        if dx.abs() <= tol || hi - lo <= tol {
            return x_new.clamp(lo, hi);
        }
        if !bisect {
            // Quadratic convergence (a step far smaller than the previous one): the error
            // after this step is about C dx² with C = |dx| / prev². Below the tolerance, the
            // evaluation that would confirm it is not needed.
            if dx.abs() < 0.01 * prev.abs() && dx * dx * (dx.abs() / (prev * prev)) <= 0.25 * tol {
                return x_new.clamp(lo, hi);
            }
            prev = dx;
        } else {
            prev = f64::NAN;
        }
        x = x_new;
    }
    x
}

/// Deepest bisection of a grid interval whose zeros of v cannot be certified: 2^-40 of the
/// grid spacing is below the resolution of τ for any run length the service accepts.
const MAX_DEPTH: u32 = 40;

/// Grid spacing times the fastest rate: 8 grid intervals per fastest period.
const GRID_PHASE: f64 = FRAC_PI_4;

/// Where the scan of a segment ended.
#[derive(Debug, Clone, Copy)]
struct Exit {
    s: f64,
    /// The extreme at which the crossing was bracketed lies in a grid interval whose ends
    /// are both inside the regime.
    grazing: bool,
}

/// Scans one segment for turning points and the first exit from `mode`.
struct Scan<'s, 'a, const N: usize, O: Observer<N>> {
    seg: &'s ExactSegment<'a, N>,
    mode: Contact,
    /// The parts of the bound `B_n ≥ |x^(n)|` over `[s0, …]` (index n = 1, 2, 4, 5):
    /// `rate[n] · energy(s0) + forced[n] + gap[n] · e^{−2ζ s0}` (homogeneous, forcing and
    /// the gap's constant-force parts; module doc).
    rate: [f64; 6],
    forced: [f64; 6],
    gap: [f64; 6],
    tol: f64,
    /// Closed-form evaluations left for bisection in this segment (a last-resort guard
    /// against pathological bounds; not reached in practice).
    budget: u64,
    /// Bisection depth allowed.
    max_depth: u32,
    /// Start of the current monotone piece of x, and x − c there.
    piece_s: f64,
    piece_rel: f64,
    piece_v: f64,
    /// Both ends of the current grid interval are inside the regime.
    grid_inside: bool,
    observer: &'s mut O,
    grazings: u64,
    /// Largest |x| at the turning points reported (for the x bound inside a segment).
    x_extreme: f64,
}

impl<const N: usize, O: Observer<N>> Scan<'_, '_, N, O> {
    /// Closes the monotone piece at `s` (a turning point or a grid node): a crossing inside
    /// the piece ends the scan.
    fn piece_end(&mut self, s: f64, e: &Eval, turning: bool) -> ControlFlow<Exit> {
        if s <= self.piece_s && s > 0.0 {
            // Already closed here (a turning point on a grid node).
            return ControlFlow::Continue(());
        }
        let (g, _) = inside(self.mode, e.rel, e.v);
        let crossed = if turning { g < 0.0 } else { g <= 0.0 };
        if crossed {
            let seg = self.seg;
            let mode = self.mode;
            // x is monotone on the piece: in the gap, the boundary it moves towards is the
            // one it leaves by (the nearer one at the start may be the one it just entered by).
            let mut up = e.rel > self.piece_rel;
            if mode == Contact::Gap && branch(mode, up, e.rel, e.v).0 > 0.0 {
                up = !up;
            }
            let (g0, d0) = branch(mode, up, self.piece_rel, self.piece_v);
            let (g1, d1) = branch(mode, up, e.rel, e.v);
            let (g0, g1) = (g0.max(0.0), g1.min(0.0));
            let guess = hermite_guess(self.piece_s, s, g0, d0, g1, d1);
            let root = safe_newton(
                |q| {
                    let e = seg.eval(q);
                    branch(mode, up, e.rel, e.v)
                },
                self.piece_s,
                s,
                g0,
                g1,
                guess,
                self.tol,
            );
            return ControlFlow::Break(Exit {
                s: root,
                grazing: turning && self.grid_inside,
            });
        }
        if turning {
            let x = self.seg.c + e.rel;
            self.x_extreme = self.x_extreme.max(x.abs());
            self.observer.turning_point(self.seg.t0 + s, x);
            if g <= 1e-12 {
                self.grazings += 1;
            }
        }
        self.piece_s = s;
        self.piece_rel = e.rel;
        self.piece_v = e.v;
        ControlFlow::Continue(())
    }

    /// Finds the zeros of v in `(s0, s1]` in order (certified, see the module doc) and
    /// closes a piece at each.
    fn interval(
        &mut self,
        s0: f64,
        e0: &Eval,
        s1: f64,
        e1: &Eval,
        depth: u32,
    ) -> ControlFlow<Exit> {
        let h = s1 - s0;
        let (v0, v1, a0, a1) = (e0.v, e1.v, e0.a, e1.a);
        if !(v0.is_finite() && v1.is_finite() && a0.is_finite() && a1.is_finite())
            || (v0 == 0.0 && v1 == 0.0)
        {
            // Not finite (the run ends as unbounded), or x at rest: no turning point.
            return ControlFlow::Continue(());
        }
        let sign0 = if v0 != 0.0 { v0 > 0.0 } else { a0 > 0.0 };
        // A zero exactly at s1 counts as a sign change inside (s0, s1].
        let sign1 = if v1 != 0.0 { v1 > 0.0 } else { !sign0 };
        // Local bounds from the start of the interval.
        let bound = |n: usize| {
            let decay = if n >= 2 { e0.phi[3] } else { 1.0 };
            self.rate[n] * e0.energy + self.forced[n] + self.gap[n] * decay
        };
        let noise = 32.0 * f64::EPSILON;
        let noise_v = noise * (bound(1) + v0.abs());
        let noise_a = noise * (bound(2) + a0.abs());
        let h2 = h * h;
        // |a − linear interpolant| ≤ B4 h²/8; |v − Hermite cubic| ≤ B5 h⁴/384.
        let err_a = bound(4) * h2 * 0.125;
        let err_v = bound(5) * h2 * h2 / 384.0;
        let a_one_signed = a0 * a1 > 0.0 && a0.abs().min(a1.abs()) > err_a + noise_a;
        // No more to learn by bisecting: the bounds are down at rounding level, or the
        // depth or evaluation budget is spent.
        let exhausted = depth >= self.max_depth
            || self.budget == 0
            || (err_a <= noise_a && err_v <= noise_v)
            || !(err_a.is_finite() && err_v.is_finite());
        if sign0 == sign1 {
            if a_one_signed || exhausted {
                return ControlFlow::Continue(());
            }
            // Cubic Hermite interpolant of v on [0, 1] and its extremes.
            let c0 = v0;
            let c1 = h * a0;
            let c2 = 3.0 * (v1 - v0) - 2.0 * h * a0 - h * a1;
            let c3 = 2.0 * (v0 - v1) + h * a0 + h * a1;
            let sg = if sign0 { 1.0 } else { -1.0 };
            let mut m = (sg * v0).min(sg * v1);
            let eval_h = |th: f64| c0 + th * (c1 + th * (c2 + th * c3));
            // Roots of c1 + 2 c2 θ + 3 c3 θ² in (0, 1).
            let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
            let mut crit = |th: f64| {
                if th > 0.0 && th < 1.0 {
                    m = m.min(sg * eval_h(th));
                }
            };
            if qa.abs() > 1e-300 {
                let disc = qb * qb - 4.0 * qa * qc;
                if disc >= 0.0 {
                    let r = disc.sqrt();
                    let qq = -0.5 * (qb + qb.signum() * r);
                    if qq != 0.0 {
                        crit(qq / qa);
                        crit(qc / qq);
                    } else {
                        crit(0.0);
                    }
                }
            } else if qb != 0.0 {
                crit(-qc / qb);
            }
            if m > err_v + noise_v {
                return ControlFlow::Continue(());
            }
        } else if a_one_signed || exhausted || err_a <= noise_a {
            // Exactly one zero: refine it.
            let seg = self.seg;
            let f0 = if v0 != 0.0 {
                v0
            } else if sign0 {
                f64::MIN_POSITIVE
            } else {
                -f64::MIN_POSITIVE
            };
            let guess = hermite_guess(s0, s1, f0, a0, v1, a1);
            let mut last = (s1, *e1);
            let st = safe_newton(
                |q| {
                    let e = seg.eval(q);
                    last = (q, e);
                    (e.v, e.a)
                },
                s0,
                s1,
                f0,
                v1,
                guess,
                self.tol,
            );
            // The last evaluation is within the tolerance of the root, where v ≈ 0: x there
            // is x at the root to second order in the tolerance.
            let et = if st == s1 {
                *e1
            } else if (st - last.0).abs() <= 4.0 * self.tol {
                last.1
            } else {
                seg.eval(st)
            };
            return self.piece_end(st, &et, true);
        }
        let sm = 0.5 * (s0 + s1);
        self.budget = self.budget.saturating_sub(1);
        let em = self.seg.eval(sm);
        self.interval(s0, e0, sm, &em, depth + 1)?;
        self.interval(sm, &em, s1, e1, depth + 1)
    }
}

/// The distinct stiffness values of a piecewise-constant law.
fn stiffness_values(eq: &GearEquation) -> Vec<f64> {
    match &eq.stiffness {
        StiffnessLaw::Rectangular {
            k_double, k_single, ..
        } => {
            if k_double == k_single {
                vec![*k_double]
            } else {
                vec![*k_double, *k_single]
            }
        }
        StiffnessLaw::Constant(k) => vec![*k],
        StiffnessLaw::Fourier { k0, .. } => vec![*k0],
    }
}

/// Integrates `periods` mesh periods from `y0` at τ = 0 with the exact piecewise-analytic
/// solver, feeding `observer` exactly as [`integrate_dopri5`](super::integrate_dopri5) does:
/// one [`ExactSegment`] per closed-form segment, turning points (local extremes of x) inside
/// segments, contact changes at the crossings of x = ±1, and the Poincaré instants τ = nT
/// (the observer may change the state there, e.g. renormalise tangent columns; the run
/// continues from the changed state). Tangent columns (`N = 4, 6, …`) are carried by the
/// segments' transition matrices. `limits.max_steps` bounds the number of segments.
///
/// The stiffness must be piecewise constant in time (rectangular or constant); the jobs
/// layer rejects other laws, and [`integrate`](super::integrate) sends them to dopri5.
///
/// # Panics
/// If `N` is odd or below 2, or the stiffness law is a Fourier series.
pub fn integrate_exact<const N: usize, O: Observer<N>>(
    eq: &GearEquation,
    y0: [f64; N],
    periods: u64,
    limits: &RunLimits,
    observer: &mut O,
) -> RunOutcome<N> {
    assert!(N >= 2 && N % 2 == 0, "state layout is [x, v, δx₁, δv₁, …]");
    assert!(
        eq.piecewise_constant_stiffness(),
        "the exact solver needs a piecewise-constant stiffness"
    );
    // Per-regime data, computed once: the gap and each distinct stiffness value.
    let gap = Regime::new(eq, 0.0);
    let contacts: Vec<Regime> = stiffness_values(eq)
        .into_iter()
        .map(|k| Regime::new(eq, k))
        .collect();
    let mut terms = vec![Term::default(); eq.forcing.len()];

    let period = eq.period;
    let merge = 1e-12 * period;
    let mut switch_index = eq.first_switch_after(0.0, merge);
    let mut n_next: u64 = 1;
    let mut t_poincare = period;
    let mut t_switch = switch_index
        .and_then(|j| eq.switch_time(j))
        .unwrap_or(f64::INFINITY);
    let segment_end = |t_p: f64, t_s: f64| if t_s < t_p - merge { t_s } else { t_p };
    let mut seg_end = segment_end(t_poincare, t_switch);

    let mut stats = SolverStats::default();
    let mut t = 0.0f64;
    let mut y = y0;
    let finish = |reason, t, y, periods, stats| RunOutcome {
        reason,
        t,
        y,
        periods,
        stats,
    };
    if periods == 0 {
        return finish(StopReason::Completed, t, y, 0, stats);
    }
    let a0 =
        eq.force(0.0) - eq.two_zeta * y[1] - eq.stiffness_at(0.0) * crate::model::backlash(y[0]);
    let mut mode = Contact::entered(y[0], y[1], a0);

    loop {
        if t < seg_end {
            let k = eq.stiffness_at(0.5 * (t + seg_end));
            let regime = match mode {
                Contact::Gap => &gap,
                _ => contacts
                    .iter()
                    .find(|r| r.kappa == k)
                    .expect("every stiffness value has its regime"),
            };
            let length = seg_end - t;
            let seg = ExactSegment::start(regime, mode, &mut terms, t, seg_end, y);
            let (exit, e_end, x_extreme) = scan_segment(&seg, mode, length, observer, &mut stats);
            stats.segments += 1;
            match exit {
                None => {
                    y = seg.state(&e_end);
                    observer.step(&seg);
                    t = seg_end;
                }
                Some(ex) => {
                    // The crossing on the τ grid: at least one ulp after the start.
                    let mut tc = t + ex.s;
                    if tc <= t {
                        tc = next_up(t);
                    }
                    let tc = tc.min(seg_end);
                    let e = seg.eval(tc - t);
                    y = seg.state(&e);
                    let piece = ExactSegment { t1: tc, ..seg };
                    observer.step(&piece);
                    let next = match mode {
                        Contact::Drive | Contact::Back => Contact::Gap,
                        Contact::Gap => {
                            if e.rel > 0.0 {
                                Contact::Drive
                            } else {
                                Contact::Back
                            }
                        }
                    };
                    stats.crossings += 1;
                    if ex.grazing {
                        stats.grazings += 1;
                    }
                    observer.contact_change(tc, mode, next);
                    mode = next;
                    t = tc;
                }
            }
            // |x| at the segment's end and at its local extremes (it may pass the bound and
            // come back within one segment).
            let bounded =
                y[0].abs() <= limits.x_bound && y[1].is_finite() && x_extreme <= limits.x_bound;
            if !bounded {
                return finish(StopReason::Unbounded, t, y, n_next - 1, stats);
            }
            if stats.segments >= limits.max_steps {
                return finish(StopReason::StepLimit, t, y, n_next - 1, stats);
            }
            if t < seg_end {
                continue;
            }
        }
        // A breakpoint: a stiffness switch, a Poincaré instant, or both.
        if t_switch <= seg_end + merge {
            switch_index = switch_index.map(|j| j + 1);
            t_switch = switch_index
                .and_then(|j| eq.switch_time(j))
                .unwrap_or(f64::INFINITY);
        }
        if t_poincare <= seg_end + merge {
            let flow = observer.poincare(n_next, t, &mut y);
            if flow.is_break() {
                return finish(StopReason::Stopped, t, y, n_next, stats);
            }
            if n_next == periods {
                return finish(StopReason::Completed, t, y, n_next, stats);
            }
            n_next += 1;
            t_poincare = n_next as f64 * period;
        }
        seg_end = segment_end(t_poincare, t_switch);
        // A state that the observer moved, or rounding, may sit on the other side of ±1.
        let (g, _) = inside(mode, y[0] - mode_offset(mode), y[1]);
        if g < -1e-9 {
            let a = eq.force(t)
                - eq.two_zeta * y[1]
                - eq.stiffness_at(t) * crate::model::backlash(y[0]);
            mode = Contact::entered(y[0], y[1], a);
        }
    }
}

#[inline]
fn mode_offset(mode: Contact) -> f64 {
    match mode {
        Contact::Drive => 1.0,
        Contact::Back => -1.0,
        Contact::Gap => 0.0,
    }
}

/// Scans a segment of the given length: reports its turning points to the observer, and
/// returns the first exit from `mode` (if any), the evaluation at the segment's end, and the
/// largest |x| at the turning points reported.
fn scan_segment<const N: usize, O: Observer<N>>(
    seg: &ExactSegment<'_, N>,
    mode: Contact,
    length: f64,
    observer: &mut O,
    stats: &mut SolverStats,
) -> (Option<Exit>, Eval, f64) {
    let modal = seg.modal;
    let zeta2 = 2.0 * modal.zeta;
    // The parts of the derivative bounds (module doc); n = 0 and 3 are not used.
    let r = modal.rate;
    let mut rate = [0.0f64; 6];
    let mut forced = [0.0f64; 6];
    let mut gap = [0.0f64; 6];
    let fm = seg.fm_gap.abs();
    for n in 1..6 {
        rate[n] = r.powi(n as i32 - 1);
        gap[n] = if n >= 2 {
            fm * zeta2.powi(n as i32 - 2)
        } else {
            fm * length
        };
    }
    let mut fastest = r;
    for t in seg.terms {
        let (am, bm) = (
            t.alpha.abs() + t.gamma.abs() * length,
            t.beta.abs() + t.delta.abs() * length,
        );
        let amp = (am * am + bm * bm).sqrt();
        let damp = (t.gamma * t.gamma + t.delta * t.delta).sqrt();
        for (n, f) in forced.iter_mut().enumerate().skip(1) {
            *f += amp * t.w.powi(n as i32) + n as f64 * t.w.powi(n as i32 - 1) * damp;
        }
        fastest = fastest.max(t.w);
    }
    let intervals = if fastest > 0.0 {
        (length * fastest / GRID_PHASE).ceil().clamp(1.0, 1e9) as u64
    } else {
        1
    };
    let e_start = seg.eval_start();
    let (g_start, _) = inside(mode, e_start.rel, e_start.v);
    let mut scan = Scan {
        seg,
        mode,
        rate,
        forced,
        gap,
        tol: 2.0 * f64::EPSILON * (seg.t0.abs() + length),
        budget: 64 * intervals + 4096,
        max_depth: MAX_DEPTH,
        piece_s: 0.0,
        piece_rel: e_start.rel,
        piece_v: e_start.v,
        grid_inside: false,
        observer,
        grazings: 0,
        x_extreme: 0.0,
    };
    let mut s0 = 0.0;
    let mut e0 = e_start;
    let mut g0 = g_start.max(0.0);
    let mut exit = None;
    for k in 1..=intervals {
        let s1 = if k == intervals {
            length
        } else {
            length * (k as f64 / intervals as f64)
        };
        let e1 = seg.eval(s1);
        let (g1, _) = inside(mode, e1.rel, e1.v);
        scan.grid_inside = g0 > 0.0 && g1 > 0.0;
        let mut flow = scan.interval(s0, &e0, s1, &e1, 0);
        if flow.is_continue() {
            flow = scan.piece_end(s1, &e1, false);
        }
        if let ControlFlow::Break(ex) = flow {
            exit = Some(ex);
            break;
        }
        s0 = s1;
        e0 = e1;
        g0 = g1;
    }
    stats.grazings += scan.grazings;
    (exit, e0, scan.x_extreme)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Sinusoid;

    /// `exp(A s)` for the 2×2 system matrix `[[0, 1], [−κ, −2ζ]]` by scaling and squaring
    /// of a 30-term Taylor series: an independent reference for the closed forms.
    fn expm(kappa: f64, zeta: f64, s: f64) -> [f64; 4] {
        let a = [0.0, s, -kappa * s, -2.0 * zeta * s];
        let norm = a.iter().map(|x: &f64| x.abs()).fold(0.0, f64::max);
        let sq = if norm > 0.5 {
            (norm / 0.5).log2().ceil() as i32
        } else {
            0
        };
        let b = a.map(|x| x / 2f64.powi(sq));
        let mul = |p: [f64; 4], q: [f64; 4]| {
            [
                p[0] * q[0] + p[1] * q[2],
                p[0] * q[1] + p[1] * q[3],
                p[2] * q[0] + p[3] * q[2],
                p[2] * q[1] + p[3] * q[3],
            ]
        };
        let mut sum = [1.0, 0.0, 0.0, 1.0];
        let mut term = [1.0, 0.0, 0.0, 1.0];
        for n in 1..30 {
            term = mul(term, b).map(|x| x / n as f64);
            for i in 0..4 {
                sum[i] += term[i];
            }
        }
        for _ in 0..sq {
            sum = mul(sum, sum);
        }
        sum
    }

    #[test]
    fn transition_matrix_matches_the_matrix_exponential_in_every_regime() {
        let cases = [
            (0.0, 0.0),                 // gap, undamped
            (0.0, 0.02),                // gap
            (0.0, 10.0),                // gap, heavy damping
            (1.116, 0.0),               // undamped contact
            (1.116, 0.02),              // the paper's double-tooth stiffness
            (0.586, 0.02),              // the paper's single-tooth stiffness
            (0.25, 0.5),                // critical: κ = ζ² exactly
            (0.25 * (1.0 + 1e-9), 0.5), // just under-damped
            (0.25 * (1.0 - 1e-9), 0.5), // just over-damped
            (0.586, 1.0),               // over-damped
            (0.586, 10.0),              // strongly over-damped (γ ≈ ζ)
            (1000.0, 0.02),             // stiff
        ];
        assert_eq!(Modal::new(0.25, 0.5).kind, Kind::Critical);
        for &(kappa, zeta) in &cases {
            let m = Modal::new(kappa, zeta);
            for &s in &[0.0, 1e-9, 1e-3, 0.3, 1.0, 2.5, 6.0] {
                let got = m.transition(s);
                let want = expm(kappa, zeta, s);
                let scale = want.iter().map(|x| x.abs()).fold(1.0, f64::max);
                // The problem's own conditioning: an ulp of the phase ωs.
                let cond = (m.rate * s).max(1.0);
                for i in 0..4 {
                    assert!(
                        (got[i] - want[i]).abs() <= 2e-13 * scale * cond,
                        "κ = {kappa}, ζ = {zeta}, s = {s}: Φ[{i}] = {} vs {}",
                        got[i],
                        want[i]
                    );
                }
                // Liouville: det Φ = e^{−2ζs}.
                let det = got[0] * got[3] - got[1] * got[2];
                assert!(
                    (det - (-2.0 * zeta * s).exp()).abs() <= 1e-13 * scale * scale,
                    "κ = {kappa}, ζ = {zeta}, s = {s}: det {det}"
                );
            }
        }
    }

    #[test]
    fn closed_forms_are_continuous_across_critical_damping() {
        let zeta = 0.7;
        for &s in &[0.1, 1.0, 5.0] {
            let c = Modal::new(zeta * zeta, zeta).transition(s);
            for d in [1e-14, 1e-10, 1e-6] {
                for kappa in [zeta * zeta * (1.0 + d), zeta * zeta * (1.0 - d)] {
                    let p = Modal::new(kappa, zeta).transition(s);
                    for i in 0..4 {
                        // A first-order change in κ only: |∂Φ/∂κ| ≤ 2(s + s² + s³) here
                        // (∂S/∂κ → −s³/6, ∂C/∂κ → −s²/2 at critical damping).
                        let dk = d * zeta * zeta;
                        assert!(
                            (p[i] - c[i]).abs() <= 2.0 * dk * (s + s * s + s * s * s) + 1e-15,
                            "s = {s}, κ = {kappa}: {} vs {}",
                            p[i],
                            c[i]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn small_argument_forms_join_their_closed_forms() {
        for z in [1e-4f64, 0.5, 1.0] {
            // The neighbouring floats on either side of the switches.
            let below = f64::from_bits(z.to_bits() - 1);
            let above = f64::from_bits(z.to_bits() + 1);
            assert!((one_minus_exp_over(below) - one_minus_exp_over(above)).abs() < 1e-15);
            assert!((psi2(below) - psi2(above)).abs() < 1e-15, "ψ at {z}");
            let g = Modal::new(0.0, 0.5);
            let (pb, pa) = (g.transition(below), g.transition(above));
            assert!((pb[1] - pa[1]).abs() < 1e-15 && (pb[3] - pa[3]).abs() < 1e-15);
        }
        assert_eq!(one_minus_exp_over(0.0), 1.0);
        assert_eq!(psi2(0.0), 0.5);
        // ψ against a 40-term series (accurate in f64 up to z ≈ 1) over [0, 1]: a few ulps.
        for k in 0..=100 {
            let z = k as f64 / 100.0;
            let mut term = 0.5;
            let mut sum = 0.5;
            for n in 1..40 {
                term *= -z / (n as f64 + 2.0);
                sum += term;
            }
            assert!(
                (psi2(z) - sum).abs() < 1e-15,
                "ψ({z}) = {} vs {sum}",
                psi2(z)
            );
        }
        // and against a long series at a small argument.
        let z: f64 = 1e-3;
        let series: f64 = (0..10)
            .map(|n| (-z).powi(n) / (1..=(n + 2)).map(f64::from).product::<f64>())
            .sum();
        assert!((psi2(z) - series).abs() < 1e-17);
    }

    fn equation(zeta: f64, fm: f64, forcing: Vec<Sinusoid>, k: f64, omega: f64) -> GearEquation {
        GearEquation {
            omega,
            period: std::f64::consts::TAU / omega,
            two_zeta: 2.0 * zeta,
            fm,
            forcing,
            stiffness: StiffnessLaw::Constant(k),
        }
    }

    /// The closed form satisfies the equation of motion: a = x'' from the formula equals
    /// F − 2ζv − κ f(x), v and a are the derivatives of x and v (finite differences), and the
    /// segment starts at the given state. Includes an exact undamped resonance (secular term).
    #[test]
    fn closed_form_satisfies_the_equation_of_motion() {
        let forcing = |w: f64| {
            vec![
                Sinusoid {
                    amplitude: 0.3,
                    frequency: w,
                    phase: 0.4,
                },
                Sinusoid {
                    amplitude: -0.1,
                    frequency: 3.0 * w,
                    phase: -1.0,
                },
            ]
        };
        let cases = [
            (0.02, 1.116, 0.8, Contact::Drive),
            (0.02, 0.586, 1.3, Contact::Back),
            (0.02, 0.586, 1.3, Contact::Gap),
            (0.0, 1.0, 1.0, Contact::Drive), // exact resonance with the first sinusoid
            (0.0, 0.586, 0.9, Contact::Gap),
            (2.0, 0.586, 0.9, Contact::Drive), // over-damped
            (0.5, 0.25, 0.9, Contact::Back),   // critical
        ];
        for &(zeta, k, w, mode) in &cases {
            let eq = equation(zeta, 0.1, forcing(w), k, w);
            let regime = Regime::new(&eq, if mode == Contact::Gap { 0.0 } else { k });
            if zeta == 0.0 && k == w * w && mode != Contact::Gap {
                assert!(regime.particulars[0].rho != 0.0, "secular term expected");
            }
            let mut terms = vec![Term::default(); eq.forcing.len()];
            let t0 = 3.7;
            let y = [mode_offset(mode) + 0.2, -0.35, 1.0, 0.0];
            let seg = ExactSegment::<4>::start(&regime, mode, &mut terms, t0, t0 + 10.0, y);
            let e0 = seg.eval(0.0);
            assert!((seg.c + e0.rel - y[0]).abs() < 1e-15 && (e0.v - y[1]).abs() < 1e-15);
            let es = seg.eval_start();
            assert_eq!((es.rel, es.v, es.a, es.phi), (e0.rel, e0.v, e0.a, e0.phi));
            let kappa = regime.kappa;
            for &s in &[0.0, 0.5, 2.0, 7.5] {
                let e = seg.eval(s);
                let f_of_x = if mode == Contact::Gap { 0.0 } else { e.rel };
                let rhs = eq.force(t0 + s) - 2.0 * zeta * e.v - kappa * f_of_x;
                assert!(
                    (e.a - rhs).abs() < 1e-13,
                    "{mode:?} ζ = {zeta}: a {} vs {rhs}",
                    e.a
                );
                if s > 0.0 {
                    let h = 1e-3;
                    let d = |f: &dyn Fn(f64) -> f64| {
                        (f(s - 2.0 * h) - 8.0 * f(s - h) + 8.0 * f(s + h) - f(s + 2.0 * h))
                            / (12.0 * h)
                    };
                    let dx = d(&|q| seg.eval(q).rel);
                    let dv = d(&|q| seg.eval(q).v);
                    assert!(
                        (dx - e.v).abs() < 1e-10,
                        "{mode:?} ζ = {zeta}: x' {dx} vs {}",
                        e.v
                    );
                    assert!(
                        (dv - e.a).abs() < 1e-10,
                        "{mode:?} ζ = {zeta}: v' {dv} vs {}",
                        e.a
                    );
                    // The tangent column is the homogeneous solution from (1, 0).
                    let st = seg.state(&e);
                    let phi = Modal::new(kappa, zeta).transition(s);
                    assert_eq!([st[2], st[3]], [phi[0], phi[2]]);
                }
            }
        }
    }

    #[derive(Default)]
    struct Events {
        turning: Vec<(f64, f64)>,
        changes: Vec<(f64, Contact, Contact)>,
    }

    impl Observer<2> for Events {
        fn turning_point(&mut self, t: f64, x: f64) {
            self.turning.push((t, x));
        }
        fn contact_change(&mut self, t: f64, from: Contact, to: Contact) {
            self.changes.push((t, from, to));
        }
    }

    /// A parabola in the gap (ζ = 0, constant force, no forcing: one grid interval per
    /// period) whose top just passes x = 1 between the grid nodes: the crossing pair is found
    /// at the analytic roots and counted as a grazing; a top just below 1 is a turning point
    /// at the analytic extreme and no crossing.
    #[test]
    fn grazing_extreme_between_grid_nodes_is_found() {
        let fm: f64 = -0.1;
        let x0: f64 = 0.5;
        for excess in [1e-10, -1e-10] {
            let x_top = 1.0 + excess;
            let v0 = (2.0 * -fm * (x_top - x0)).sqrt();
            let eq = equation(0.0, fm, Vec::new(), 1.0, 1.0);
            let mut ev = Events::default();
            let out = integrate_exact(&eq, [x0, v0], 1, &RunLimits::default(), &mut ev);
            assert_eq!(out.reason, StopReason::Completed);
            let t_top = v0 / -fm;
            if excess > 0.0 {
                // x = 1 at s = (v0 ∓ √(v0² + 2 fm (1 − x0)))/(−fm).
                let r = (v0 * v0 + 2.0 * fm * (1.0 - x0)).sqrt();
                let t_in = (v0 - r) / -fm;
                assert_eq!(ev.changes.len(), 2, "{:?}", ev.changes);
                assert_eq!(ev.changes[0].1, Contact::Gap);
                assert_eq!(ev.changes[0].2, Contact::Drive);
                assert!(
                    (ev.changes[0].0 - t_in).abs() < 1e-9,
                    "{} vs {t_in}",
                    ev.changes[0].0
                );
                // In contact for ~2√(2·1e-10/0.1): the stiffness bends it back a little sooner.
                let dwell = ev.changes[1].0 - ev.changes[0].0;
                assert!(dwell > 0.0 && dwell <= 2.0 * r / -fm + 1e-9, "{dwell}");
                assert_eq!(out.stats.grazings, 1);
                assert_eq!(out.stats.crossings, 2);
            } else {
                assert!(ev.changes.is_empty());
                assert_eq!(ev.turning.len(), 1);
                assert!((ev.turning[0].0 - t_top).abs() < 1e-12);
                assert!((ev.turning[0].1 - x_top).abs() < 1e-15);
            }
        }
    }

    /// The gap crossed within one grid interval from a state a rounding error outside −1
    /// (as after a back-side exit): the exit is at +1, not at the boundary just left.
    #[test]
    fn gap_crossed_within_one_grid_interval_exits_at_the_far_boundary() {
        let eq = equation(0.0, 0.0, Vec::new(), 1.0, 1.0);
        let v0 = 40.0;
        let mut ev = Events::default();
        let x0 = -1.0 - 1e-15;
        integrate_exact(&eq, [x0, v0], 1, &RunLimits::default(), &mut ev);
        assert_eq!(ev.changes[0].1, Contact::Gap);
        assert_eq!(ev.changes[0].2, Contact::Drive, "{:?}", ev.changes);
        assert!((ev.changes[0].0 - (1.0 - x0) / v0).abs() < 1e-15);
    }

    /// |x| passing the bound between segment ends (x = 1 + 10 sin s in drive-side contact,
    /// back at 1 when the segment ends) ends the run as unbounded.
    #[test]
    fn the_x_bound_applies_inside_a_segment() {
        let eq = equation(0.0, 0.0, Vec::new(), 1.0, 0.5);
        let limits = RunLimits {
            x_bound: 5.0,
            ..RunLimits::default()
        };
        let out = integrate_exact(&eq, [1.0, 10.0], 1, &limits, &mut Events::default());
        assert_eq!(out.reason, StopReason::Unbounded);
        assert_eq!(out.stats.segments, 1);
        let out = integrate_exact(
            &eq,
            [1.0, 10.0],
            1,
            &RunLimits::default(),
            &mut Events::default(),
        );
        assert_eq!(out.reason, StopReason::Completed);
    }

    /// v dips below zero for a moment inside one grid interval (a local maximum and minimum
    /// of x 3e-4 apart, with v > 0 at every grid node): both turning points are found, at the
    /// analytic roots of v.
    #[test]
    fn two_close_turning_points_inside_one_grid_interval_are_found() {
        // Gap, ζ = 0: v = v0 + fm s + (a/w)(1 − cos ws) with fm = −a/2: v is least at
        // ws = π/6; v0 puts that minimum at −ε.
        let (a, w, eps) = (1.0f64, 1.0f64, 1e-8f64);
        let fm = -0.5 * a;
        let sm = std::f64::consts::FRAC_PI_6 / w;
        let v_no_v0 = |s: f64| fm * s + (a / w) * (1.0 - (w * s).cos());
        let v0 = -eps - v_no_v0(sm);
        // Forcing a sin(wτ − π/2 + π/2)… written as a sin(wτ): the particular solution is
        // −(a/w²) sin(wτ), so F = fm + a sin(wτ) gives v = v0 + fm s + (a/w)(1 − cos ws).
        let eq = equation(
            0.0,
            fm,
            vec![Sinusoid {
                amplitude: a,
                frequency: w,
                phase: 0.0,
            }],
            1.0,
            w,
        );
        let mut ev = Events::default();
        let out = integrate_exact(&eq, [0.0, v0], 1, &RunLimits::default(), &mut ev);
        assert_eq!(out.reason, StopReason::Completed);
        let v = |s: f64| v0 + v_no_v0(s);
        let root = |mut lo: f64, mut hi: f64| {
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if (v(m) > 0.0) == (v(lo) > 0.0) {
                    lo = m
                } else {
                    hi = m
                }
            }
            lo
        };
        let r1 = root(sm - 0.01, sm);
        let r2 = root(sm, sm + 0.01);
        assert!(r2 - r1 < 4e-4 && r2 - r1 > 2e-4);
        let near: Vec<_> = ev
            .turning
            .iter()
            .filter(|(t, _)| (t - sm).abs() < 0.01)
            .collect();
        assert_eq!(near.len(), 2, "{:?}", ev.turning);
        assert!((near[0].0 - r1).abs() < 1e-10, "{} vs {r1}", near[0].0);
        assert!((near[1].0 - r2).abs() < 1e-10, "{} vs {r2}", near[1].0);
    }
}
