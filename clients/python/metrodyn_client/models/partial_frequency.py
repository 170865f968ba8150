from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="PartialFrequency")


@_attrs_define
class PartialFrequency:
    """Partial frequency sqrt(K_ii/M_ii)/2π of one coordinate, all others held.

    Attributes:
        coordinate (str):
        frequency_hz (float):
    """

    coordinate: str
    frequency_hz: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        coordinate = self.coordinate

        frequency_hz = self.frequency_hz

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "coordinate": coordinate,
                "frequency_hz": frequency_hz,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        coordinate = d.pop("coordinate")

        frequency_hz = d.pop("frequency_hz")

        partial_frequency = cls(
            coordinate=coordinate,
            frequency_hz=frequency_hz,
        )

        partial_frequency.additional_properties = d
        return partial_frequency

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
