//! SVG figures of simulation, sweep and impact-map results.
//!
//! Pure functions from plain data (slices, strings) to an SVG document as a `String`; they know
//! nothing of the jobs or the HTTP layer, which adapt their results to the input structs here.
//!
//! - [`simulation_svg`]: the four standard panels of one trajectory — time series `x(τ)`, phase
//!   portrait `(x, x')` with the Poincaré points marked, Poincaré map, amplitude spectrum with
//!   the frequency axis in multiples of the mesh frequency (`ω/Ω`).
//! - [`bifurcation_svg`]: the Poincaré `x` values of a sweep against the swept parameter,
//!   coloured by impact state, with a legend.
//! - [`impact_map_svg`]: a coloured grid of initial states with a legend (impact states or
//!   attractor ids).
//!
//! Rendering uses plotters' SVG backend built without any font feature: plotters then lays text
//! out with its built-in size estimate and writes `<text>` elements (`font-family="sans-serif"`),
//! so no font file, no system font and no font-kit are needed; the viewer renders the text.
//!
//! Guarantees, relied on by the tests:
//! - output is deterministic and well-formed XML, with an `<svg xmlns=…>` root;
//! - nothing panics: empty input, mismatched lengths, all-equal values, zero points and
//!   non-finite values all give a valid figure (non-finite values are simply not plotted);
//! - every plotted Poincaré / bifurcation point is exactly one `<circle>`, and nothing else in a
//!   figure is a circle, so the circles can be counted: `simulation_svg` draws each Poincaré
//!   point twice (marked on the phase portrait and on the Poincaré map), `bifurcation_svg` once;
//! - legend entries are `<text>` elements that start with the entry's name.

pub mod attractors;
mod bifurcation;
mod impact_map;
pub mod parameter_map;
mod simulation;
#[cfg(test)]
mod tests;

pub use bifurcation::{bifurcation_svg, BifurcationColumn};
pub use impact_map::impact_map_svg;
pub use simulation::{simulation_svg, SimulationFigure};

use plotters::coord::Shift;
use plotters::prelude::*;

/// The impact states of docs/model.md §3, in legend order.
pub const IMPACT_STATES: [&str; 4] = [
    "no-impact",
    "single-sided",
    "double-sided",
    "no-drive-contact",
];

/// Font family written into every `<text>` element.
const FONT: &str = "sans-serif";

/// Largest magnitude that is plotted; larger (and non-finite) values are left out so that the
/// axis ranges stay finite.
const MAX_PLOTTED: f64 = 1e100;

const GRID: RGBColor = RGBColor(225, 225, 225);
const OTHER: RGBColor = RGBColor(127, 127, 127);
/// A qualitative palette (Tableau 10) for legend entries that are not impact states.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(31, 31, 31),
];

/// The fixed colour of an impact state, `None` for any other name.
fn state_colour(state: &str) -> Option<RGBColor> {
    match state {
        "no-impact" => Some(RGBColor(31, 119, 180)),   // blue
        "single-sided" => Some(RGBColor(44, 160, 44)), // green
        "double-sided" => Some(RGBColor(214, 39, 40)), // red
        "no-drive-contact" => Some(RGBColor(148, 103, 189)), // purple
        _ => None,
    }
}

/// Colour of a legend entry: its impact-state colour, else a palette colour by position.
fn entry_colour(name: &str, index: usize) -> RGBColor {
    state_colour(name).unwrap_or(PALETTE[index % PALETTE.len()])
}

/// The paper's symbol for a sweep parameter name of the API (the name itself when unknown).
pub fn parameter_symbol(parameter: &str) -> &str {
    match parameter {
        "omega" => "Ω",
        "zeta" => "ζ",
        "fm" => "fm",
        "fah" => "fah",
        "phi" => "φ",
        "a" => "a",
        "b" => "b",
        "contact_ratio" => "ε",
        "stiffness_phase" => "θ₀",
        other => other,
    }
}

fn width(r: std::ops::Range<f64>) -> f64 {
    r.end - r.start
}

fn plottable(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_PLOTTED
}

/// An axis range covering `values` (the plottable ones), with a small margin; never empty,
/// never degenerate: no values gives `[-1, 1]`, all-equal values a unit-wide band around them.
fn axis_range(values: impl IntoIterator<Item = f64>, margin: f64) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| plottable(*v)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return -1.0..1.0;
    }
    let width = hi - lo;
    if width <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = if lo == 0.0 {
            1.0
        } else {
            0.5 * lo.abs().max(1e-12)
        };
        return (lo - pad)..(hi + pad);
    }
    (lo - margin * width)..(hi + margin * width)
}

/// A tick label for `v` on an axis `width` wide: as few decimals as the axis needs, trailing
/// zeros trimmed, no `-0`; scientific notation for very large or very small magnitudes.
fn tick_label(v: f64, width: f64) -> String {
    let width = if width > 0.0 && width.is_finite() {
        width
    } else {
        1.0
    };
    if v.abs() < width * 1e-9 {
        return "0".to_string();
    }
    if v.abs() >= 1e6 || width < 1e-6 {
        let s = format!("{:.3e}", v);
        // 1.500e3 -> 1.5e3
        return match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        };
    }
    let decimals = (3.0 - width.log10().floor()).clamp(0.0, 12.0) as usize;
    let s = format!("{:.*}", decimals, v);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

/// Draws a figure into an SVG string; if plotters reports an error (it should not: every range
/// is finite and every area has a fixed size), a minimal valid SVG with the message instead.
fn render<F>(size: (u32, u32), draw: F) -> String
where
    F: FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), Box<dyn std::error::Error>>,
{
    let mut buf = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        let r = draw(&root).and_then(|_| root.present().map_err(|e| e.to_string().into()));
        drop(root);
        r
    };
    match result {
        Ok(()) => buf,
        Err(e) => fallback_svg(size, &e.to_string()),
    }
}

fn fallback_svg(size: (u32, u32), message: &str) -> String {
    let mut escaped = String::new();
    for c in message.chars() {
        match c {
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '&' => escaped.push_str("&amp;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => {}
            c => escaped.push(c),
        }
    }
    format!(
        "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\">\n\
         <text x=\"10\" y=\"20\" font-family=\"{FONT}\" font-size=\"14\">figure could not be drawn: {escaped}</text>\n</svg>\n",
        w = size.0,
        h = size.1
    )
}

/// A legend in its own area (beside the plot, so it never hides points): a heading, then one
/// filled square and one `<text>` per entry. Entries that do not fit are summarised in one line.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    heading: &str,
    entries: &[(String, RGBColor)],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let text = TextStyle::from((FONT, 15).into_font()).color(&BLACK);
    let bold = TextStyle::from((FONT, 16).into_font().style(FontStyle::Bold)).color(&BLACK);
    let (_, height) = area.dim_in_pixel();
    let top = 50i32;
    let row = 22i32;
    area.draw(&Text::new(heading.to_string(), (10, top - 26), bold))
        .map_err(|e| e.to_string())?;
    let fit = ((height as i32 - top - row) / row).max(1) as usize;
    for (k, (name, colour)) in entries.iter().enumerate() {
        let y = top + row * k as i32;
        if k + 1 == fit && entries.len() > fit {
            let more = format!("… {} more", entries.len() - k);
            area.draw(&Text::new(more, (10, y), text.clone()))
                .map_err(|e| e.to_string())?;
            break;
        }
        area.draw(&Rectangle::new([(10, y), (24, y + 14)], colour.filled()))
            .map_err(|e| e.to_string())?;
        area.draw(&Text::new(name.clone(), (32, y), text.clone()))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
