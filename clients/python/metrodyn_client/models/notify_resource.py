from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="NotifyResource")


@_attrs_define
class NotifyResource:
    """A study's webhook as its submission named it, with the secret its events are signed with.

    Example:
        {'events': ['study.succeeded', 'study.failed', 'study.cancelled'], 'secret':
            'whsec_MfKQ9r8GKYqrTwjUPD8ILPZIo2LaLaSwYhm6Hl4P5Ys=', 'url': 'https://hooks.example.com/metrodyn'}

    Attributes:
        events (list[str]):
        secret (str): `whsec_` + base64 of the signing key (Standard Webhooks). Shown once: keep it.
        url (str):
    """

    events: list[str]
    secret: str
    url: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        events = self.events

        secret = self.secret

        url = self.url

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "events": events,
                "secret": secret,
                "url": url,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        events = cast(list[str], d.pop("events"))

        secret = d.pop("secret")

        url = d.pop("url")

        notify_resource = cls(
            events=events,
            secret=secret,
            url=url,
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
