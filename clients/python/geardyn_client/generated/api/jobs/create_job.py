from __future__ import annotations

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.job_document import JobDocument
from ...models.job_submission import JobSubmission
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: JobSubmission,
    idempotency_key: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/jobs",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> JobDocument | Problem | None:
    if response.status_code == 200:
        response_200 = JobDocument.from_dict(response.json())

        return response_200

    if response.status_code == 202:
        response_202 = JobDocument.from_dict(response.json())

        return response_202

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
) -> Response[JobDocument | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: JobSubmission,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[JobDocument | Problem]:
    """Submit a job.

     Validates `spec` exactly as the synchronous endpoint of `kind` does (the same problems,
    with fields under `spec.`), stores the job and answers `202` with its document and
    `Location`; the job then runs in the background and survives restarts of the service.
    A request whose result is cached is answered with a job that has already succeeded.
    With `Idempotency-Key`, the same key and body give the same job (`200`), the same key
    with another body a `422` naming the header.

    Args:
        idempotency_key (None | str | Unset):
        body (JobSubmission): A job submission.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobDocument | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: JobSubmission,
    idempotency_key: None | str | Unset = UNSET,
) -> JobDocument | Problem | None:
    """Submit a job.

     Validates `spec` exactly as the synchronous endpoint of `kind` does (the same problems,
    with fields under `spec.`), stores the job and answers `202` with its document and
    `Location`; the job then runs in the background and survives restarts of the service.
    A request whose result is cached is answered with a job that has already succeeded.
    With `Idempotency-Key`, the same key and body give the same job (`200`), the same key
    with another body a `422` naming the header.

    Args:
        idempotency_key (None | str | Unset):
        body (JobSubmission): A job submission.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobDocument | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
        idempotency_key=idempotency_key,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: JobSubmission,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[JobDocument | Problem]:
    """Submit a job.

     Validates `spec` exactly as the synchronous endpoint of `kind` does (the same problems,
    with fields under `spec.`), stores the job and answers `202` with its document and
    `Location`; the job then runs in the background and survives restarts of the service.
    A request whose result is cached is answered with a job that has already succeeded.
    With `Idempotency-Key`, the same key and body give the same job (`200`), the same key
    with another body a `422` naming the header.

    Args:
        idempotency_key (None | str | Unset):
        body (JobSubmission): A job submission.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobDocument | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: JobSubmission,
    idempotency_key: None | str | Unset = UNSET,
) -> JobDocument | Problem | None:
    """Submit a job.

     Validates `spec` exactly as the synchronous endpoint of `kind` does (the same problems,
    with fields under `spec.`), stores the job and answers `202` with its document and
    `Location`; the job then runs in the background and survives restarts of the service.
    A request whose result is cached is answered with a job that has already succeeded.
    With `Idempotency-Key`, the same key and body give the same job (`200`), the same key
    with another body a `422` naming the header.

    Args:
        idempotency_key (None | str | Unset):
        body (JobSubmission): A job submission.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobDocument | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            idempotency_key=idempotency_key,
        )
    ).parsed
