//! The mesh stiffness of a gear pair over one mesh period, with its fits.

use super::{axes, axis_range, chart_on, framed_figure, plottable, BLUE, OKABE_ITO, VERMILLION};
use plotters::prelude::*;

/// What [`mesh_stiffness_svg`] draws. Stiffnesses are relative to the mean `k_m`.
pub struct MeshStiffnessFigure<'a> {
    /// Mesh phase θ of the samples, fraction of a mesh period.
    pub theta: &'a [f64],
    /// k(θ)/k_m from the tooth deformations.
    pub stiffness: &'a [f64],
    /// The rectangular fit at the same θ.
    pub rectangular_fit: &'a [f64],
    /// The Fourier fit at the same θ.
    pub fourier_fit: &'a [f64],
    /// End of the double-tooth zone, ε − 1 (the zone is `0 ≤ θ < ε − 1`).
    pub double_zone_end: f64,
    pub title: &'a str,
    /// The gear pair and the fits' errors, at the bottom.
    pub caption: &'a str,
}

const PLOT_HEIGHT: u32 = 560;
/// Fills of the zones: light tints (the curves stay readable on them).
const DOUBLE_ZONE: RGBColor = RGBColor(0xD6, 0xEC, 0xF9);
const SINGLE_ZONE: RGBColor = RGBColor(0xFB, 0xEC, 0xC6);
const CURVE: RGBColor = BLUE;
const RECTANGULAR: RGBColor = VERMILLION;
const FOURIER: RGBColor = OKABE_ITO[2];

/// k(θ)/k_m over one mesh period (`<polyline>`), the double-tooth zone `[0, ε − 1)` and the
/// single-tooth zone `[ε − 1, 1)` shaded behind it, and the rectangular and Fourier fits; a
/// legend ("curves and zones") names all five.
pub fn mesh_stiffness_svg(f: &MeshStiffnessFigure) -> String {
    let entries = [
        ("k(θ)/k_m, tooth deformation".to_string(), CURVE),
        ("rectangular fit".to_string(), RECTANGULAR),
        ("Fourier fit".to_string(), FOURIER),
        ("double-tooth zone".to_string(), DOUBLE_ZONE),
        ("single-tooth zone".to_string(), SINGLE_ZONE),
    ];
    let series = |values: &[f64]| -> Vec<(f64, f64)> {
        f.theta
            .iter()
            .zip(values)
            .map(|(&t, &k)| (t, k))
            .filter(|&(t, k)| plottable(t) && plottable(k))
            .collect()
    };
    let curve = series(f.stiffness);
    let rectangular = series(f.rectangular_fit);
    let fourier = series(f.fourier_fit);
    framed_figure(
        PLOT_HEIGHT,
        f.title,
        Some(("curves and zones", &entries)),
        f.caption,
        |plot, fonts| {
            let yr = axis_range(
                curve
                    .iter()
                    .chain(&rectangular)
                    .chain(&fourier)
                    .map(|p| p.1),
                0.08,
            );
            let mut chart = chart_on(plot, fonts, None, 0.0..1.0, yr.clone())?;
            let end = if plottable(f.double_zone_end) {
                f.double_zone_end.clamp(0.0, 1.0)
            } else {
                0.0
            };
            chart.draw_series([
                Rectangle::new([(0.0, yr.start), (end, yr.end)], DOUBLE_ZONE.filled()),
                Rectangle::new([(end, yr.start), (1.0, yr.end)], SINGLE_ZONE.filled()),
            ])?;
            axes(&mut chart, fonts, "mesh phase θ", "k / k_m", false, None)?;
            chart.draw_series(LineSeries::new(rectangular, RECTANGULAR.stroke_width(2)))?;
            chart.draw_series(LineSeries::new(fourier, FOURIER.stroke_width(2)))?;
            chart.draw_series(LineSeries::new(curve, CURVE.stroke_width(3)))?;
            Ok(())
        },
    )
}
