from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="NotifyResource")


@_attrs_define
class NotifyResource:
    """A study's webhook as its submission named it (or its key's default), or a key's default.

    Example:
        {'events': ['study.succeeded', 'study.failed', 'study.cancelled'], 'secret':
            'whsec_MfKQ9r8GKYqrTwjUPD8ILPZIo2LaLaSwYhm6Hl4P5Ys=', 'url': 'https://hooks.example.com/metrodyn'}

    Attributes:
        events (list[str]):
        url (str):
        secret (None | str | Unset): `whsec_` + base64 of the signing key (Standard Webhooks). Shown once, in the answer
            to the POST that made it: keep it. Absent elsewhere (a key's listing, and a study that
            took its key's default, whose secret came with the key).
    """

    events: list[str]
    url: str
    secret: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        events = self.events

        url = self.url

        secret: None | str | Unset
        if isinstance(self.secret, Unset):
            secret = UNSET
        else:
            secret = self.secret

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "events": events,
                "url": url,
            }
        )
        if secret is not UNSET:
            field_dict["secret"] = secret

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        events = cast(list[str], d.pop("events"))

        url = d.pop("url")

        def _parse_secret(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        secret = _parse_secret(d.pop("secret", UNSET))

        notify_resource = cls(
            events=events,
            url=url,
            secret=secret,
        )

        notify_resource.additional_properties = d
        return notify_resource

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
