from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.key_resource import KeyResource


T = TypeVar("T", bound="CreatedKey")


@_attrs_define
class CreatedKey:
    """The key just made, with its token: shown this once, never again.

    Attributes:
        key (KeyResource): A key as listed: never its token. Example: {'created_at': '2026-10-01T09:30:00.123Z', 'id':
            '3f9c2a7b1d04e685', 'last_used_at': None, 'name': 'team-a-ci', 'quotas': {'max_queued_pieces': None,
            'submission_burst': None, 'submissions_per_minute': 30}, 'revoked_at': None, 'scopes': ['submit', 'read'],
            'tenant': 'team-a'}.
        token (str): `mdk_…`: send as `Authorization: Bearer <token>`.
    """

    key: KeyResource
    token: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        key = self.key.to_dict()

        token = self.token

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "key": key,
                "token": token,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.key_resource import KeyResource  # noqa: PLC0415

        d = dict(src_dict)
        key = KeyResource.from_dict(d.pop("key"))

        token = d.pop("token")

        created_key = cls(
            key=key,
            token=token,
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
