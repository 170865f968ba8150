from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="StopSeries")


@_attrs_define
class StopSeries:
    """A group of bump stops per bin: the stroke (the sets' extension from the static position,
    the deflection the stops act on; positive in extension) least and greatest over the
    group's sets, and the largest stop force (0 while every stop is open).

        Attributes:
            clearance_down_m (float):
            clearance_up_m (float): The free stroke in extension and in compression, m: a stop closes past
                +`clearance_up_m` or −`clearance_down_m`.
            force_max_n (list[float]):
            stroke_max_m (list[float]):
            stroke_min_m (list[float]):
    """

    clearance_down_m: float
    clearance_up_m: float
    force_max_n: list[float]
    stroke_max_m: list[float]
    stroke_min_m: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        clearance_down_m = self.clearance_down_m

        clearance_up_m = self.clearance_up_m

        force_max_n = self.force_max_n

        stroke_max_m = self.stroke_max_m

        stroke_min_m = self.stroke_min_m

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "clearance_down_m": clearance_down_m,
                "clearance_up_m": clearance_up_m,
                "force_max_n": force_max_n,
                "stroke_max_m": stroke_max_m,
                "stroke_min_m": stroke_min_m,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        clearance_down_m = d.pop("clearance_down_m")

        clearance_up_m = d.pop("clearance_up_m")

        force_max_n = cast(list[float], d.pop("force_max_n"))

        stroke_max_m = cast(list[float], d.pop("stroke_max_m"))

        stroke_min_m = cast(list[float], d.pop("stroke_min_m"))

        stop_series = cls(
            clearance_down_m=clearance_down_m,
            clearance_up_m=clearance_up_m,
            force_max_n=force_max_n,
            stroke_max_m=stroke_max_m,
            stroke_min_m=stroke_min_m,
        )

        stop_series.additional_properties = d
        return stop_series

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
