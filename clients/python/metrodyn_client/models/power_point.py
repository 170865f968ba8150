from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="PowerPoint")


@_attrs_define
class PowerPoint:
    """
    Attributes:
        power_w (float): Mean power in the load resistances of the four absorbers, W.
        speed_kmh (float):
        max_w (float | None | Unset):
        min_w (float | None | Unset):
    """

    power_w: float
    speed_kmh: float
    max_w: float | None | Unset = UNSET
    min_w: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        power_w = self.power_w

        speed_kmh = self.speed_kmh

        max_w: float | None | Unset
        if isinstance(self.max_w, Unset):
            max_w = UNSET
        else:
            max_w = self.max_w

        min_w: float | None | Unset
        if isinstance(self.min_w, Unset):
            min_w = UNSET
        else:
            min_w = self.min_w

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "power_w": power_w,
                "speed_kmh": speed_kmh,
            }
        )
        if max_w is not UNSET:
            field_dict["max_w"] = max_w
        if min_w is not UNSET:
            field_dict["min_w"] = min_w

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        power_w = d.pop("power_w")

        speed_kmh = d.pop("speed_kmh")

        def _parse_max_w(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_w = _parse_max_w(d.pop("max_w", UNSET))

        def _parse_min_w(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        min_w = _parse_min_w(d.pop("min_w", UNSET))

        power_point = cls(
            power_w=power_w,
            speed_kmh=speed_kmh,
            max_w=max_w,
            min_w=min_w,
        )

        power_point.additional_properties = d
        return power_point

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
