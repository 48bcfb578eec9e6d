//! The figures parse as XML, plot one element per input point and carry their labels.

use super::*;
use plotters::style::RGBColor;

/// One element of a parsed figure: tag name, `fill` attribute and text content.
struct El {
    tag: String,
    fill: Option<String>,
    text: String,
}

/// Parses `svg` (panics with the document if it is not well-formed XML), checks the root and
/// keeps every element.
fn parse(svg: &str) -> Vec<El> {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not XML ({e}):\n{svg}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    doc.descendants()
        .filter(|n| n.is_element())
        .map(|n| El {
            tag: n.tag_name().name().to_string(),
            fill: n.attribute("fill").map(str::to_string),
            text: n.text().unwrap_or("").trim().to_string(),
        })
        .collect()
}

/// The impact map with the legend headed as the API heads it.
fn imap(
    x_range: [f64; 2],
    v_range: [f64; 2],
    nx: usize,
    ny: usize,
    cells: &[usize],
    legend: &[&str],
    title: &str,
) -> String {
    let states = !legend.is_empty() && legend.iter().all(|s| state_colour(s).is_some());
    impact_map_svg(&ImpactMapFigure {
        x_range,
        v_range,
        nx,
        ny,
        cells,
        legend,
        heading: if states { "impact state" } else { "attractor" },
        title,
        caption: "",
    })
}

fn count(doc: &[El], tag: &str) -> usize {
    doc.iter().filter(|n| n.tag == tag).count()
}

fn count_fill(doc: &[El], tag: &str, fill: &str) -> usize {
    doc.iter()
        .filter(|n| n.tag == tag && n.fill.as_deref() == Some(fill))
        .count()
}

fn texts(doc: &[El]) -> Vec<String> {
    doc.iter()
        .filter(|n| n.tag == "text")
        .map(|n| n.text.clone())
        .collect()
}

fn has_text(doc: &[El], s: &str) -> bool {
    texts(doc).iter().any(|t| t == s)
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

fn state_hex(state: &str) -> String {
    hex(state_colour(state).unwrap())
}

/// A period-2-like trajectory sampled over a few periods.
fn trajectory(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let tau: Vec<f64> = (0..n).map(|k| k as f64 * 0.1).collect();
    let x = tau.iter().map(|t| 1.2 + 0.8 * (0.7 * t).sin()).collect();
    let v = tau.iter().map(|t| 0.56 * (0.7 * t).cos()).collect();
    (tau, x, v)
}

#[test]
fn simulation_plots_each_poincare_point_twice_and_labels_the_axes() {
    let (tau, x, v) = trajectory(500);
    let poincare = [
        [1.2, 0.56],
        [0.9, -0.3],
        [1.2, 0.56],
        [1.5, 0.1],
        [0.4, 0.0],
    ];
    let frequency: Vec<f64> = (0..64).map(|k| k as f64 / 8.0).collect();
    let amplitude: Vec<f64> = frequency
        .iter()
        .map(|f| if *f == 1.0 { 0.8 } else { 0.01 })
        .collect();
    let svg = simulation_svg(&SimulationFigure {
        tau: &tau,
        x: &x,
        v: &v,
        poincare: &poincare,
        frequency: &frequency,
        amplitude: &amplitude,
        title: "periodic (period 2), single-sided",
        caption: "",
        spectrum_scale: SpectrumScale::Linear,
    });
    let doc = parse(&svg);
    // Marked on the phase portrait and plotted on the Poincaré map.
    assert_eq!(count(&doc, "circle"), 2 * poincare.len());
    for label in ["τ", "x", "x'", "ω/Ω", "periodic (period 2), single-sided"] {
        assert!(
            has_text(&doc, label),
            "no text {label:?} in {:?}",
            texts(&doc)
        );
    }
    // Panel letters in order, each starting its panel's caption.
    for (letter, caption) in [
        ("(a)", "(a) time series"),
        ("(b)", "(b) phase portrait"),
        ("(c)", "(c) Poincaré map, τ = nT"),
    ] {
        assert!(has_text(&doc, caption), "no caption {caption:?}");
        assert_eq!(
            texts(&doc).iter().filter(|t| t.starts_with(letter)).count(),
            1
        );
    }
    assert!(texts(&doc).iter().any(|t| t.starts_with("(d) spectrum")));
    // The spectrum axis stops at 2Ω: nothing above 0.1 % of the peak lies beyond it.
    assert!(
        has_text(&doc, "2") && !has_text(&doc, "7.5") && !has_text(&doc, "5"),
        "{:?}",
        texts(&doc)
    );
    // Time series, phase portrait and spectrum are lines.
    assert!(count(&doc, "polyline") >= 3);
}

#[test]
fn simulation_survives_empty_degenerate_and_mismatched_input() {
    let empty: [f64; 0] = [];
    // (tau, x, v, poincare, circles expected)
    type Case = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<[f64; 2]>, usize);
    let cases: Vec<Case> = vec![
        (vec![], vec![], vec![], vec![], 0),
        (vec![0.0], vec![1.0], vec![0.0], vec![[1.0, 0.0]], 2),
        (
            vec![2.0; 10],
            vec![3.0; 10],
            vec![0.0; 10],
            vec![[3.0, 0.0]; 7],
            14,
        ),
        (vec![0.0, 1.0, 2.0], vec![0.5], vec![], vec![[0.0, 0.0]], 2),
        // Non-finite values are not plotted (and do not spoil the ranges).
        (
            vec![0.0, f64::NAN, 2.0],
            vec![f64::INFINITY, 1.0, 1.5],
            vec![0.0; 3],
            vec![[f64::NAN, 0.0], [1.0, 2.0], [1e300, 0.0]],
            2,
        ),
    ];
    for (tau, x, v, poincare, circles) in cases {
        let svg = simulation_svg(&SimulationFigure {
            tau: &tau,
            x: &x,
            v: &v,
            poincare: &poincare,
            frequency: &empty,
            amplitude: &empty,
            title: "",
            caption: "",
            spectrum_scale: SpectrumScale::Linear,
        });
        let doc = parse(&svg);
        assert_eq!(count(&doc, "circle"), circles, "{poincare:?}");
        assert!(has_text(&doc, "ω/Ω"));
    }
}

