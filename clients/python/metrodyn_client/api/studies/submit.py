from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.study_resource import StudyResource
from ...models.submission import Submission
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: Submission,
    idempotency_key: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/studies",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | StudyResource | None:
    if response.status_code == 202:
        response_202 = StudyResource.from_dict(response.json())

        return response_202

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 429:
        response_429 = Problem.from_dict(response.json())

        return response_429

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Problem | StudyResource]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: Submission,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Problem | StudyResource]:
    """Submit a study.

     The body is the study document of the simulator (the same JSON `metrodyn run` takes;
    `{}` is the paper's study). It is validated in full (including the work it asks for)
    before it is stored; the answer comes once the study is durably queued.

    Args:
        idempotency_key (None | str | Unset):
        body (Submission): The study document (docs/model.md §4) and, beside it, the webhook of
            the study (`notify`, docs/webhooks.md); every field is optional. Unknown fields are
            errors. Example: {'seed': 7, 'speeds_kmh': [40, 70, 100], 'vehicle': {'overrides':
            {'body.mass': 30000}, 'preset': 'metro-81-717'}}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | StudyResource]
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
    client: AuthenticatedClient | Client,
    body: Submission,
    idempotency_key: None | str | Unset = UNSET,
) -> Problem | StudyResource | None:
    """Submit a study.

     The body is the study document of the simulator (the same JSON `metrodyn run` takes;
    `{}` is the paper's study). It is validated in full (including the work it asks for)
    before it is stored; the answer comes once the study is durably queued.

    Args:
        idempotency_key (None | str | Unset):
        body (Submission): The study document (docs/model.md §4) and, beside it, the webhook of
            the study (`notify`, docs/webhooks.md); every field is optional. Unknown fields are
            errors. Example: {'seed': 7, 'speeds_kmh': [40, 70, 100], 'vehicle': {'overrides':
            {'body.mass': 30000}, 'preset': 'metro-81-717'}}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | StudyResource
    """

    return sync_detailed(
        client=client,
        body=body,
        idempotency_key=idempotency_key,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: Submission,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Problem | StudyResource]:
    """Submit a study.

     The body is the study document of the simulator (the same JSON `metrodyn run` takes;
    `{}` is the paper's study). It is validated in full (including the work it asks for)
    before it is stored; the answer comes once the study is durably queued.

    Args:
        idempotency_key (None | str | Unset):
        body (Submission): The study document (docs/model.md §4) and, beside it, the webhook of
            the study (`notify`, docs/webhooks.md); every field is optional. Unknown fields are
            errors. Example: {'seed': 7, 'speeds_kmh': [40, 70, 100], 'vehicle': {'overrides':
            {'body.mass': 30000}, 'preset': 'metro-81-717'}}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | StudyResource]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: Submission,
    idempotency_key: None | str | Unset = UNSET,
) -> Problem | StudyResource | None:
    """Submit a study.

     The body is the study document of the simulator (the same JSON `metrodyn run` takes;
    `{}` is the paper's study). It is validated in full (including the work it asks for)
    before it is stored; the answer comes once the study is durably queued.

    Args:
        idempotency_key (None | str | Unset):
        body (Submission): The study document (docs/model.md §4) and, beside it, the webhook of
            the study (`notify`, docs/webhooks.md); every field is optional. Unknown fields are
            errors. Example: {'seed': 7, 'speeds_kmh': [40, 70, 100], 'vehicle': {'overrides':
            {'body.mass': 30000}, 'preset': 'metro-81-717'}}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | StudyResource
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            idempotency_key=idempotency_key,
        )
    ).parsed
