from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="WheelSeries")


@_attrs_define
class WheelSeries:
    """A wheel's contact force per bin: the contact law's force on the rail (C_H·δ^{3/2} or
    k3·δ, the static load and its dynamic part), 0 while the wheel is off the rail.

        Attributes:
            force_max_n (list[float]):
            force_min_n (list[float]):
            wheel (str): `1L` … `4R`.
    """

    force_max_n: list[float]
    force_min_n: list[float]
    wheel: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        force_max_n = self.force_max_n

        force_min_n = self.force_min_n

        wheel = self.wheel

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "force_max_n": force_max_n,
                "force_min_n": force_min_n,
                "wheel": wheel,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        force_max_n = cast(list[float], d.pop("force_max_n"))

        force_min_n = cast(list[float], d.pop("force_min_n"))

        wheel = d.pop("wheel")

        wheel_series = cls(
            force_max_n=force_max_n,
            force_min_n=force_min_n,
            wheel=wheel,
        )

        wheel_series.additional_properties = d
        return wheel_series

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
