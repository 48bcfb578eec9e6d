//! The four standard panels of one simulation.

use super::{
    axes, axis_range, chart_on, framed_figure, plottable, tick_label, Chart, BLUE, OTHER,
    VERMILLION,
};
use plotters::prelude::*;

/// How the spectrum panel's amplitude axis is scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpectrumScale {
    #[default]
    Linear,
    /// log10 of the amplitude, down to six decades below the largest line.
    Log,
}

/// What [`simulation_svg`] draws. Slices of unequal length are paired up to the shorter one.
pub struct SimulationFigure<'a> {
    /// Dimensionless time of the time-series samples.
    pub tau: &'a [f64],
    /// `x(τ)` at the samples.
    pub x: &'a [f64],
    /// `x'(τ)` at the samples.
    pub v: &'a [f64],
    /// Poincaré points `[x, x']`, one per recorded period.
    pub poincare: &'a [[f64; 2]],
    /// Spectrum frequencies in multiples of Ω.
    pub frequency: &'a [f64],
    /// Amplitude at each frequency.
    pub amplitude: &'a [f64],
    /// Figure title (e.g. the motion and impact state).
    pub title: &'a str,
    /// The model's parameters, at the bottom.
    pub caption: &'a str,
    pub spectrum_scale: SpectrumScale,
}

const PLOT_HEIGHT: u32 = 820;
const LINE: RGBColor = BLUE;
const POINT: RGBColor = VERMILLION;
const BACKLASH: RGBColor = OTHER;
/// Decades shown below the largest line on a log spectrum.
const LOG_DECADES: f64 = 6.0;

/// The four panels in a 2×2 grid, lettered: (a) time series `x(τ)`; (b) phase portrait
/// `(x, x')` with the Poincaré points marked; (c) Poincaré map; (d) amplitude spectrum against
/// `ω/Ω` without the mean (the line at ω = 0; its value, the mean of the time series, is in the
/// panel's caption), shown up to the last whole multiple of Ω with a line above 0.1 % of the
/// peak (at least 2Ω), on a linear or log10 amplitude axis.
///
/// The backlash boundaries `x = ±1` are drawn as thin grey lines where they fall inside a
/// panel. Each Poincaré point is one `<circle>` on the phase portrait and one on the Poincaré
/// map, so the figure has `2 × poincare.len()` circles (finite points only).
pub fn simulation_svg(f: &SimulationFigure) -> String {
    let entries = [
        ("trajectory".to_string(), LINE),
        ("Poincaré points (τ = nT)".to_string(), POINT),
        ("backlash ends x = ±1".to_string(), BACKLASH),
    ];
    framed_figure(
        PLOT_HEIGHT,
        f.title,
        Some(("marks", &entries)),
        f.caption,
        |plot, fonts| {
            let panels = plot.split_evenly((2, 2));
            let series: Vec<(f64, f64)> = f
                .tau
                .iter()
                .zip(f.x)
                .map(|(&t, &x)| (t, x))
                .filter(|&(t, x)| plottable(t) && plottable(x))
                .collect();
            let phase: Vec<(f64, f64)> =
                f.x.iter()
                    .zip(f.v)
                    .map(|(&x, &v)| (x, v))
                    .filter(|&(x, v)| plottable(x) && plottable(v))
                    .collect();
            let poincare: Vec<(f64, f64)> = f
                .poincare
                .iter()
                .map(|p| (p[0], p[1]))
                .filter(|&(x, v)| plottable(x) && plottable(v))
                .collect();
            let spectrum: Vec<(f64, f64)> = f
                .frequency
                .iter()
                .zip(f.amplitude)
                .map(|(&w, &a)| (w, a))
                // ω = 0 is the mean: left out, it would dwarf every line.
                .filter(|&(w, a)| plottable(w) && plottable(a) && w > 0.0)
                .collect();

            // Time series.
            {
                let xr = axis_range(series.iter().map(|p| p.0), 0.0);
                let yr = axis_range(series.iter().map(|p| p.1), 0.05);
                let mut chart =
                    chart_on(&panels[0], fonts, Some("(a) time series"), xr, yr.clone())?;
                axes(&mut chart, fonts, "τ", "x", true, None)?;
                backlash_lines(&mut chart, yr, true)?;
                chart.draw_series(LineSeries::new(
                    series.iter().copied(),
                    LINE.stroke_width(1),
                ))?;
            }
            // Phase portrait with the Poincaré points marked.
            {
                let xr = axis_range(phase.iter().chain(&poincare).map(|p| p.0), 0.05);
                let yr = axis_range(phase.iter().chain(&poincare).map(|p| p.1), 0.05);
                let mut chart = chart_on(
                    &panels[1],
                    fonts,
                    Some("(b) phase portrait"),
                    xr.clone(),
                    yr,
                )?;
                axes(&mut chart, fonts, "x", "x'", true, None)?;
                backlash_lines(&mut chart, xr, false)?;
                chart.draw_series(LineSeries::new(phase.iter().copied(), LINE.stroke_width(1)))?;
                chart.draw_series(poincare.iter().map(|&p| Circle::new(p, 3, POINT.filled())))?;
            }
            // Poincaré map.
            {
                let xr = axis_range(poincare.iter().map(|p| p.0), 0.05);
                let yr = axis_range(poincare.iter().map(|p| p.1), 0.05);
                let mut chart = chart_on(
                    &panels[2],
                    fonts,
                    Some("(c) Poincaré map, τ = nT"),
                    xr.clone(),
                    yr,
                )?;
                axes(&mut chart, fonts, "x", "x'", true, None)?;
                backlash_lines(&mut chart, xr, false)?;
                chart.draw_series(poincare.iter().map(|&p| Circle::new(p, 3, POINT.filled())))?;
            }
            // Amplitude spectrum without the mean, up to the last whole multiple of Ω that
            // holds a line.
            {
                let limit = spectrum_limit(&spectrum);
                let spectrum: Vec<(f64, f64)> =
                    spectrum.into_iter().filter(|p| p.0 <= limit).collect();
                let mean = {
                    let xs: Vec<f64> = f.x.iter().copied().filter(|v| plottable(*v)).collect();
                    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
                };
                let caption = match mean {
                    Some(m) => format!("(d) spectrum, mean {}", tick_label(m, m.abs().max(1e-3))),
                    None => "(d) spectrum".to_string(),
                };
                let xr = axis_range(spectrum.iter().map(|p| p.0), 0.0);
                match f.spectrum_scale {
                    SpectrumScale::Linear => {
                        let top = axis_range(spectrum.iter().map(|p| p.1), 0.0).end;
                        let yr = 0.0..if top > 0.0 { top * 1.05 } else { 1.0 };
                        let mut chart = chart_on(&panels[3], fonts, Some(&caption), xr, yr)?;
                        axes(&mut chart, fonts, "ω/Ω", "amplitude of x", true, None)?;
                        chart.draw_series(LineSeries::new(spectrum, LINE.stroke_width(1)))?;
                    }
                    SpectrumScale::Log => {
                        let peak = spectrum.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
                        let top = if peak > 0.0 { peak.log10().ceil() } else { 0.0 };
                        let floor = top - LOG_DECADES;
                        let logged: Vec<(f64, f64)> = spectrum
                            .iter()
                            .map(|&(w, a)| (w, if a > 0.0 { a.log10().max(floor) } else { floor }))
                            .collect();
                        let mut chart =
                            chart_on(&panels[3], fonts, Some(&caption), xr, floor..top)?;
                        let power = |v: &f64| power_label(*v);
                        axes(
                            &mut chart,
                            fonts,
                            "ω/Ω",
                            "amplitude of x",
                            true,
                            Some(&power),
                        )?;
                        chart.draw_series(LineSeries::new(logged, LINE.stroke_width(1)))?;
                    }
                }
            }
            Ok(())
        },
    )
}

