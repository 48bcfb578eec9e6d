from __future__ import annotations

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.create_simulation_spectrum import (
    CreateSimulationSpectrum,
)
from ...models.problem import Problem
from ...models.simulation_result import SimulationResult
from ...models.simulation_spec import SimulationSpec
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: SimulationSpec,
    spectrum: CreateSimulationSpectrum | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    params: dict[str, Any] = {}

    json_spectrum: str | Unset = UNSET
    if not isinstance(spectrum, Unset):
        json_spectrum = spectrum

    params["spectrum"] = json_spectrum

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/simulations",
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | SimulationResult | None:
    if response.status_code == 200:
        response_200 = SimulationResult.from_dict(response.json())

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
) -> Response[Problem | SimulationResult]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: SimulationSpec,
    spectrum: CreateSimulationSpectrum | Unset = UNSET,
) -> Response[Problem | SimulationResult]:
    """Simulate one trajectory.

     Integrates the gear pair from `initial` through `transient_periods` (discarded) and
    `record_periods` (analysed) mesh periods, and returns the motion type, the impact
    state, the exact extremes of x, the Poincaré points and, when asked for, a time
    series, the spectrum and the largest Lyapunov exponent. The computation stops if the
    client goes away.

    Args:
        spectrum (CreateSimulationSpectrum | Unset): The amplitude axis of a spectrum panel.
        body (SimulationSpec): `POST /v1/simulations`: one trajectory.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SimulationResult]
    """

    kwargs = _get_kwargs(
        body=body,
        spectrum=spectrum,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: SimulationSpec,
    spectrum: CreateSimulationSpectrum | Unset = UNSET,
) -> Problem | SimulationResult | None:
    """Simulate one trajectory.

     Integrates the gear pair from `initial` through `transient_periods` (discarded) and
    `record_periods` (analysed) mesh periods, and returns the motion type, the impact
    state, the exact extremes of x, the Poincaré points and, when asked for, a time
    series, the spectrum and the largest Lyapunov exponent. The computation stops if the
    client goes away.

    Args:
        spectrum (CreateSimulationSpectrum | Unset): The amplitude axis of a spectrum panel.
        body (SimulationSpec): `POST /v1/simulations`: one trajectory.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SimulationResult
    """

    return sync_detailed(
        client=client,
        body=body,
        spectrum=spectrum,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: SimulationSpec,
    spectrum: CreateSimulationSpectrum | Unset = UNSET,
) -> Response[Problem | SimulationResult]:
    """Simulate one trajectory.

     Integrates the gear pair from `initial` through `transient_periods` (discarded) and
    `record_periods` (analysed) mesh periods, and returns the motion type, the impact
    state, the exact extremes of x, the Poincaré points and, when asked for, a time
    series, the spectrum and the largest Lyapunov exponent. The computation stops if the
    client goes away.

    Args:
        spectrum (CreateSimulationSpectrum | Unset): The amplitude axis of a spectrum panel.
        body (SimulationSpec): `POST /v1/simulations`: one trajectory.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SimulationResult]
    """

    kwargs = _get_kwargs(
        body=body,
        spectrum=spectrum,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: SimulationSpec,
    spectrum: CreateSimulationSpectrum | Unset = UNSET,
) -> Problem | SimulationResult | None:
    """Simulate one trajectory.

     Integrates the gear pair from `initial` through `transient_periods` (discarded) and
    `record_periods` (analysed) mesh periods, and returns the motion type, the impact
    state, the exact extremes of x, the Poincaré points and, when asked for, a time
    series, the spectrum and the largest Lyapunov exponent. The computation stops if the
    client goes away.

    Args:
        spectrum (CreateSimulationSpectrum | Unset): The amplitude axis of a spectrum panel.
        body (SimulationSpec): `POST /v1/simulations`: one trajectory.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SimulationResult
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            spectrum=spectrum,
        )
    ).parsed
