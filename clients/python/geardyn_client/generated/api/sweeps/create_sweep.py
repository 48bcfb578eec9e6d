from __future__ import annotations

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.sweep_line_attractors import SweepLineAttractors
from ...models.sweep_line_done import SweepLineDone
from ...models.sweep_line_error import SweepLineError
from ...models.sweep_line_point import SweepLinePoint
from ...models.sweep_line_summary import SweepLineSummary
from ...models.sweep_spec import SweepSpec
from ...types import Response


def _get_kwargs(
    *,
    body: SweepSpec,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/sweeps",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> (
    Problem
    | SweepLineAttractors
    | SweepLineDone
    | SweepLineError
    | SweepLinePoint
    | SweepLineSummary
    | None
):
    if response.status_code == 200:

        def _parse_response_200(
            data: object,
        ) -> (
            SweepLineAttractors
            | SweepLineDone
            | SweepLineError
            | SweepLinePoint
            | SweepLineSummary
        ):
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sweep_line_type_0 = SweepLinePoint.from_dict(data)

                return componentsschemas_sweep_line_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sweep_line_type_1 = SweepLineDone.from_dict(data)

                return componentsschemas_sweep_line_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sweep_line_type_2 = SweepLineAttractors.from_dict(
                    data
                )

                return componentsschemas_sweep_line_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sweep_line_type_3 = SweepLineSummary.from_dict(data)

                return componentsschemas_sweep_line_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_sweep_line_type_4 = SweepLineError.from_dict(data)

            return componentsschemas_sweep_line_type_4

        response_200 = _parse_response_200(response.content)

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
) -> Response[
    Problem
    | SweepLineAttractors
    | SweepLineDone
    | SweepLineError
    | SweepLinePoint
    | SweepLineSummary
]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: SweepSpec,
) -> Response[
    Problem
    | SweepLineAttractors
    | SweepLineDone
    | SweepLineError
    | SweepLinePoint
    | SweepLineSummary
]:
    """Run a bifurcation sweep of one parameter.

     Streams `application/x-ndjson`: one `point` line per parameter value in index order, each
    written as soon as it and all before it are computed, then a `done` line; a sweep that
    fails midway ends with an `error` line instead. Points are computed in parallel (or in
    sequence with `continuation: true`); the numbers do not depend on the thread count.
    Invalid requests are answered before streaming starts, with a problem document.
    Disconnecting stops the computation. With `attractors`, each value's line is an
    `attractors` line instead (every attractor with a persistent id and its basin fraction,
    plus the ids born and lost), and the SVG shows stacked basin fractions and the
    bifurcation diagram coloured by attractor id.

    Args:
        body (SweepSpec): `POST /v1/sweeps`: a bifurcation sweep of one parameter.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SweepLineAttractors | SweepLineDone | SweepLineError | SweepLinePoint | SweepLineSummary]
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
    body: SweepSpec,
) -> (
    Problem
    | SweepLineAttractors
    | SweepLineDone
    | SweepLineError
    | SweepLinePoint
    | SweepLineSummary
    | None
):
    """Run a bifurcation sweep of one parameter.

     Streams `application/x-ndjson`: one `point` line per parameter value in index order, each
    written as soon as it and all before it are computed, then a `done` line; a sweep that
    fails midway ends with an `error` line instead. Points are computed in parallel (or in
    sequence with `continuation: true`); the numbers do not depend on the thread count.
    Invalid requests are answered before streaming starts, with a problem document.
    Disconnecting stops the computation. With `attractors`, each value's line is an
    `attractors` line instead (every attractor with a persistent id and its basin fraction,
    plus the ids born and lost), and the SVG shows stacked basin fractions and the
    bifurcation diagram coloured by attractor id.

    Args:
        body (SweepSpec): `POST /v1/sweeps`: a bifurcation sweep of one parameter.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SweepLineAttractors | SweepLineDone | SweepLineError | SweepLinePoint | SweepLineSummary
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: SweepSpec,
) -> Response[
    Problem
    | SweepLineAttractors
    | SweepLineDone
    | SweepLineError
    | SweepLinePoint
    | SweepLineSummary
]:
    """Run a bifurcation sweep of one parameter.

     Streams `application/x-ndjson`: one `point` line per parameter value in index order, each
    written as soon as it and all before it are computed, then a `done` line; a sweep that
    fails midway ends with an `error` line instead. Points are computed in parallel (or in
    sequence with `continuation: true`); the numbers do not depend on the thread count.
    Invalid requests are answered before streaming starts, with a problem document.
    Disconnecting stops the computation. With `attractors`, each value's line is an
    `attractors` line instead (every attractor with a persistent id and its basin fraction,
    plus the ids born and lost), and the SVG shows stacked basin fractions and the
    bifurcation diagram coloured by attractor id.

    Args:
        body (SweepSpec): `POST /v1/sweeps`: a bifurcation sweep of one parameter.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SweepLineAttractors | SweepLineDone | SweepLineError | SweepLinePoint | SweepLineSummary]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: SweepSpec,
) -> (
    Problem
    | SweepLineAttractors
    | SweepLineDone
    | SweepLineError
    | SweepLinePoint
    | SweepLineSummary
    | None
):
    """Run a bifurcation sweep of one parameter.

     Streams `application/x-ndjson`: one `point` line per parameter value in index order, each
    written as soon as it and all before it are computed, then a `done` line; a sweep that
    fails midway ends with an `error` line instead. Points are computed in parallel (or in
    sequence with `continuation: true`); the numbers do not depend on the thread count.
    Invalid requests are answered before streaming starts, with a problem document.
    Disconnecting stops the computation. With `attractors`, each value's line is an
    `attractors` line instead (every attractor with a persistent id and its basin fraction,
    plus the ids born and lost), and the SVG shows stacked basin fractions and the
    bifurcation diagram coloured by attractor id.

    Args:
        body (SweepSpec): `POST /v1/sweeps`: a bifurcation sweep of one parameter.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SweepLineAttractors | SweepLineDone | SweepLineError | SweepLinePoint | SweepLineSummary
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
