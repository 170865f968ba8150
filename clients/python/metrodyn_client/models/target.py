from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Target")


@_attrs_define
class Target:
    """A measured or published figure to match.

    Example:
        {'indicator': 'power_total', 'speed_kmh': 60, 'value': 46}

    Attributes:
        indicator (str):
        speed_kmh (float):
        value (float): The figure, in the unit of the indicator; not zero (the deviation is relative).
    """

    indicator: str
    speed_kmh: float
    value: float

    def to_dict(self) -> dict[str, Any]:
        indicator = self.indicator

        speed_kmh = self.speed_kmh

        value = self.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "indicator": indicator,
                "speed_kmh": speed_kmh,
                "value": value,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        indicator = d.pop("indicator")

        speed_kmh = d.pop("speed_kmh")

        value = d.pop("value")

        target = cls(
            indicator=indicator,
            speed_kmh=speed_kmh,
            value=value,
        )

        return target
