//! `POST /v1/mesh-stiffness`: the time-varying mesh stiffness of a gear pair from its
//! geometry (potential-energy method), with fits ready for `model.stiffness`.

use axum::extract::State;
use axum::Json;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::error::{ApiError, Problem};
use super::json::ApiJson;
use super::pipeline;
use super::state::{AppState, Estimate};
use crate::jobs::JobError;
use crate::model::gear_geometry::{GearGeometry, MeshStiffnessReport};
use crate::model::Problems;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(create_mesh_stiffness))
}

/// Compute the mesh stiffness of a gear pair from its geometry.
///
/// Potential-energy method (bending, shear and axial compression after Yang–Lin and Tian,
/// Hertzian contact, fillet-foundation deflection after Sainsot, Velex and Duverger):
/// returns the contact ratio, the single-pair stiffness along the path of contact, the mesh
/// stiffness k(θ) over one mesh period, its mean k_m, and a dimensionless rectangular fit
/// (ε, a, b) and Fourier fit, each with its error, ready to paste into `model.stiffness`.
/// Fields are named without a prefix (`z1`, `module_mm`, …) in errors.
#[utoipa::path(
    post,
    path = "/v1/mesh-stiffness",
    tag = "mesh-stiffness",
    request_body(content = GearGeometry, content_type = "application/json"),
    responses(
        (status = 200, description = "The stiffness and its fits.", body = MeshStiffnessReport),
        (status = 400, description = "The body is not valid JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is over the size limit.", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "The body is not declared as JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field has the wrong type, is unknown or out of range, or the geometry is invalid (undercut, sizes, a contact ratio outside (1, 2)); `errors` names the fields.", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "All job slots are busy (with Retry-After) or the service is shutting down.", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds after which to retry; sent when all job slots are busy."))),
    )
)]
async fn create_mesh_stiffness(
    State(state): State<AppState>,
    ApiJson(gear): ApiJson<GearGeometry>,
) -> Result<Json<MeshStiffnessReport>, ApiError> {
    // Problems are named at the top level: the body is the gear pair itself.
    let mut problems = Problems::default();
    gear.validate("", &mut problems);
    let strip = |mut p: Problems| {
        for e in &mut p.0 {
            e.field = e.field.trim_start_matches('.').to_string();
        }
        p
    };
    strip(problems)
        .into_result()
        .map_err(|p| ApiError::from(JobError::Invalid(p)))?;
    let report = pipeline::run(&state, "mesh-stiffness", Estimate::default(), move |ctx| {
        ctx.task(|| {
            gear.mesh_stiffness_at("")
                .map_err(|p| JobError::Invalid(strip(p)))
        })
    })
    .await?;
    Ok(Json(report))
}