#[test]
fn titles_are_escaped() {
    let svg = simulation_svg(&SimulationFigure {
        tau: &[],
        x: &[],
        v: &[],
        poincare: &[],
        frequency: &[],
        amplitude: &[],
        title: "a < b & \"c\" > 'd'",
        caption: "",
        spectrum_scale: SpectrumScale::Linear,
    });
    assert!(has_text(&parse(&svg), "a < b & \"c\" > 'd'"));
    let svg = imap([0.0, 1.0], [0.0, 1.0], 1, 1, &[0], &["<x&y>"], "<&>");
    let doc = parse(&svg);
    assert!(has_text(&doc, "<&>"));
    assert!(has_text(&doc, "<x&y> (1)"));
}

#[test]
fn bifurcation_plots_one_circle_per_point_coloured_by_impact_with_a_legend() {
    let a = [1.1, 1.3];
    let b = [0.8, 0.9, 1.0, 1.2];
    let c = [-1.5, 1.4, 0.2];
    let columns = [
        BifurcationColumn {
            value: 0.5,
            impact: "no-impact",
            x: &a,
        },
        BifurcationColumn {
            value: 0.6,
            impact: "single-sided",
            x: &b,
        },
        BifurcationColumn {
            value: 0.7,
            impact: "double-sided",
            x: &c,
        },
        BifurcationColumn {
            value: 0.8,
            impact: "single-sided",
            x: &[],
        },
        BifurcationColumn {
            value: 0.9,
            impact: "single-sided",
            x: &a,
        },
    ];
    let doc = parse(&bifurcation_svg("omega", &columns, ""));
    assert_eq!(count(&doc, "circle"), a.len() + b.len() + c.len() + a.len());
    assert_eq!(count_fill(&doc, "circle", &state_hex("no-impact")), 2);
    assert_eq!(count_fill(&doc, "circle", &state_hex("single-sided")), 6);
    assert_eq!(count_fill(&doc, "circle", &state_hex("double-sided")), 3);
    assert_eq!(
        count_fill(&doc, "circle", &state_hex("no-drive-contact")),
        0
    );
    // Every state is in the legend, with its colour swatch, even when absent from the data.
    for state in IMPACT_STATES {
        assert!(has_text(&doc, state), "legend lacks {state}");
        assert!(
            count_fill(&doc, "rect", &state_hex(state)) >= 1,
            "no swatch for {state}"
        );
    }
    assert!(has_text(&doc, "Ω"), "x axis label");
    assert!(has_text(&doc, "x(nT)"), "y axis label");
}

#[test]
fn bifurcation_axis_uses_the_papers_notation() {
    for (parameter, symbol) in [
        ("zeta", "ζ"),
        ("contact_ratio", "ε"),
        ("stiffness_phase", "θ₀"),
        ("phi", "φ"),
        ("fah", "fah"),
    ] {
        let doc = parse(&bifurcation_svg(
            parameter,
            &[BifurcationColumn {
                value: 0.1,
                impact: "no-impact",
                x: &[1.0],
            }],
            "",
        ));
        assert!(has_text(&doc, symbol), "{parameter} -> {symbol}");
    }
}

#[test]
fn bifurcation_survives_degenerate_input_and_lists_unknown_states() {
    let doc = parse(&bifurcation_svg("omega", &[], ""));
    assert_eq!(count(&doc, "circle"), 0);
    for state in IMPACT_STATES {
        assert!(has_text(&doc, state));
    }
    // One parameter value, all-equal x values.
    let same = [1.0; 64];
    let doc = parse(&bifurcation_svg(
        "omega",
        &[BifurcationColumn {
            value: 0.7,
            impact: "single-sided",
            x: &same,
        }],
        "",
    ));
    assert_eq!(count(&doc, "circle"), 64);
    // All parameter values equal and zero.
    let cols = [
        BifurcationColumn {
            value: 0.0,
            impact: "unbounded",
            x: &[0.0],
        },
        BifurcationColumn {
            value: 0.0,
            impact: "unbounded",
            x: &[0.0, f64::NAN],
        },
        BifurcationColumn {
            value: f64::NAN,
            impact: "no-impact",
            x: &[0.0],
        },
    ];
    // Extreme but plottable magnitudes, and tiny ranges.
    let huge = [1e100, -1e100, 3.0];
    let tiny = [1.0, 1.0 + 1e-15];
    let extreme = [
        BifurcationColumn {
            value: 1e-300,
            impact: "no-impact",
            x: &huge,
        },
        BifurcationColumn {
            value: 2e-300,
            impact: "no-impact",
            x: &tiny,
        },
    ];
    assert_eq!(
        count(&parse(&bifurcation_svg("omega", &extreme, "")), "circle"),
        5
    );
    let doc = parse(&bifurcation_svg("unknown_parameter", &cols, ""));
    assert_eq!(count(&doc, "circle"), 2);
    assert_eq!(count_fill(&doc, "circle", &state_hex("unbounded")), 2);
    assert!(has_text(&doc, "unbounded"));
    assert!(has_text(&doc, "unknown_parameter"));
}

