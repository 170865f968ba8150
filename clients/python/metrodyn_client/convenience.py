"""A few calls on top of the generated client: submit a study, wait for its end with a
progress callback, fetch its results, CSV and charts; every 4xx or 5xx problem raised as
`ProblemError`.

This file is written by hand: `.ci/clients` regenerates the rest of the package from
openapi/openapi.json and leaves this file as it is.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping
from typing import Any

import httpx

from .api.results import plot as plot_route
from .api.results import results as results_route
from .api.studies import get_study, submit
from .client import AuthenticatedClient, Client
from .models.results_format import ResultsFormat
from .models.study_resource import StudyResource
from .models.study_result import StudyResult
from .models.study_status import StudyStatus

#: The statuses after which a study does not change any more.
FINAL = frozenset({StudyStatus.SUCCEEDED, StudyStatus.FAILED, StudyStatus.CANCELLED})


class ProblemError(Exception):
    """An error answer of the service: its problem details (RFC 9457).

    `field` is the first field the problem names (`vehicle.body.mass`), or None when it names
    none; `errors` lists every `(field, reason)` pair.
    """

    def __init__(self, status: int, problem: Mapping[str, Any]):
        self.status = status
        self.type = str(problem.get("type", "about:blank"))
        self.title = str(problem.get("title", ""))
        self.detail = str(problem.get("detail", ""))
        self.instance = problem.get("instance")
        self.errors = [(str(e.get("field", "")), str(e.get("reason", ""))) for e in problem.get("errors", [])]
        self.field = self.errors[0][0] if self.errors else None
        super().__init__(f"{status} {self.title}: {self.detail}")


class _Verbatim:
    """A study document sent as given. The generated `StudyRequest.from_dict` drops keys it
    does not know, so a misspelt key would run the default study instead of being refused
    by the server with a 422 that names it."""

    def __init__(self, document: Mapping[str, Any]):
        self.document = document

    def to_dict(self) -> Mapping[str, Any]:
        return self.document


def _raise_for_problem(response: httpx.Response | Any) -> None:
    """Raise `ProblemError` for an error answer (a generated `Response` or an httpx one)."""
    status = int(response.status_code)
    if status < 400:
        return
    try:
        body = json.loads(response.content)
    except ValueError:
        body = None
    if not isinstance(body, dict):
        body = {"title": "Error", "detail": response.content.decode(errors="replace")}
    raise ProblemError(status, body)


class Metrodyn:
    """The service at `base_url`; with `token`, every request carries it as a bearer key."""

    def __init__(self, base_url: str, token: str | None = None, timeout_s: float = 30.0):
        timeout = httpx.Timeout(timeout_s)
        if token is None:
            self.client: Client | AuthenticatedClient = Client(base_url=base_url, timeout=timeout)
        else:
            self.client = AuthenticatedClient(base_url=base_url, token=token, timeout=timeout)

    def submit(self, study: Mapping[str, Any], idempotency_key: str | None = None) -> StudyResource:
        """Submit a study document (a dict, as `metrodyn run` reads it); the queued study."""
        kwargs = {} if idempotency_key is None else {"idempotency_key": idempotency_key}
        response = submit.sync_detailed(client=self.client, body=_Verbatim(study), **kwargs)
        _raise_for_problem(response)
        return response.parsed

    def study(self, study_id: str) -> StudyResource:
        response = get_study.sync_detailed(study_id, client=self.client)
        _raise_for_problem(response)
        return response.parsed

    def wait(
        self,
        study_id: str,
        on_progress: Callable[[StudyResource], None] | None = None,
        interval_s: float = 0.5,
        timeout_s: float | None = None,
    ) -> StudyResource:
        """Poll `GET /v1/studies/{id}` until the study has ended; the ended study.

        `on_progress` is called after every poll, the last one included, with the study
        resource: its `status` and `progress` (`pieces_done`, `pieces_running`,
        `pieces_total`, `percent`). A study that failed is returned, not raised: its `error`
        holds the problem. Past `timeout_s`, `TimeoutError`.
        """
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while True:
            study = self.study(study_id)
            if on_progress is not None:
                on_progress(study)
            if study.status in FINAL:
                return study
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"study {study_id} still {study.status.value} after {timeout_s} s")
            time.sleep(interval_s)

    def results(self, study_id: str) -> StudyResult:
        """The results as the generated model (`.to_dict()` gives the JSON document)."""
        response = results_route.sync_detailed(study_id, client=self.client)
        _raise_for_problem(response)
        return response.parsed

    def csv(self, study_id: str) -> str:
        """The results as CSV: one row per speed and variant, units in the header."""
        # The generated call parses every 200 as JSON; its request is reused, the text read here.
        kwargs = results_route._get_kwargs(study_id, format_=ResultsFormat.CSV)
        return self._text(kwargs)

    def plot(self, study_id: str, name: str, **params: Any) -> str:
        """One chart as SVG text: `name` as in docs/results.md (`smoothness.svg`), `params` as the
        generated `metrodyn_client.api.results.plot.sync_detailed` takes them (`speed_kmh=80`)."""
        response = plot_route.sync_detailed(study_id, name, client=self.client, **params)
        _raise_for_problem(response)
        return response.content.decode()

    def _text(self, kwargs: dict[str, Any]) -> str:
        response = self.client.get_httpx_client().request(**kwargs)
        _raise_for_problem(response)
        return response.text


__all__ = ["FINAL", "Metrodyn", "ProblemError"]
