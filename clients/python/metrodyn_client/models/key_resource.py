from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.scope import Scope
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.key_quotas import KeyQuotas
    from ..models.notify_resource import NotifyResource


T = TypeVar("T", bound="KeyResource")


@_attrs_define
class KeyResource:
    """A key as listed: never its token.

    Example:
        {'created_at': '2026-10-01T09:30:00.123Z', 'id': '3f9c2a7b1d04e685', 'last_used_at': None, 'name': 'team-a-ci',
            'notify': {'events': ['study.succeeded'], 'url': 'https://hooks.example.com/metrodyn'}, 'quotas':
            {'max_queued_pieces': None, 'submission_burst': None, 'submissions_per_minute': 30}, 'revoked_at': None,
            'scopes': ['submit', 'read'], 'tenant': 'team-a'}

    Attributes:
        created_at (str):
        id (str): The public part of the token (`mdk_<id>_…`).
        name (str):
        quotas (KeyQuotas): Quotas of the tenant while it submits with a key; `None` takes the server's default.
        scopes (list[Scope]):
        tenant (str): The team whose studies the key submits and sees.
        last_used_at (None | str | Unset): Updated at most once a minute.
        notify (None | NotifyResource | Unset):
        revoked_at (None | str | Unset):
    """

    created_at: str
    id: str
    name: str
    quotas: KeyQuotas
    scopes: list[Scope]
    tenant: str
    last_used_at: None | str | Unset = UNSET
    notify: None | NotifyResource | Unset = UNSET
    revoked_at: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.notify_resource import NotifyResource  # noqa: PLC0415

        created_at = self.created_at

        id = self.id

        name = self.name

        quotas = self.quotas.to_dict()

        scopes = []
        for scopes_item_data in self.scopes:
            scopes_item = scopes_item_data.value
            scopes.append(scopes_item)

        tenant = self.tenant

        last_used_at: None | str | Unset
        if isinstance(self.last_used_at, Unset):
            last_used_at = UNSET
        else:
            last_used_at = self.last_used_at

        notify: dict[str, Any] | None | Unset
        if isinstance(self.notify, Unset):
            notify = UNSET
        elif isinstance(self.notify, NotifyResource):
            notify = self.notify.to_dict()
        else:
            notify = self.notify

        revoked_at: None | str | Unset
        if isinstance(self.revoked_at, Unset):
            revoked_at = UNSET
        else:
            revoked_at = self.revoked_at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "created_at": created_at,
                "id": id,
                "name": name,
                "quotas": quotas,
                "scopes": scopes,
                "tenant": tenant,
            }
        )
        if last_used_at is not UNSET:
            field_dict["last_used_at"] = last_used_at
        if notify is not UNSET:
            field_dict["notify"] = notify
        if revoked_at is not UNSET:
            field_dict["revoked_at"] = revoked_at

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.key_quotas import KeyQuotas  # noqa: PLC0415
        from ..models.notify_resource import NotifyResource  # noqa: PLC0415

        d = dict(src_dict)
        created_at = d.pop("created_at")

        id = d.pop("id")

        name = d.pop("name")

        quotas = KeyQuotas.from_dict(d.pop("quotas"))

        scopes = []
        _scopes = d.pop("scopes")
        for scopes_item_data in _scopes:
            scopes_item = Scope(scopes_item_data)

            scopes.append(scopes_item)

        tenant = d.pop("tenant")

        def _parse_last_used_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        last_used_at = _parse_last_used_at(d.pop("last_used_at", UNSET))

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

        def _parse_revoked_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        revoked_at = _parse_revoked_at(d.pop("revoked_at", UNSET))

        key_resource = cls(
            created_at=created_at,
            id=id,
            name=name,
            quotas=quotas,
            scopes=scopes,
            tenant=tenant,
            last_used_at=last_used_at,
            notify=notify,
            revoked_at=revoked_at,
        )

        key_resource.additional_properties = d
        return key_resource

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
