from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Links")


@_attrs_define
class Links:
    """Where the related resources are.

    Example:
        {'cancel': '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/cancel', 'events':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/events', 'power':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/power', 'results':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/results', 'self':
            '/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b'}

    Attributes:
        cancel (str):
        events (str):
        power (str):
        results (str):
        self_ (str):
    """

    cancel: str
    events: str
    power: str
    results: str
    self_: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cancel = self.cancel

        events = self.events

        power = self.power

        results = self.results

        self_ = self.self_

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cancel": cancel,
                "events": events,
                "power": power,
                "results": results,
                "self": self_,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cancel = d.pop("cancel")

        events = d.pop("events")

        power = d.pop("power")

        results = d.pop("results")

        self_ = d.pop("self")

        links = cls(
            cancel=cancel,
            events=events,
            power=power,
            results=results,
            self_=self_,
        )

        links.additional_properties = d
        return links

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
