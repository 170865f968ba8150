from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Wheelset")


@_attrs_define
class Wheelset:
    """A wheelset: bounce and roll only (kg, kg·m²).

    Attributes:
        mass (float):
        roll_inertia (float):
    """

    mass: float
    roll_inertia: float

    def to_dict(self) -> dict[str, Any]:
        mass = self.mass

        roll_inertia = self.roll_inertia

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mass": mass,
                "roll_inertia": roll_inertia,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        mass = d.pop("mass")

        roll_inertia = d.pop("roll_inertia")

        wheelset = cls(
            mass=mass,
            roll_inertia=roll_inertia,
        )

        return wheelset
