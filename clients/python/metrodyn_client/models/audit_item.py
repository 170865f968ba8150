from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="AuditItem")


@_attrs_define
class AuditItem:
    """One entry of the audit log.

    Example:
        {'action': 'study.submit', 'at': '2026-10-01T09:30:00.123Z', 'client': '10.0.0.7:51234', 'detail': '14 pieces',
            'key_id': '3f9c2a7b1d04e685', 'key_name': 'team-a-ci', 'seq': 42, 'target':
            '019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b', 'tenant': 'team-a'}

    Attributes:
        action (str): `study.submit`, `study.cancel`, `study.delete`, `study.purge` (by `--retain-days`),
            `key.create` or `key.revoke`.
        at (str): RFC 3339, UTC.
        client (str): The peer address of the request, `cli`, or `retention` (a purge).
        seq (int): Increasing with time.
        detail (None | str | Unset):
        key_id (None | str | Unset):
        key_name (None | str | Unset): The key that acted; `null` in the open mode or from the command line.
        target (None | str | Unset): The study id or key name acted on.
        tenant (None | str | Unset):
    """

    action: str
    at: str
    client: str
    seq: int
    detail: None | str | Unset = UNSET
    key_id: None | str | Unset = UNSET
    key_name: None | str | Unset = UNSET
    target: None | str | Unset = UNSET
    tenant: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        action = self.action

        at = self.at

        client = self.client

        seq = self.seq

        detail: None | str | Unset
        if isinstance(self.detail, Unset):
            detail = UNSET
        else:
            detail = self.detail

        key_id: None | str | Unset
        if isinstance(self.key_id, Unset):
            key_id = UNSET
        else:
            key_id = self.key_id

        key_name: None | str | Unset
        if isinstance(self.key_name, Unset):
            key_name = UNSET
        else:
            key_name = self.key_name

        target: None | str | Unset
        if isinstance(self.target, Unset):
            target = UNSET
        else:
            target = self.target

        tenant: None | str | Unset
        if isinstance(self.tenant, Unset):
            tenant = UNSET
        else:
            tenant = self.tenant

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "action": action,
                "at": at,
                "client": client,
                "seq": seq,
            }
        )
        if detail is not UNSET:
            field_dict["detail"] = detail
        if key_id is not UNSET:
            field_dict["key_id"] = key_id
        if key_name is not UNSET:
            field_dict["key_name"] = key_name
        if target is not UNSET:
            field_dict["target"] = target
        if tenant is not UNSET:
            field_dict["tenant"] = tenant

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        at = d.pop("at")

        client = d.pop("client")

        seq = d.pop("seq")

        def _parse_detail(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        detail = _parse_detail(d.pop("detail", UNSET))

        def _parse_key_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        key_id = _parse_key_id(d.pop("key_id", UNSET))

        def _parse_key_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        key_name = _parse_key_name(d.pop("key_name", UNSET))

        def _parse_target(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        target = _parse_target(d.pop("target", UNSET))

        def _parse_tenant(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        tenant = _parse_tenant(d.pop("tenant", UNSET))

        audit_item = cls(
            action=action,
            at=at,
            client=client,
            seq=seq,
            detail=detail,
            key_id=key_id,
            key_name=key_name,
            target=target,
            tenant=tenant,
        )

        audit_item.additional_properties = d
        return audit_item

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
