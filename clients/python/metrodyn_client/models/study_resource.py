from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.study_status import StudyStatus
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.links import Links
    from ..models.notify_resource import NotifyResource
    from ..models.problem import Problem
    from ..models.progress import Progress
    from ..models.study_request import StudyRequest


T = TypeVar("T", bound="StudyResource")


@_attrs_define
class StudyResource:
    """A study: its status, progress and (once it failed) the error.

    Example:
        {'cancel_requested': False, 'created_at': '2026-10-01T09:30:00.123Z', 'finished_at': None, 'id':
            '019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b', 'links': {'cancel':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/cancel', 'events':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/events', 'power':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/power', 'results':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/results', 'self':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b'}, 'progress': {'percent': 21.4, 'pieces_done': 3,
            'pieces_running': 2, 'pieces_total': 14}, 'started_at': '2026-10-01T09:30:00.150Z', 'status': 'running'}

    Attributes:
        cancel_requested (bool): Set once the study was cancelled; pieces that were running when it was still finish.
        created_at (str): RFC 3339, UTC.
        id (UUID):
        links (Links): Where the related resources are. Example: {'cancel':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/cancel', 'events':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/events', 'power':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/power', 'results':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/results', 'self':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b'}.
        progress (Progress): Pieces (one speed × variant each) done, running, and in all. Example: {'percent': 21.4,
            'pieces_done': 3, 'pieces_running': 2, 'pieces_total': 14}.
        status (StudyStatus): Lifecycle of a study. `succeeded`, `failed` and `cancelled` are final.
        error (None | Problem | Unset):
        finished_at (None | str | Unset):
        notify (None | NotifyResource | Unset):
        request (None | StudyRequest | Unset):
        started_at (None | str | Unset):
    """

    cancel_requested: bool
    created_at: str
    id: UUID
    links: Links
    progress: Progress
    status: StudyStatus
    error: None | Problem | Unset = UNSET
    finished_at: None | str | Unset = UNSET
    notify: None | NotifyResource | Unset = UNSET
    request: None | StudyRequest | Unset = UNSET
    started_at: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.notify_resource import NotifyResource  # noqa: PLC0415
        from ..models.problem import Problem  # noqa: PLC0415
        from ..models.study_request import StudyRequest  # noqa: PLC0415

        cancel_requested = self.cancel_requested

        created_at = self.created_at

        id = str(self.id)

        links = self.links.to_dict()

        progress = self.progress.to_dict()

        status = self.status.value

        error: dict[str, Any] | None | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        elif isinstance(self.error, Problem):
            error = self.error.to_dict()
        else:
            error = self.error

        finished_at: None | str | Unset
        if isinstance(self.finished_at, Unset):
            finished_at = UNSET
        else:
            finished_at = self.finished_at

        notify: dict[str, Any] | None | Unset
        if isinstance(self.notify, Unset):
            notify = UNSET
        elif isinstance(self.notify, NotifyResource):
            notify = self.notify.to_dict()
        else:
            notify = self.notify

        request: dict[str, Any] | None | Unset
        if isinstance(self.request, Unset):
            request = UNSET
        elif isinstance(self.request, StudyRequest):
            request = self.request.to_dict()
        else:
            request = self.request

        started_at: None | str | Unset
        if isinstance(self.started_at, Unset):
            started_at = UNSET
        else:
            started_at = self.started_at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cancel_requested": cancel_requested,
                "created_at": created_at,
                "id": id,
                "links": links,
                "progress": progress,
                "status": status,
            }
        )
        if error is not UNSET:
            field_dict["error"] = error
        if finished_at is not UNSET:
            field_dict["finished_at"] = finished_at
        if notify is not UNSET:
            field_dict["notify"] = notify
        if request is not UNSET:
            field_dict["request"] = request
        if started_at is not UNSET:
            field_dict["started_at"] = started_at

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.links import Links  # noqa: PLC0415
        from ..models.notify_resource import NotifyResource  # noqa: PLC0415
        from ..models.problem import Problem  # noqa: PLC0415
        from ..models.progress import Progress  # noqa: PLC0415
        from ..models.study_request import StudyRequest  # noqa: PLC0415

        d = dict(src_dict)
        cancel_requested = d.pop("cancel_requested")

        created_at = d.pop("created_at")

        id = UUID(d.pop("id"))

        links = Links.from_dict(d.pop("links"))

        progress = Progress.from_dict(d.pop("progress"))

        status = StudyStatus(d.pop("status"))

        def _parse_error(data: object) -> None | Problem | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                error_type_0 = Problem.from_dict(data)

                return error_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Problem | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

        def _parse_finished_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        finished_at = _parse_finished_at(d.pop("finished_at", UNSET))

        def _parse_notify(data: object) -> None | NotifyResource | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                notify_type_0 = NotifyResource.from_dict(data)

                return notify_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | NotifyResource | Unset, data)

        notify = _parse_notify(d.pop("notify", UNSET))

        def _parse_request(data: object) -> None | StudyRequest | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                request_type_0 = StudyRequest.from_dict(data)

                return request_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StudyRequest | Unset, data)

        request = _parse_request(d.pop("request", UNSET))

        def _parse_started_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        started_at = _parse_started_at(d.pop("started_at", UNSET))

        study_resource = cls(
            cancel_requested=cancel_requested,
            created_at=created_at,
            id=id,
            links=links,
            progress=progress,
            status=status,
            error=error,
            finished_at=finished_at,
            notify=notify,
            request=request,
            started_at=started_at,
        )

        study_resource.additional_properties = d
        return study_resource

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