/// The highest frequency shown: the last frequency whose amplitude reaches 0.1 % of the
/// largest, rounded up to a whole multiple of Ω (at least 2Ω); everything above is noise or
/// numerical floor and would squeeze the lines at `n/p` into the left edge.
fn spectrum_limit(spectrum: &[(f64, f64)]) -> f64 {
    let peak = spectrum.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let last = spectrum
        .iter()
        .filter(|p| p.1.abs() >= 1e-3 * peak && peak > 0.0)
        .map(|p| p.0)
        .fold(f64::NEG_INFINITY, f64::max);
    if last.is_finite() {
        (last * (1.0 + 1e-9)).ceil().max(2.0)
    } else {
        f64::INFINITY
    }
}

/// A tick of a log10 axis: `1e-3` on whole decades, the value itself between them.
fn power_label(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("1e{}", v.round() as i64)
    } else {
        tick_label(10f64.powf(v), 10f64.powf(v))
    }
}

/// Thin lines at `x = ±1` (the ends of the backlash) where inside `range`: horizontal on a
/// time series (`horizontal`), vertical on an `(x, x')` panel.
fn backlash_lines(
    chart: &mut Chart,
    range: std::ops::Range<f64>,
    horizontal: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let (xs, ys) = (chart.x_range(), chart.y_range());
    for edge in [-1.0, 1.0] {
        if edge > range.start && edge < range.end {
            let ends = if horizontal {
                [(xs.start, edge), (xs.end, edge)]
            } else {
                [(edge, ys.start), (edge, ys.end)]
            };
            chart.draw_series(std::iter::once(PathElement::new(
                ends.to_vec(),
                BACKLASH.stroke_width(1),
            )))?;
        }
    }
    Ok(())
}
