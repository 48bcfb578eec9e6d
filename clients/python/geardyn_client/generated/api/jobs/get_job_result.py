from __future__ import annotations

from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    *,
    from_: int | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["from"] = from_

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/jobs/{id}/result".format(
            id=quote(str(id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Any | Problem | str | None:
    if response.status_code == 200:
        response_200 = cast(str, response.content)
        return response_200

    if response.status_code == 304:
        response_304 = cast(Any, None)
        return response_304

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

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
) -> Response[Any | Problem | str]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient,
    from_: int | Unset = UNSET,
) -> Response[Any | Problem | str]:
    """A job's result.

     The same body the synchronous endpoint gives, by `Accept`: NDJSON (sweeps, impact maps)
    is sent as far as it is stored and then followed until the job ends, like `tail -f`;
    `?from=N` starts at line N. JSON and SVG are ready once the job has succeeded (`409`
    before). A failed job's JSON or SVG is its problem.

    Args:
        id (str):
        from_ (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Problem | str]
    """

    kwargs = _get_kwargs(
        id=id,
        from_=from_,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    *,
    client: AuthenticatedClient,
    from_: int | Unset = UNSET,
) -> Any | Problem | str | None:
    """A job's result.

     The same body the synchronous endpoint gives, by `Accept`: NDJSON (sweeps, impact maps)
    is sent as far as it is stored and then followed until the job ends, like `tail -f`;
    `?from=N` starts at line N. JSON and SVG are ready once the job has succeeded (`409`
    before). A failed job's JSON or SVG is its problem.

    Args:
        id (str):
        from_ (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Problem | str
    """

    return sync_detailed(
        id=id,
        client=client,
        from_=from_,
    ).parsed


async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient,
    from_: int | Unset = UNSET,
) -> Response[Any | Problem | str]:
    """A job's result.

     The same body the synchronous endpoint gives, by `Accept`: NDJSON (sweeps, impact maps)
    is sent as far as it is stored and then followed until the job ends, like `tail -f`;
    `?from=N` starts at line N. JSON and SVG are ready once the job has succeeded (`409`
    before). A failed job's JSON or SVG is its problem.

    Args:
        id (str):
        from_ (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Problem | str]
    """

    kwargs = _get_kwargs(
        id=id,
        from_=from_,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient,
    from_: int | Unset = UNSET,
) -> Any | Problem | str | None:
    """A job's result.

     The same body the synchronous endpoint gives, by `Accept`: NDJSON (sweeps, impact maps)
    is sent as far as it is stored and then followed until the job ends, like `tail -f`;
    `?from=N` starts at line N. JSON and SVG are ready once the job has succeeded (`409`
    before). A failed job's JSON or SVG is its problem.

    Args:
        id (str):
        from_ (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Problem | str
    """

    return (
        await asyncio_detailed(
            id=id,
            client=client,
            from_=from_,
        )
    ).parsed