#[test]
fn impact_map_colours_each_cell_and_lists_each_state_with_its_count() {
    let legend = IMPACT_STATES;
    // 4 × 3 grid, row-major (rows are x'0 values); rows 0 and 2 have runs, row 1 alternates.
    let cells = [0, 0, 1, 1, 2, 3, 2, 3, 1, 1, 1, 1];
    let doc = parse(&imap(
        [-2.0, 2.0],
        [-2.0, 1.0],
        4,
        3,
        &cells,
        &legend,
        "Impact states",
    ));
    // Runs of equal cells in a row are one rect, plus one legend swatch per state.
    assert_eq!(count_fill(&doc, "rect", &state_hex("no-impact")), 1 + 1);
    assert_eq!(count_fill(&doc, "rect", &state_hex("single-sided")), 2 + 1);
    assert_eq!(count_fill(&doc, "rect", &state_hex("double-sided")), 2 + 1);
    assert_eq!(
        count_fill(&doc, "rect", &state_hex("no-drive-contact")),
        2 + 1
    );
    for (state, n) in [
        ("no-impact", 2),
        ("single-sided", 6),
        ("double-sided", 2),
        ("no-drive-contact", 2),
    ] {
        assert!(
            has_text(&doc, &format!("{state} ({n})")),
            "{:?}",
            texts(&doc)
        );
    }
    assert!(has_text(&doc, "impact state"));
    assert!(has_text(&doc, "x₀") && has_text(&doc, "x'₀"), "axis labels");
    assert!(has_text(&doc, "Impact states"));
}

#[test]
fn impact_map_of_attractors_and_degenerate_grids() {
    let legend = ["A1 period 1", "A2 period 3", "sink"];
    let cells = [0, 1, 2, 7, 0, 1];
    let doc = parse(&imap(
        [0.0, 1.0],
        [0.0, 1.0],
        3,
        2,
        &cells,
        &legend,
        "Basins",
    ));
    assert!(has_text(&doc, "attractor"));
    for t in [
        "A1 period 1 (2)",
        "A2 period 3 (2)",
        "sink (1)",
        "other (1)",
    ] {
        assert!(has_text(&doc, t), "{t}: {:?}", texts(&doc));
    }
    for (x_range, v_range, nx, ny, cells) in [
        ([0.0, 1.0], [0.0, 1.0], 0usize, 0usize, &[][..]),
        ([0.0, 1.0], [0.0, 1.0], 5, 5, &[][..]),
        ([1.0, 1.0], [2.0, 2.0], 3, 3, &[0; 9][..]),
        ([2.0, -2.0], [1.0, -2.0], 2, 2, &[0, 1, 1, 0][..]),
        ([f64::NAN, 1.0], [0.0, f64::INFINITY], 1, 1, &[0][..]),
        ([0.0, 1.0], [0.0, 1.0], 2, 2, &[0, 0, 0, 0, 1, 1, 1][..]), // more cells than nodes
        ([0.0, 1.0], [0.0, 1.0], usize::MAX, 2, &[0, 1][..]),
    ] {
        let svg = imap(x_range, v_range, nx, ny, cells, &IMPACT_STATES, "");
        let doc = parse(&svg);
        for state in IMPACT_STATES {
            assert!(texts(&doc).iter().any(|t| t.starts_with(state)));
        }
    }
    // An empty legend: every cell is "other".
    let doc = parse(&imap([0.0, 1.0], [0.0, 1.0], 2, 1, &[0, 1], &[], "t"));
    assert!(has_text(&doc, "other (2)"));
}

#[test]
fn tick_labels_are_short() {
    assert_eq!(tick_label(50.0, 200.0), "50");
    assert_eq!(tick_label(-0.0, 1.0), "0");
    assert_eq!(tick_label(-1e-17, 1.0), "0");
    assert_eq!(tick_label(0.25, 1.5), "0.25");
    assert_eq!(tick_label(0.5, 1.5), "0.5");
    assert_eq!(tick_label(1.5e7, 1e7), "1.5e7");
    assert_eq!(tick_label(1.0, f64::NAN), "1");
}

#[test]
fn output_is_deterministic() {
    let (tau, x, v) = trajectory(200);
    let poincare = [[1.0, 0.2], [1.3, -0.1]];
    let fig = SimulationFigure {
        tau: &tau,
        x: &x,
        v: &v,
        poincare: &poincare,
        frequency: &tau,
        amplitude: &x,
        title: "t",
        caption: "",
        spectrum_scale: SpectrumScale::Linear,
    };
    assert_eq!(simulation_svg(&fig), simulation_svg(&fig));
    let cols = [BifurcationColumn {
        value: 0.7,
        impact: "double-sided",
        x: &x,
    }];
    assert_eq!(
        bifurcation_svg("omega", &cols, ""),
        bifurcation_svg("omega", &cols, "")
    );
}

