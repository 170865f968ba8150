from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.comparison_percent_change import ComparisonPercentChange


T = TypeVar("T", bound="Comparison")


@_attrs_define
class Comparison:
    """(electromechanical − spring)/spring·100 for every indicator both variants have.

    Attributes:
        percent_change (ComparisonPercentChange):
        speed_kmh (float):
    """

    percent_change: ComparisonPercentChange
    speed_kmh: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        percent_change = self.percent_change.to_dict()

        speed_kmh = self.speed_kmh

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "percent_change": percent_change,
                "speed_kmh": speed_kmh,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.comparison_percent_change import ComparisonPercentChange  # noqa: PLC0415

        d = dict(src_dict)
        percent_change = ComparisonPercentChange.from_dict(d.pop("percent_change"))

        speed_kmh = d.pop("speed_kmh")

        comparison = cls(
            percent_change=percent_change,
            speed_kmh=speed_kmh,
        )

        comparison.additional_properties = d
        return comparison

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
