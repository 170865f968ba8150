from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="RigidBody")


@_attrs_define
class RigidBody:
    """A rigid body with bounce, pitch and roll (kg, kg·m²).

    Attributes:
        mass (float):
        pitch_inertia (float):
        roll_inertia (float):
    """

    mass: float
    pitch_inertia: float
    roll_inertia: float

    def to_dict(self) -> dict[str, Any]:
        mass = self.mass

        pitch_inertia = self.pitch_inertia

        roll_inertia = self.roll_inertia

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mass": mass,
                "pitch_inertia": pitch_inertia,
                "roll_inertia": roll_inertia,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        mass = d.pop("mass")

        pitch_inertia = d.pop("pitch_inertia")

        roll_inertia = d.pop("roll_inertia")

        rigid_body = cls(
            mass=mass,
            pitch_inertia=pitch_inertia,
            roll_inertia=roll_inertia,
        )

        return rigid_body
