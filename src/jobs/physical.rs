//! Physical sweeps: what the frequency-response figure of a sweep over a physical model
//! needs besides its points (the ISO 6336-1 method B K_v over the same axis).

use super::{SweepParameter, SweepSpec};
use crate::model::DimensionlessModel;

/// Points of the ISO 6336-1 curve drawn beside a sweep.
pub const ISO_CURVE_POINTS: u64 = 400;

/// The ISO 6336-1 method B K_v over the sweep's axis, at `ISO_CURVE_POINTS` evenly spaced
/// values from `start` to `stop`: at each speed (speed sweeps), at each torque (torque
/// sweeps), or at each point's operating speed and torque for the other parameters.
pub fn iso_curve(spec: &SweepSpec, d: &DimensionlessModel) -> Vec<(f64, f64)> {
    let n = ISO_CURVE_POINTS;
    (0..n)
        .filter_map(|i| {
            let value = super::impact_map::evenly_spaced(spec.start, spec.stop, i, n);
            let model = spec
                .parameter
                .apply_physical(&d.model, &d.conversion, value)?;
            let conv = d.conversion.point(&d.model, &model);
            let speed = match spec.parameter {
                SweepParameter::SpeedRpm => value,
                _ => conv.operating_point(&model).speed_rpm,
            };
            Some((value, conv.iso_dynamic_factor(speed).dynamic_factor))
        })
        .collect()
}

/// The axis label of a sweep parameter on a physical model, with its unit.
pub fn axis_label(p: SweepParameter) -> &'static str {
    match p {
        SweepParameter::SpeedRpm => "pinion speed n₁ (rpm)",
        SweepParameter::TorqueNm => "pinion torque T₁ (N·m)",
        SweepParameter::Omega => "Ω = ω_mesh/ω_n (–)",
        SweepParameter::Zeta => "damping ratio ζ (–)",
        SweepParameter::Fm => "fm (–)",
        SweepParameter::Fah => "fah (–)",
        SweepParameter::Phi => "φ (rad)",
        SweepParameter::A => "a (–)",
        SweepParameter::B => "b (–)",
        SweepParameter::ContactRatio => "ε (–)",
        SweepParameter::StiffnessPhase => "θ₀ (mesh periods)",
    }
}

/// A physical operating condition as the dimensionless parameter it is linear in: for a
/// fixed geometry Ω = (Ω per rpm) · n₁ and fm = (fm per N·m) · T₁ (the conversion's factors),
/// so a continuation in speed or torque is one in Ω or fm with the axis scaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalAxis {
    /// `speed_rpm` or `torque_nm`.
    pub physical: SweepParameter,
    /// `omega` or `fm`.
    pub dimensionless: SweepParameter,
    /// Dimensionless value per physical unit (Ω per rpm, fm per N·m).
    pub per_unit: f64,
}

impl PhysicalAxis {
    fn of(p: SweepParameter, conv: &crate::model::PhysicalConversion) -> Option<Self> {
        let (dimensionless, per_unit) = match p {
            SweepParameter::SpeedRpm => (SweepParameter::Omega, conv.omega_per_rpm),
            SweepParameter::TorqueNm => (SweepParameter::Fm, conv.fm_per_nm),
            _ => return None,
        };
        Some(PhysicalAxis {
            physical: p,
            dimensionless,
            per_unit,
        })
    }

    /// The physical value of a dimensionless one.
    pub fn to_physical(&self, dimensionless_value: f64) -> f64 {
        dimensionless_value / self.per_unit
    }
}

