from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.key_resource import KeyResource
    from ..models.notify_resource import NotifyResource


T = TypeVar("T", bound="CreatedKey")


@_attrs_define
class CreatedKey:
    """The key just made, with its token: shown this once, never again.

    Attributes:
        key (KeyResource): A key as listed: never its token. Example: {'created_at': '2026-10-01T09:30:00.123Z', 'id':
            '3f9c2a7b1d04e685', 'last_used_at': None, 'name': 'team-a-ci', 'notify': {'events': ['study.succeeded'], 'url':
            'https://hooks.example.com/metrodyn'}, 'quotas': {'max_queued_pieces': None, 'submission_burst': None,
            'submissions_per_minute': 30}, 'revoked_at': None, 'scopes': ['submit', 'read'], 'tenant': 'team-a'}.
        token (str): `mdk_…`: send as `Authorization: Bearer <token>`.
        notify (None | NotifyResource | Unset):
    """

    key: KeyResource
    token: str
    notify: None | NotifyResource | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.notify_resource import NotifyResource  # noqa: PLC0415

        key = self.key.to_dict()

        token = self.token

        notify: dict[str, Any] | None | Unset
        if isinstance(self.notify, Unset):
            notify = UNSET
        elif isinstance(self.notify, NotifyResource):
            notify = self.notify.to_dict()
        else:
            notify = self.notify

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "key": key,
                "token": token,
            }
        )
        if notify is not UNSET:
            field_dict["notify"] = notify

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.key_resource import KeyResource  # noqa: PLC0415
        from ..models.notify_resource import NotifyResource  # noqa: PLC0415

        d = dict(src_dict)
        key = KeyResource.from_dict(d.pop("key"))

        token = d.pop("token")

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

        created_key = cls(
            key=key,
            token=token,
            notify=notify,
        )

        created_key.additional_properties = d
        return created_key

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