/// Writes sample figures to `$GEARDYN_FIGURE_DIR` for a person to look at (skipped without it).
#[test]
fn write_samples_when_asked() {
    let Ok(dir) = std::env::var("GEARDYN_FIGURE_DIR") else {
        return;
    };
    let (tau, x, v) = trajectory(2000);
    let poincare: Vec<[f64; 2]> = (0..16)
        .map(|k| [1.2 + 0.8 * (k as f64).sin(), 0.5 * (k as f64).cos()])
        .collect();
    let frequency: Vec<f64> = (0..256).map(|k| k as f64 / 16.0).collect();
    let amplitude: Vec<f64> = frequency
        .iter()
        .map(|f| 0.5 / (1.0 + 200.0 * (f - 1.0) * (f - 1.0)))
        .collect();
    let fig = SimulationFigure {
        tau: &tau,
        x: &x,
        v: &v,
        poincare: &poincare,
        frequency: &frequency,
        amplitude: &amplitude,
        title: "Ω = 0.7, ζ = 0.02: periodic, single-sided",
        caption: "",
        spectrum_scale: SpectrumScale::Linear,
    };
    std::fs::write(format!("{dir}/simulation.svg"), simulation_svg(&fig)).unwrap();
    let xs: Vec<Vec<f64>> = (0..120)
        .map(|k| {
            let p = 1 + (k / 30);
            (0..64)
                .map(|n| 1.0 + 0.3 * ((n % p) as f64) + 0.01 * k as f64)
                .collect()
        })
        .collect();
    let cols: Vec<BifurcationColumn> = xs
        .iter()
        .enumerate()
        .map(|(k, x)| BifurcationColumn {
            value: 0.5 + 0.01 * k as f64,
            impact: IMPACT_STATES[(k / 30) % 4],
            x,
        })
        .collect();
    std::fs::write(
        format!("{dir}/bifurcation.svg"),
        bifurcation_svg("omega", &cols, ""),
    )
    .unwrap();
    let (nx, ny) = (60, 45);
    let cells: Vec<usize> = (0..nx * ny)
        .map(|k| {
            let (i, j) = (k % nx, k / nx);
            ((i * i + j * 3) / 500) % 4
        })
        .collect();
    std::fs::write(
        format!("{dir}/impact.svg"),
        imap(
            [-2.0, 2.0],
            [-2.0, 1.0],
            nx,
            ny,
            &cells,
            &IMPACT_STATES,
            "Impact states, Ω = 0.7",
        ),
    )
    .unwrap();
}

/// A `<text>` with where it starts, its size and anchor.
struct Placed {
    x: f64,
    y: f64,
    size: f64,
    anchor: String,
    rotated: bool,
    text: String,
}

fn placed_texts(svg: &str) -> (f64, f64, Vec<Placed>) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let root = doc.root_element();
    let w: f64 = root.attribute("width").unwrap().parse().unwrap();
    let h: f64 = root.attribute("height").unwrap().parse().unwrap();
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| Placed {
            x: n.attribute("x").unwrap().parse().unwrap(),
            y: n.attribute("y").unwrap().parse().unwrap(),
            size: n.attribute("font-size").unwrap().parse().unwrap(),
            anchor: n.attribute("text-anchor").unwrap_or("start").to_string(),
            rotated: n.attribute("transform").is_some(),
            text: n.text().unwrap_or("").to_string(),
        })
        .collect();
    (w, h, texts)
}