/// Checks that a physical parameter (`speed_rpm` / `torque_nm`) at `field` has a physical
/// model and positive ends, in a gear engineer's words.
pub(crate) fn check_physical_ends(
    p: SweepParameter,
    model: &crate::model::GearPair,
    field: &str,
    ends: [(&str, f64); 2],
    problems: &mut crate::model::Problems,
) {
    let (name, unit, what) = match p {
        SweepParameter::SpeedRpm => ("speed_rpm", "rpm", "the pinion speed"),
        _ => ("torque_nm", "N·m", "the pinion torque"),
    };
    if model.physical.is_none() {
        problems.push(
            field,
            format!(
                "{name} is {what} of a physical gear pair; give model.kind = \"physical\" \
                 (module, teeth, inertias, …) or use the dimensionless {} instead",
                if p == SweepParameter::SpeedRpm {
                    "omega"
                } else {
                    "fm"
                }
            ),
        );
        return;
    }
    for (end, value) in ends {
        if !(value.is_finite() && value > 0.0) {
            problems.push(
                end,
                format!("is {what} ({name}) and must be > 0 {unit}, got {value} {unit}"),
            );
        }
    }
}

/// A continuation whose parameter (or curve parameter) is `speed_rpm` / `torque_nm`, as the
/// continuation in Ω / fm of the resolved dimensionless model, with the axes to convert its
/// lines back and the resolution; `None` when no parameter is physical. Steps stay in the
/// dimensionless units.
pub fn dimensionless_continuation(
    spec: &super::ContinuationSpec,
) -> Result<
    Option<(
        super::ContinuationSpec,
        Vec<PhysicalAxis>,
        DimensionlessModel,
    )>,
    super::JobError,
> {
    let curve_physical = spec
        .curve
        .is_some_and(|c| c.parameter.is_physical_parameter());
    if !spec.parameter.is_physical_parameter() && !curve_physical {
        return Ok(None);
    }
    let mut problems = crate::model::Problems::default();
    if spec.parameter.is_physical_parameter() {
        check_physical_ends(
            spec.parameter,
            &spec.model,
            "parameter",
            [("start", spec.start), ("stop", spec.stop)],
            &mut problems,
        );
    }
    if let Some(c) = spec.curve.filter(|c| c.parameter.is_physical_parameter()) {
        check_physical_ends(
            c.parameter,
            &spec.model,
            "curve.parameter",
            [("curve.start", c.start), ("curve.stop", c.stop)],
            &mut problems,
        );
    }
    problems.into_result()?;
    let d = spec
        .model
        .resolve_physical()
        .expect("checked: the model is physical")?;
    let mut out = super::ContinuationSpec {
        model: d.model.clone(),
        ..spec.clone()
    };
    let mut axes = Vec::new();
    if let Some(a) = PhysicalAxis::of(spec.parameter, &d.conversion) {
        out.parameter = a.dimensionless;
        out.start = spec.start * a.per_unit;
        out.stop = spec.stop * a.per_unit;
        axes.push(a);
    }
    if let Some(c) = out.curve.as_mut() {
        if let Some(a) = PhysicalAxis::of(c.parameter, &d.conversion) {
            c.parameter = a.dimensionless;
            c.start *= a.per_unit;
            c.stop *= a.per_unit;
            axes.push(a);
        }
    }
    Ok(Some((out, axes, d)))
}

/// A continuation line of the dimensionless continuation in physical terms: the followed
/// parameter's values converted, and in the by-name maps of two-parameter lines the
/// dimensionless name replaced by the physical one.
pub fn physical_line(
    mut line: crate::continuation::Line,
    first: Option<PhysicalAxis>,
    axes: &[PhysicalAxis],
) -> crate::continuation::Line {
    use crate::continuation::{parameter_name, Line};
    let rename = |values: &mut std::collections::BTreeMap<String, f64>| {
        for a in axes {
            if let Some(v) = values.remove(&parameter_name(a.dimensionless)) {
                values.insert(parameter_name(a.physical), a.to_physical(v));
            }
        }
    };
    match &mut line {
        Line::Point(p) => {
            if let Some(a) = first {
                p.value = a.to_physical(p.value);
            }
        }
        Line::Bifurcation(b) => {
            if let Some(a) = first {
                b.value = a.to_physical(b.value);
            }
            if let Some(values) = b.values.as_mut() {
                rename(values);
            }
        }
        Line::CurvePoint(c) => rename(&mut c.values),
        Line::BranchEnd(e) => {
            if let Some(a) = first {
                e.value = a.to_physical(e.value);
            }
        }
    }
    line
}
