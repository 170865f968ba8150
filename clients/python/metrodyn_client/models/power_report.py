from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.power_point import PowerPoint


T = TypeVar("T", bound="PowerReport")


@_attrs_define
class PowerReport:
    """The power curve of a study (possibly partial).

    Example:
        {'partial': False, 'pieces_done': 14, 'pieces_total': 14, 'power_curve': [{'power_w': 41.2, 'speed_kmh': 40.0},
            {'power_w': 58.9, 'speed_kmh': 50.0}]}

    Attributes:
        partial (bool):
        pieces_done (int):
        pieces_total (int):
        power_curve (list[PowerPoint]): Average absorber power against speed (electromechanical variant).
    """

    partial: bool
    pieces_done: int
    pieces_total: int
    power_curve: list[PowerPoint]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        partial = self.partial

        pieces_done = self.pieces_done

        pieces_total = self.pieces_total

        power_curve = []
        for power_curve_item_data in self.power_curve:
            power_curve_item = power_curve_item_data.to_dict()
            power_curve.append(power_curve_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "partial": partial,
                "pieces_done": pieces_done,
                "pieces_total": pieces_total,
                "power_curve": power_curve,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.power_point import PowerPoint  # noqa: PLC0415

        d = dict(src_dict)
        partial = d.pop("partial")

        pieces_done = d.pop("pieces_done")

        pieces_total = d.pop("pieces_total")

        power_curve = []
        _power_curve = d.pop("power_curve")
        for power_curve_item_data in _power_curve:
            power_curve_item = PowerPoint.from_dict(power_curve_item_data)

            power_curve.append(power_curve_item)

        power_report = cls(
            partial=partial,
            pieces_done=pieces_done,
            pieces_total=pieces_total,
            power_curve=power_curve,
        )

        power_report.additional_properties = d
        return power_report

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