/// Every figure the module draws, with sample data (long legend names included).
fn every_figure() -> Vec<(&'static str, String)> {
    let (tau, x, v) = trajectory(400);
    let poincare = [[1.2, 0.56], [0.9, -0.3]];
    let frequency: Vec<f64> = (0..64).map(|k| k as f64 / 8.0).collect();
    let amplitude: Vec<f64> = frequency
        .iter()
        .map(|f| if *f == 0.0 { 5.0 } else { 0.1 / (1.0 + f) })
        .collect();
    let caption = "Ω = 0.7, ζ = 0.02, fm = 0.1, fah = 0.2, φ = 0, rectangular k: ε = 1.68, \
                   a = 0.116, b = 0.414, θ₀ = 0, dopri5, rtol = 1e-9";
    let simulation = simulation_svg(&SimulationFigure {
        tau: &tau,
        x: &x,
        v: &v,
        poincare: &poincare,
        frequency: &frequency,
        amplitude: &amplitude,
        title: "period 2, single-sided",
        caption,
        spectrum_scale: SpectrumScale::Log,
    });
    let cols = [
        BifurcationColumn {
            value: 0.7,
            impact: "single-sided",
            x: &[1.0, 1.2],
        },
        BifurcationColumn {
            value: 0.8,
            impact: "unbounded",
            x: &[],
        },
    ];
    let bifurcation = bifurcation_svg("omega", &cols, caption);
    let names: Vec<String> = (0..12)
        .map(|k| format!("{k}: period {}, double-sided, a long name to wrap", k + 1))
        .chain(["sink (leaves the box)".to_string()])
        .collect();
    let legend: Vec<&str> = names.iter().map(String::as_str).collect();
    let cells: Vec<usize> = (0..13 * 4).map(|k| k % 13).collect();
    let basins = impact_map_svg(&ImpactMapFigure {
        x_range: [-2.0, 2.0],
        v_range: [-2.0, 1.0],
        nx: 13,
        ny: 4,
        cells: &cells,
        legend: &legend,
        heading: "attractor (id: motion, impact state), cells",
        title: "Attractors and basins (cell mapping)",
        caption,
    });
    let mut states: Vec<&str> = IMPACT_STATES.to_vec();
    states.push("unbounded");
    let impact = impact_map_svg(&ImpactMapFigure {
        x_range: [-2.0, 2.0],
        v_range: [-2.0, 1.0],
        nx: 5,
        ny: 1,
        cells: &[0, 1, 2, 3, 4],
        legend: &states,
        heading: "impact state",
        title: "Impact states",
        caption,
    });
    let theta: Vec<f64> = (0..100).map(|k| k as f64 / 100.0).collect();
    let k: Vec<f64> = theta
        .iter()
        .map(|t| if *t < 0.68 { 1.1 } else { 0.6 })
        .collect();
    let mesh = mesh_stiffness_svg(&MeshStiffnessFigure {
        theta: &theta,
        stiffness: &k,
        rectangular_fit: &k,
        fourier_fit: &k,
        double_zone_end: 0.68,
        title: "Mesh stiffness",
        caption,
    });
    // A period-1 branch, stable then unstable past a period doubling near the right edge
    // (its label must stay inside), and the period-2 branch born there.
    let values: Vec<f64> = (0..20).map(|k| 0.7 + 0.05 * k as f64).collect();
    let x1: Vec<Vec<f64>> = values.iter().map(|v| vec![1.0 + 0.2 * v]).collect();
    let stable1: Vec<bool> = values.iter().map(|v| *v < 1.5).collect();
    let values2 = [1.5, 1.55, 1.6, 1.65];
    let x2: Vec<Vec<f64>> = values2
        .iter()
        .map(|v| vec![1.3 + (v - 1.5), 1.3 - (v - 1.5)])
        .collect();
    let stable2 = [true; 4];
    let branches = [
        continuation::FigureBranch {
            period: 1,
            values: &values,
            x: &x1,
            stable: &stable1,
        },
        continuation::FigureBranch {
            period: 2,
            values: &values2,
            x: &x2,
            stable: &stable2,
        },
    ];
    let markers = [
        continuation::FigureMarker {
            at: [1.5, 1.3],
            label: "PD",
        },
        continuation::FigureMarker {
            at: [1.65, 1.33],
            label: "PD+G",
        },
    ];
    let continued = continuation::continuation_svg("omega", &branches, &markers, caption);
    let pd: Vec<[f64; 2]> = (0..30)
        .map(|k| [0.8 + 0.02 * k as f64, 0.01 + 0.001 * k as f64])
        .collect();
    let fold: Vec<[f64; 2]> = (0..30)
        .map(|k| [0.9 + 0.02 * k as f64, 0.05 - 0.001 * k as f64])
        .collect();
    let curves = continuation::curves_svg(
        "omega",
        "zeta",
        &[
            continuation::FigureCurve {
                name: "period doubling",
                points: &pd,
            },
            continuation::FigureCurve {
                name: "fold",
                points: &fold,
            },
        ],
        &markers[..1],
        caption,
    );
    let (p1, p2, p3) = ([0.5, 1.5], [2.0], [0.1, 0.4, 0.9]);
    let columns: Vec<attractors::AttractorColumn> = (0..10)
        .map(|k| attractors::AttractorColumn {
            value: 0.6 + 0.02 * k as f64,
            attractors: vec![(0, 0.5, &p1[..]), (1, 0.3, &p2[..]), (2, 0.2, &p3[..])],
        })
        .collect();
    let names: Vec<(u32, String)> = vec![
        (0, "period 2, single-sided".into()),
        (1, "period 1, no-impact".into()),
        (2, "chaotic, double-sided".into()),
    ];
    let attractor_sweep = attractors::attractor_sweep_svg("omega", &columns, &names, caption);
    let period_legend = [
        "period 1",
        "period 2",
        "period 3",
        "period > 8",
        "chaotic",
        "unbounded",
    ];
    let map_cells: Vec<usize> = (0..8 * 5).map(|k| (k / 3) % 7).collect();
    let map = parameter_map::parameter_map_svg(
        "omega",
        "zeta",
        &[0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4],
        &[0.0, 0.025, 0.05, 0.075, 0.1],
        &map_cells,
        &period_legend,
        "period",
        caption,
    );
    // A physical speed sweep both ways (a jump between the passes) with its ISO curve.
    let points: Vec<frequency_response::ResponsePoint> = (0..20)
        .map(|k| {
            let up = k < 10;
            let n = if up { k } else { 19 - k } as f64;
            frequency_response::ResponsePoint {
                value: 2000.0 + 1000.0 * n,
                up,
                dte_peak_to_peak_um: 5.0 + n + if up && n > 6.0 { 4.0 } else { 0.0 },
                dte_rms_um: 1.5 + 0.3 * n,
                dynamic_factor: 1.0 + 0.05 * n,
                contact_loss_fraction: if n > 6.0 { 0.1 } else { 0.0 },
            }
        })
        .collect();
    let iso: Vec<(f64, f64)> = (0..50)
        .map(|k| (2000.0 + 200.0 * k as f64, 1.0 + 0.002 * k as f64))
        .collect();
    let response =
        frequency_response::frequency_response_svg(&frequency_response::FrequencyResponseFigure {
            points: &points,
            iso_curve: &iso,
            x_label: "pinion speed n₁ (rpm)",
            title: "Frequency response",
            caption,
        });
    // The basins of an attractor search over the paper's box, four attractors.
    let (nx, ny) = (8, 6);
    let grid_states: Vec<[f64; 2]> = (0..nx * ny)
        .map(|k| {
            let (i, j) = ((k % nx) as f64, (k / nx) as f64);
            [-2.0 + 4.0 * i / 7.0, -2.0 + 3.0 * j / 5.0]
        })
        .collect();
    let of_state: Vec<usize> = (0..nx * ny).map(|k| k % 5).collect();
    let sets = [[[1.0, -0.5]], [[0.5, 0.2]], [[-1.0, 0.4]], [[1.13, -0.32]]];
    let found: Vec<basins::BasinAttractor> = sets
        .iter()
        .enumerate()
        .map(|(k, p)| basins::BasinAttractor {
            label: format!("{k}: period {}, single-sided, basin 0.25 ± 0.01", k + 1),
            poincare: &p[..],
        })
        .collect();
    let basins_of_search = basins::basins_svg(&basins::BasinsFigure {
        x_range: [-2.0, 2.0],
        v_range: [-2.0, 1.0],
        grid: Some((nx, ny)),
        states: &grid_states,
        of_state: &of_state,
        attractors: &found,
        title: "Basins of attraction",
        caption,
    });
    vec![
        ("simulation", simulation),
        ("bifurcation", bifurcation),
        ("frequency response", response),
        ("attractor basins", basins_of_search),
        ("basins", basins),
        ("impact", impact),
        ("mesh stiffness", mesh),
        ("continuation", continued),
        ("two-parameter curves", curves),
        ("attractor sweep", attractor_sweep),
        ("parameter map", map),
    ]
}

