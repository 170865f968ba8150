from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.event_type import EventType
from ..types import UNSET, Unset

T = TypeVar("T", bound="NotifyRequest")


@_attrs_define
class NotifyRequest:
    """Where the study's events go (docs/webhooks.md), or, on a key, those of its studies that
    name none. The answer to the POST carries the secret they are signed with, once.

        Example:
            {'events': ['study.succeeded', 'study.failed'], 'url': 'https://hooks.example.com/metrodyn'}

        Attributes:
            url (str): `https`, or `http` to a host the operator allows; never to a loopback, link-local,
                private or metadata address unless the operator allows it.
            events (list[EventType] | None | Unset): Default (absent or `null`): `study.succeeded`, `study.failed`,
                `study.cancelled`.
    """

    url: str
    events: list[EventType] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        url = self.url

        events: list[str] | None | Unset
        if isinstance(self.events, Unset):
            events = UNSET
        elif isinstance(self.events, list):
            events = []
            for events_type_0_item_data in self.events:
                events_type_0_item = events_type_0_item_data.value
                events.append(events_type_0_item)

        else:
            events = self.events

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "url": url,
            }
        )
        if events is not UNSET:
            field_dict["events"] = events

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        url = d.pop("url")

        def _parse_events(data: object) -> list[EventType] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                events_type_0 = []
                _events_type_0 = data
                for events_type_0_item_data in _events_type_0:
                    events_type_0_item = EventType(events_type_0_item_data)

                    events_type_0.append(events_type_0_item)

                return events_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[EventType] | None | Unset, data)

        events = _parse_events(d.pop("events", UNSET))

        notify_request = cls(
            url=url,
            events=events,
        )

        return notify_request
