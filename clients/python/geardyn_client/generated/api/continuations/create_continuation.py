from __future__ import annotations

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.continuation_line_bifurcation import ContinuationLineBifurcation
from ...models.continuation_line_branch_end import ContinuationLineBranchEnd
from ...models.continuation_line_curve_point import ContinuationLineCurvePoint
from ...models.continuation_line_done import ContinuationLineDone
from ...models.continuation_line_error import ContinuationLineError
from ...models.continuation_line_point import ContinuationLinePoint
from ...models.continuation_spec import ContinuationSpec
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: ContinuationSpec,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/continuations",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> (
    ContinuationLineBifurcation
    | ContinuationLineBranchEnd
    | ContinuationLineCurvePoint
    | ContinuationLineDone
    | ContinuationLineError
    | ContinuationLinePoint
    | Problem
    | None
):
    if response.status_code == 200:

        def _parse_response_200(
            data: object,
        ) -> (
            ContinuationLineBifurcation
            | ContinuationLineBranchEnd
            | ContinuationLineCurvePoint
            | ContinuationLineDone
            | ContinuationLineError
            | ContinuationLinePoint
        ):
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_continuation_line_type_0 = (
                    ContinuationLinePoint.from_dict(data)
                )

                return componentsschemas_continuation_line_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_continuation_line_type_1 = (
                    ContinuationLineBifurcation.from_dict(data)
                )

                return componentsschemas_continuation_line_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_continuation_line_type_2 = (
                    ContinuationLineBranchEnd.from_dict(data)
                )

                return componentsschemas_continuation_line_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_continuation_line_type_3 = (
                    ContinuationLineCurvePoint.from_dict(data)
                )

                return componentsschemas_continuation_line_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_continuation_line_type_4 = (
                    ContinuationLineDone.from_dict(data)
                )

                return componentsschemas_continuation_line_type_4
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_continuation_line_type_5 = (
                ContinuationLineError.from_dict(data)
            )

            return componentsschemas_continuation_line_type_5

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
    ContinuationLineBifurcation
    | ContinuationLineBranchEnd
    | ContinuationLineCurvePoint
    | ContinuationLineDone
    | ContinuationLineError
    | ContinuationLinePoint
    | Problem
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
    body: ContinuationSpec,
) -> Response[
    ContinuationLineBifurcation
    | ContinuationLineBranchEnd
    | ContinuationLineCurvePoint
    | ContinuationLineDone
    | ContinuationLineError
    | ContinuationLinePoint
    | Problem
]:
    """Follow a periodic orbit (and its bifurcations) in one or two parameters.

     Pseudo-arclength continuation of the fixed points of the p-th iterate of the Poincaré
    map, with the exact monodromy matrix; stable and unstable orbits alike. Streams
    `application/x-ndjson`: `point` lines, a `bifurcation` line where a period doubling,
    fold or grazing is located, `branch-end` lines, `curve-point` lines with `curve`, and a
    final `done` line (or `error`). Invalid requests are answered before streaming starts.
    Disconnecting stops the computation.

    Args:
        body (ContinuationSpec): `POST /v1/continuations`: follow a periodic orbit of the Poincaré
            map in one parameter
            (and, with `curve`, one of its bifurcations in two).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ContinuationLineBifurcation | ContinuationLineBranchEnd | ContinuationLineCurvePoint | ContinuationLineDone | ContinuationLineError | ContinuationLinePoint | Problem]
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
    body: ContinuationSpec,
) -> (
    ContinuationLineBifurcation
    | ContinuationLineBranchEnd
    | ContinuationLineCurvePoint
    | ContinuationLineDone
    | ContinuationLineError
    | ContinuationLinePoint
    | Problem
    | None
):
    """Follow a periodic orbit (and its bifurcations) in one or two parameters.

     Pseudo-arclength continuation of the fixed points of the p-th iterate of the Poincaré
    map, with the exact monodromy matrix; stable and unstable orbits alike. Streams
    `application/x-ndjson`: `point` lines, a `bifurcation` line where a period doubling,
    fold or grazing is located, `branch-end` lines, `curve-point` lines with `curve`, and a
    final `done` line (or `error`). Invalid requests are answered before streaming starts.
    Disconnecting stops the computation.

    Args:
        body (ContinuationSpec): `POST /v1/continuations`: follow a periodic orbit of the Poincaré
            map in one parameter
            (and, with `curve`, one of its bifurcations in two).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ContinuationLineBifurcation | ContinuationLineBranchEnd | ContinuationLineCurvePoint | ContinuationLineDone | ContinuationLineError | ContinuationLinePoint | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: ContinuationSpec,
) -> Response[
    ContinuationLineBifurcation
    | ContinuationLineBranchEnd
    | ContinuationLineCurvePoint
    | ContinuationLineDone
    | ContinuationLineError
    | ContinuationLinePoint
    | Problem
]:
    """Follow a periodic orbit (and its bifurcations) in one or two parameters.

     Pseudo-arclength continuation of the fixed points of the p-th iterate of the Poincaré
    map, with the exact monodromy matrix; stable and unstable orbits alike. Streams
    `application/x-ndjson`: `point` lines, a `bifurcation` line where a period doubling,
    fold or grazing is located, `branch-end` lines, `curve-point` lines with `curve`, and a
    final `done` line (or `error`). Invalid requests are answered before streaming starts.
    Disconnecting stops the computation.

    Args:
        body (ContinuationSpec): `POST /v1/continuations`: follow a periodic orbit of the Poincaré
            map in one parameter
            (and, with `curve`, one of its bifurcations in two).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ContinuationLineBifurcation | ContinuationLineBranchEnd | ContinuationLineCurvePoint | ContinuationLineDone | ContinuationLineError | ContinuationLinePoint | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: ContinuationSpec,
) -> (
    ContinuationLineBifurcation
    | ContinuationLineBranchEnd
    | ContinuationLineCurvePoint
    | ContinuationLineDone
    | ContinuationLineError
    | ContinuationLinePoint
    | Problem
    | None
):
    """Follow a periodic orbit (and its bifurcations) in one or two parameters.

     Pseudo-arclength continuation of the fixed points of the p-th iterate of the Poincaré
    map, with the exact monodromy matrix; stable and unstable orbits alike. Streams
    `application/x-ndjson`: `point` lines, a `bifurcation` line where a period doubling,
    fold or grazing is located, `branch-end` lines, `curve-point` lines with `curve`, and a
    final `done` line (or `error`). Invalid requests are answered before streaming starts.
    Disconnecting stops the computation.

    Args:
        body (ContinuationSpec): `POST /v1/continuations`: follow a periodic orbit of the Poincaré
            map in one parameter
            (and, with `curve`, one of its bifurcations in two).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ContinuationLineBifurcation | ContinuationLineBranchEnd | ContinuationLineCurvePoint | ContinuationLineDone | ContinuationLineError | ContinuationLinePoint | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
