from __future__ import annotations

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.impact_map_result import ImpactMapResult
from ...models.impact_map_spec import ImpactMapSpec
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: ImpactMapSpec,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/impact-maps",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ImpactMapResult | Problem | None:
    if response.status_code == 200:
        response_200 = ImpactMapResult.from_dict(response.json())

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
) -> Response[ImpactMapResult | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: ImpactMapSpec,
) -> Response[ImpactMapResult | Problem]:
    """Compute impact states over a grid of initial states.

     Integrates from every grid node `(x0, v0)` (method `direct`) and classifies the motion
    and impact state reached, or (method `cell-mapping`) maps every cell over a few periods
    and finds the attractors and their basins by Hsu's simple cell mapping. Answers one JSON
    document by default; with `Accept: image/svg+xml` the coloured grid; with
    `Accept: application/x-ndjson` the rows stream as they are done (`row` lines in order,
    then a `summary` line, or an `error` line if it fails midway). Disconnecting stops the
    computation.

    Args:
        body (ImpactMapSpec): `POST /v1/impact-maps`: impact states over a grid of initial states
            `(x0, v0)`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ImpactMapResult | Problem]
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
    body: ImpactMapSpec,
) -> ImpactMapResult | Problem | None:
    """Compute impact states over a grid of initial states.

     Integrates from every grid node `(x0, v0)` (method `direct`) and classifies the motion
    and impact state reached, or (method `cell-mapping`) maps every cell over a few periods
    and finds the attractors and their basins by Hsu's simple cell mapping. Answers one JSON
    document by default; with `Accept: image/svg+xml` the coloured grid; with
    `Accept: application/x-ndjson` the rows stream as they are done (`row` lines in order,
    then a `summary` line, or an `error` line if it fails midway). Disconnecting stops the
    computation.

    Args:
        body (ImpactMapSpec): `POST /v1/impact-maps`: impact states over a grid of initial states
            `(x0, v0)`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ImpactMapResult | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: ImpactMapSpec,
) -> Response[ImpactMapResult | Problem]:
    """Compute impact states over a grid of initial states.

     Integrates from every grid node `(x0, v0)` (method `direct`) and classifies the motion
    and impact state reached, or (method `cell-mapping`) maps every cell over a few periods
    and finds the attractors and their basins by Hsu's simple cell mapping. Answers one JSON
    document by default; with `Accept: image/svg+xml` the coloured grid; with
    `Accept: application/x-ndjson` the rows stream as they are done (`row` lines in order,
    then a `summary` line, or an `error` line if it fails midway). Disconnecting stops the
    computation.

    Args:
        body (ImpactMapSpec): `POST /v1/impact-maps`: impact states over a grid of initial states
            `(x0, v0)`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ImpactMapResult | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: ImpactMapSpec,
) -> ImpactMapResult | Problem | None:
    """Compute impact states over a grid of initial states.

     Integrates from every grid node `(x0, v0)` (method `direct`) and classifies the motion
    and impact state reached, or (method `cell-mapping`) maps every cell over a few periods
    and finds the attractors and their basins by Hsu's simple cell mapping. Answers one JSON
    document by default; with `Accept: image/svg+xml` the coloured grid; with
    `Accept: application/x-ndjson` the rows stream as they are done (`row` lines in order,
    then a `summary` line, or an `error` line if it fails midway). Disconnecting stops the
    computation.

    Args:
        body (ImpactMapSpec): `POST /v1/impact-maps`: impact states over a grid of initial states
            `(x0, v0)`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ImpactMapResult | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
