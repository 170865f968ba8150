from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Residual")


@_attrs_define
class Residual:
    """
    Attributes:
        indicator (str):
        model (float):
        relative (float): (model − target)/target.
        speed_kmh (float):
        target (float):
    """

    indicator: str
    model: float
    relative: float
    speed_kmh: float
    target: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        indicator = self.indicator

        model = self.model

        relative = self.relative

        speed_kmh = self.speed_kmh

        target = self.target

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "indicator": indicator,
                "model": model,
                "relative": relative,
                "speed_kmh": speed_kmh,
                "target": target,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        indicator = d.pop("indicator")

        model = d.pop("model")

        relative = d.pop("relative")

        speed_kmh = d.pop("speed_kmh")

        target = d.pop("target")

        residual = cls(
            indicator=indicator,
            model=model,
            relative=relative,
            speed_kmh=speed_kmh,
            target=target,
        )

        residual.additional_properties = d
        return residual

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
