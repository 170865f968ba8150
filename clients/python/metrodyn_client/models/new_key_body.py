from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.scope import Scope
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.notify_request import NotifyRequest


T = TypeVar("T", bound="NewKeyBody")


@_attrs_define
class NewKeyBody:
    """A new key.

    Example:
        {'name': 'team-a-ci', 'scopes': ['submit', 'read'], 'tenant': 'team-a'}

    Attributes:
        name (str): Unique; letters, digits, `.`, `_`, `-`, at most 64.
        scopes (list[Scope]):
        max_queued_pieces (int | None | Unset):
        notify (None | NotifyRequest | Unset):
        submission_burst (int | None | Unset):
        submissions_per_minute (int | None | Unset):
        tenant (None | str | Unset): Default: the name.
    """

    name: str
    scopes: list[Scope]
    max_queued_pieces: int | None | Unset = UNSET
    notify: None | NotifyRequest | Unset = UNSET
    submission_burst: int | None | Unset = UNSET
    submissions_per_minute: int | None | Unset = UNSET
    tenant: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.notify_request import NotifyRequest  # noqa: PLC0415

        name = self.name

        scopes = []
        for scopes_item_data in self.scopes:
            scopes_item = scopes_item_data.value
            scopes.append(scopes_item)

        max_queued_pieces: int | None | Unset
        if isinstance(self.max_queued_pieces, Unset):
            max_queued_pieces = UNSET
        else:
            max_queued_pieces = self.max_queued_pieces

        notify: dict[str, Any] | None | Unset
        if isinstance(self.notify, Unset):
            notify = UNSET
        elif isinstance(self.notify, NotifyRequest):
            notify = self.notify.to_dict()
        else:
            notify = self.notify

        submission_burst: int | None | Unset
        if isinstance(self.submission_burst, Unset):
            submission_burst = UNSET
        else:
            submission_burst = self.submission_burst

        submissions_per_minute: int | None | Unset
        if isinstance(self.submissions_per_minute, Unset):
            submissions_per_minute = UNSET
        else:
            submissions_per_minute = self.submissions_per_minute

        tenant: None | str | Unset
        if isinstance(self.tenant, Unset):
            tenant = UNSET
        else:
            tenant = self.tenant

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "scopes": scopes,
            }
        )
        if max_queued_pieces is not UNSET:
            field_dict["max_queued_pieces"] = max_queued_pieces
        if notify is not UNSET:
            field_dict["notify"] = notify
        if submission_burst is not UNSET:
            field_dict["submission_burst"] = submission_burst
        if submissions_per_minute is not UNSET:
            field_dict["submissions_per_minute"] = submissions_per_minute
        if tenant is not UNSET:
            field_dict["tenant"] = tenant

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.notify_request import NotifyRequest  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        scopes = []
        _scopes = d.pop("scopes")
        for scopes_item_data in _scopes:
            scopes_item = Scope(scopes_item_data)

            scopes.append(scopes_item)

        def _parse_max_queued_pieces(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_queued_pieces = _parse_max_queued_pieces(d.pop("max_queued_pieces", UNSET))

        def _parse_notify(data: object) -> None | NotifyRequest | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                notify_type_0 = NotifyRequest.from_dict(data)

                return notify_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | NotifyRequest | Unset, data)

        notify = _parse_notify(d.pop("notify", UNSET))

        def _parse_submission_burst(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        submission_burst = _parse_submission_burst(d.pop("submission_burst", UNSET))

        def _parse_submissions_per_minute(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        submissions_per_minute = _parse_submissions_per_minute(d.pop("submissions_per_minute", UNSET))

        def _parse_tenant(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        tenant = _parse_tenant(d.pop("tenant", UNSET))

        new_key_body = cls(
            name=name,
            scopes=scopes,
            max_queued_pieces=max_queued_pieces,
            notify=notify,
            submission_burst=submission_burst,
            submissions_per_minute=submissions_per_minute,
            tenant=tenant,
        )

        return new_key_body