#[test]
fn every_text_is_at_least_7_pt_at_one_column_and_inside_the_canvas() {
    for (name, svg) in every_figure() {
        let (w, h, texts) = placed_texts(&svg);
        assert_eq!(w, WIDTH as f64);
        for t in &texts {
            // 7 pt = 7/72 in; the canvas, w px, is printed 85 mm = 85/25.4 in wide.
            let pt = t.size * (85.0 / 25.4) / w * 72.0;
            assert!(pt >= 7.0, "{name}: {:?} is {pt:.2} pt", t.text);
            assert!((printed_pt(t.size, w) - pt).abs() < 1e-9);
            if t.rotated {
                continue;
            }
            // An independent width estimate: 0.6 em a character.
            let width = 0.6 * t.size * t.text.chars().count() as f64;
            let (left, right) = match t.anchor.as_str() {
                "middle" => (t.x - width / 2.0, t.x + width / 2.0),
                "end" => (t.x - width, t.x),
                _ => (t.x, t.x + width),
            };
            assert!(
                left >= 0.0 && right <= w && t.y >= 0.0 && t.y + t.size <= h,
                "{name}: {:?} spans x {left:.0}..{right:.0}, y {:.0} on {w}×{h}",
                t.text,
                t.y
            );
        }
    }
}

#[test]
fn legends_are_framed_inside_the_canvas_headed_and_hold_their_entries() {
    for (name, svg) in every_figure() {
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let (w, h, texts) = placed_texts(&svg);
        let frames: Vec<_> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("rect") && n.attribute("stroke") == Some(&hex(LEGEND_FRAME)[..])
            })
            .collect();
        assert_eq!(frames.len(), 1, "{name}: one legend frame");
        let f = |a: &str| -> f64 { frames[0].attribute(a).unwrap().parse().unwrap() };
        let (x, y, fw, fh) = (f("x"), f("y"), f("width"), f("height"));
        assert!(
            x >= 0.0 && y >= 0.0 && x + fw <= w && y + fh <= h,
            "{name}: frame {x},{y} {fw}×{fh} on {w}×{h}"
        );
        // Every text that starts inside the frame ends inside it (0.6 em a character).
        let inside: Vec<&Placed> = texts
            .iter()
            .filter(|t| t.x >= x && t.x <= x + fw && t.y >= y && t.y <= y + fh)
            .collect();
        assert!(inside.len() >= 2, "{name}: a heading and entries");
        for t in &inside {
            let right = t.x + 0.6 * t.size * t.text.chars().count() as f64;
            assert!(
                right <= x + fw && t.y + t.size <= y + fh,
                "{name}: {:?} leaves the frame",
                t.text
            );
        }
    }
}

