from __future__ import annotations

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.gear_geometry import GearGeometry
from ...models.mesh_stiffness_report import MeshStiffnessReport
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: GearGeometry,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/mesh-stiffness",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> MeshStiffnessReport | Problem | None:
    if response.status_code == 200:
        response_200 = MeshStiffnessReport.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[MeshStiffnessReport | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: GearGeometry,
) -> Response[MeshStiffnessReport | Problem]:
    """Compute the mesh stiffness of a gear pair from its geometry.

     Potential-energy method (bending, shear and axial compression after Yang–Lin and Tian,
    Hertzian contact, fillet-foundation deflection after Sainsot, Velex and Duverger):
    returns the contact ratio, the single-pair stiffness along the path of contact, the mesh
    stiffness k(θ) over one mesh period, its mean k_m, and a dimensionless rectangular fit
    (ε, a, b) and Fourier fit, each with its error, ready to paste into `model.stiffness`.
    Fields are named without a prefix (`z1`, `module_mm`, …) in errors. With
    `Accept: image/svg+xml` the answer is the figure: k(θ)/k_m over one mesh period with the
    double- and single-tooth zones and both fits.

    Args:
        body (GearGeometry): A spur gear pair by its geometry and material. Gear 1 drives. Every
            field is optional
            and defaults to a 34/34-tooth steel pair of module 3 mm, the paper's tooth numbers.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MeshStiffnessReport | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: GearGeometry,
) -> MeshStiffnessReport | Problem | None:
    """Compute the mesh stiffness of a gear pair from its geometry.

     Potential-energy method (bending, shear and axial compression after Yang–Lin and Tian,
    Hertzian contact, fillet-foundation deflection after Sainsot, Velex and Duverger):
    returns the contact ratio, the single-pair stiffness along the path of contact, the mesh
    stiffness k(θ) over one mesh period, its mean k_m, and a dimensionless rectangular fit
    (ε, a, b) and Fourier fit, each with its error, ready to paste into `model.stiffness`.
    Fields are named without a prefix (`z1`, `module_mm`, …) in errors. With
    `Accept: image/svg+xml` the answer is the figure: k(θ)/k_m over one mesh period with the
    double- and single-tooth zones and both fits.

    Args:
        body (GearGeometry): A spur gear pair by its geometry and material. Gear 1 drives. Every
            field is optional
            and defaults to a 34/34-tooth steel pair of module 3 mm, the paper's tooth numbers.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MeshStiffnessReport | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: GearGeometry,
) -> Response[MeshStiffnessReport | Problem]:
    """Compute the mesh stiffness of a gear pair from its geometry.

     Potential-energy method (bending, shear and axial compression after Yang–Lin and Tian,
    Hertzian contact, fillet-foundation deflection after Sainsot, Velex and Duverger):
    returns the contact ratio, the single-pair stiffness along the path of contact, the mesh
    stiffness k(θ) over one mesh period, its mean k_m, and a dimensionless rectangular fit
    (ε, a, b) and Fourier fit, each with its error, ready to paste into `model.stiffness`.
    Fields are named without a prefix (`z1`, `module_mm`, …) in errors. With
    `Accept: image/svg+xml` the answer is the figure: k(θ)/k_m over one mesh period with the
    double- and single-tooth zones and both fits.

    Args:
        body (GearGeometry): A spur gear pair by its geometry and material. Gear 1 drives. Every
            field is optional
            and defaults to a 34/34-tooth steel pair of module 3 mm, the paper's tooth numbers.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MeshStiffnessReport | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: GearGeometry,
) -> MeshStiffnessReport | Problem | None:
    """Compute the mesh stiffness of a gear pair from its geometry.

     Potential-energy method (bending, shear and axial compression after Yang–Lin and Tian,
    Hertzian contact, fillet-foundation deflection after Sainsot, Velex and Duverger):
    returns the contact ratio, the single-pair stiffness along the path of contact, the mesh
    stiffness k(θ) over one mesh period, its mean k_m, and a dimensionless rectangular fit
    (ε, a, b) and Fourier fit, each with its error, ready to paste into `model.stiffness`.
    Fields are named without a prefix (`z1`, `module_mm`, …) in errors. With
    `Accept: image/svg+xml` the answer is the figure: k(θ)/k_m over one mesh period with the
    double- and single-tooth zones and both fits.

    Args:
        body (GearGeometry): A spur gear pair by its geometry and material. Gear 1 drives. Every
            field is optional
            and defaults to a 34/34-tooth steel pair of module 3 mm, the paper's tooth numbers.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MeshStiffnessReport | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