#[test]
fn legend_headings_say_what_they_list() {
    let figures = every_figure();
    let heading = |name: &str| -> Vec<String> {
        let (_, svg) = figures.iter().find(|(n, _)| *n == name).unwrap();
        texts(&parse(svg))
    };
    assert!(heading("bifurcation").contains(&"impact state".to_string()));
    assert!(heading("impact").contains(&"impact state".to_string()));
    assert!(heading("basins")
        .iter()
        .any(|t| t.starts_with("attractor (id: motion, impact state)")));
    assert!(heading("mesh stiffness").contains(&"curves and zones".to_string()));
    assert!(heading("continuation")
        .contains(&"branch period (solid: stable, dashed: unstable)".to_string()));
    assert!(heading("two-parameter curves").contains(&"curve (what it follows)".to_string()));
    assert!(
        heading("attractor sweep").contains(&"attractor (id: motion, impact state)".to_string())
    );
    assert!(heading("parameter map").contains(&"period (nodes)".to_string()));
}

#[test]
fn every_figure_has_the_models_parameters_in_its_caption() {
    for (name, svg) in every_figure() {
        let t = texts(&parse(&svg));
        // The caption wraps: its first line starts with Ω, its words are all there.
        assert!(
            t.iter().any(|l| l.starts_with("Ω = 0.7, ζ = 0.02")),
            "{name}: {t:?}"
        );
        assert!(t.iter().any(|l| l.contains("rtol = 1e-9")), "{name}");
    }
}

#[test]
fn multi_panel_figures_letter_their_panels() {
    let figures = every_figure();
    let t = |name: &str| texts(&parse(&figures.iter().find(|(n, _)| *n == name).unwrap().1));
    let sweep = t("attractor sweep");
    assert!(
        sweep.contains(&"(a) basin fractions".to_string()),
        "{sweep:?}"
    );
    assert!(sweep.contains(&"(b) Poincaré x by attractor".to_string()));
    for letter in ["(a)", "(b)"] {
        assert_eq!(sweep.iter().filter(|l| l.starts_with(letter)).count(), 1);
    }
    // Single-panel figures carry no letters.
    for name in ["continuation", "two-parameter curves", "parameter map"] {
        assert!(!t(name).iter().any(|l| l.starts_with("(a)")), "{name}");
    }
}

#[test]
fn continuation_colours_each_period_and_dashes_unstable_pieces() {
    let (_, svg) = every_figure()
        .into_iter()
        .find(|(n, _)| *n == "continuation")
        .unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let lines: Vec<(String, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter_map(|n| {
            Some((
                n.attribute("stroke")?.to_string(),
                n.attribute("stroke-width")?.to_string(),
            ))
        })
        .collect();
    let (p1, p2) = (hex(series_colour(0)), hex(series_colour(1)));
    assert_ne!(p1, p2);
    let count = |colour: &str, w: u32| {
        lines
            .iter()
            .filter(|(c, s)| c == colour && *s == w.to_string())
            .count()
    };
    // Period 1: 20 points, stable below Ω = 1.5 (points 0..=15): 15 solid pieces; the 4
    // pieces from 1.5 on are unstable, each drawn as dashes (at least one polyline each).
    assert_eq!(count(&p1, continuation::STABLE_STROKE), 15, "{lines:?}");
    assert!(count(&p1, continuation::UNSTABLE_STROKE) >= 4);
    // Period 2: 4 stable points, 2 Poincaré points: 3 pieces × 2 lines, none dashed.
    assert_eq!(count(&p2, continuation::STABLE_STROKE), 6);
    assert_eq!(count(&p2, continuation::UNSTABLE_STROKE), 0);
    let t = texts(&parse(&svg));
    for label in [
        "period 1",
        "period 2",
        "PD",
        "PD+G",
        "× PD: period doubling",
        "× G: grazing",
    ] {
        assert!(t.contains(&label.to_string()), "{label}: {t:?}");
    }
}

#[test]
fn attractor_and_map_colours_differ_per_id_and_per_category() {
    let figures = every_figure();
    let fills = |name: &str| -> Vec<String> {
        parse(&figures.iter().find(|(n, _)| *n == name).unwrap().1)
            .into_iter()
            .filter(|e| e.tag == "rect" || e.tag == "circle")
            .filter_map(|e| e.fill)
            .collect()
    };
    // Attractors 0, 1, 2: three different colours, each on a bar, a point and a swatch.
    let sweep = fills("attractor sweep");
    let ids: Vec<String> = (0..3).map(|id| hex(attractors::id_colour(id))).collect();
    assert_eq!(
        ids.iter().collect::<std::collections::BTreeSet<_>>().len(),
        3
    );
    for c in &ids {
        assert!(sweep.iter().filter(|f| *f == c).count() >= 3, "{c}");
    }
    // The map's six categories: six colours, unbounded black as everywhere.
    let map = fills("parameter map");
    let legend = [
        "period 1",
        "period 2",
        "period 3",
        "period > 8",
        "chaotic",
        "unbounded",
    ];
    let colours: Vec<String> = entry_colours(&legend).into_iter().map(hex).collect();
    assert_eq!(
        colours
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        6
    );
    assert_eq!(colours[5], state_hex("unbounded"));
    for c in &colours {
        assert!(map.contains(c), "{c} in the map");
    }
}

#[test]
fn every_impact_state_and_every_attractor_has_its_own_colour() {
    // The five impact states (unbounded included): five different colours, from Okabe–Ito.
    let mut states: Vec<&str> = IMPACT_STATES.to_vec();
    states.push("unbounded");
    let colours: Vec<RGBColor> = states.iter().map(|s| state_colour(s).unwrap()).collect();
    let okabe_ito_or_black = |c: &RGBColor| OKABE_ITO.contains(c) || *c == RGBColor(0, 0, 0);
    assert!(colours.iter().all(okabe_ito_or_black));
    for (i, a) in colours.iter().enumerate() {
        for b in &colours[i + 1..] {
            assert_ne!(a, b);
        }
    }
    // In the figure: one swatch of each colour in the legend.
    let (_, svg) = every_figure()
        .into_iter()
        .find(|(n, _)| *n == "impact")
        .unwrap();
    let doc = parse(&svg);
    for s in &states {
        assert!(
            count_fill(&doc, "rect", &state_hex(s)) >= 2,
            "{s}: a cell and a swatch"
        );
    }
    // 30 attractors and the sink: 31 different colours, the first seven Okabe–Ito's.
    let names: Vec<String> = (0..30)
        .map(|k| format!("attractor {k}"))
        .chain(["sink".into()])
        .collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let colours = entry_colours(&refs);
    assert_eq!(&colours[..7], &OKABE_ITO[..]);
    let mut hexes: Vec<String> = colours.iter().map(|c| hex(*c)).collect();
    hexes.sort();
    hexes.dedup();
    assert_eq!(hexes.len(), 31);
    let (_, svg) = every_figure()
        .into_iter()
        .find(|(n, _)| *n == "basins")
        .unwrap();
    let doc = parse(&svg);
    let swatches: Vec<String> = doc
        .iter()
        .filter(|e| e.tag == "rect")
        .filter_map(|e| e.fill.clone())
        .collect();
    // Its 12 attractors take the first 12 colours; the sink is grey.
    for c in &colours[..12] {
        assert!(swatches.contains(&hex(*c)), "{}", hex(*c));
    }
    assert_eq!(colours[30], OTHER, "the sink");
    assert!(swatches.contains(&hex(OTHER)));
}

#[test]
fn the_spectrum_leaves_the_mean_out_and_can_be_logarithmic() {
    // A mean of 5 at ω = 0 and lines of 0.1 at Ω and 0.001 at 2Ω.
    let frequency: Vec<f64> = (0..33).map(|k| k as f64 / 8.0).collect();
    let amplitude: Vec<f64> = frequency
        .iter()
        .map(|&f| {
            if f == 0.0 {
                5.0
            } else if f == 1.0 {
                0.1
            } else if f == 2.0 {
                0.001
            } else {
                0.0
            }
        })
        .collect();
    let x = [5.0; 16];
    let figure = |scale, amplitude: &[f64]| {
        simulation_svg(&SimulationFigure {
            tau: &[0.0; 16],
            x: &x,
            v: &[0.0; 16],
            poincare: &[],
            frequency: &frequency,
            amplitude,
            title: "t",
            caption: "",
            spectrum_scale: scale,
        })
    };
    let linear = parse(&figure(SpectrumScale::Linear, &amplitude));
    // The mean is named in the caption, not plotted: without it the figure is the same.
    assert!(
        has_text(&linear, "(d) spectrum, mean 5"),
        "{:?}",
        texts(&linear)
    );
    let mut no_mean = amplitude.clone();
    no_mean[0] = 0.0;
    assert_eq!(
        figure(SpectrumScale::Linear, &amplitude),
        figure(SpectrumScale::Linear, &no_mean)
    );
    let log = parse(&figure(SpectrumScale::Log, &amplitude));
    // log10 axis from 1e-7 to 1e-1: decade labels.
    // (the peak 0.1 is the top; six decades below it, the floor)
    for label in ["1e-2", "1e-4", "1e-6"] {
        assert!(has_text(&log, label), "{label}: {:?}", texts(&log));
    }
    assert_ne!(
        figure(SpectrumScale::Log, &amplitude),
        figure(SpectrumScale::Linear, &amplitude)
    );
}

#[test]
fn mesh_stiffness_figure_shades_both_zones_and_draws_the_curve_and_both_fits() {
    let (_, svg) = every_figure()
        .into_iter()
        .find(|(n, _)| *n == "mesh stiffness")
        .unwrap();
    let doc = parse(&svg);
    let rdoc = roxmltree::Document::parse(&svg).unwrap();
    for colour in ["#0072B2", "#D55E00", "#009E73"] {
        let lines = rdoc
            .descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
            .count();
        assert_eq!(
            lines, 1,
            "one line of {colour}: the curve, the rectangular and Fourier fits"
        );
    }
    for t in [
        "k(θ)/k_m, tooth deformation",
        "rectangular fit",
        "Fourier fit",
        "double-tooth zone",
        "single-tooth zone",
        "mesh phase θ",
        "k / k_m",
    ] {
        assert!(has_text(&doc, t), "{t}: {:?}", texts(&doc));
    }
    // The zones split at ε − 1 = 0.68: the double zone's rect is 0.68 of the single's + it.
    let zone = |fill: &str| -> Vec<f64> {
        rdoc.descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some(fill))
            .map(|n| n.attribute("width").unwrap().parse().unwrap())
            .collect()
    };
    let (d, s) = (zone("#D6ECF9"), zone("#FBECC6"));
    let (d, s) = (
        d.iter().cloned().fold(0.0, f64::max),
        s.iter().cloned().fold(0.0, f64::max),
    );
    assert!((d / (d + s) - 0.68).abs() < 0.01, "{d} {s}");
}
