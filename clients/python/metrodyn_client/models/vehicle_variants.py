from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.electromechanical_central import ElectromechanicalCentral
    from ..models.spring_central import SpringCentral


T = TypeVar("T", bound="VehicleVariants")


@_attrs_define
class VehicleVariants:
    """
    Attributes:
        electromechanical (ElectromechanicalCentral): Central set of the `electromechanical` variant: spring, parasitic
            damping and the machine
            (k_e in N/A = V·s/m, resistances in Ω, inductance in H).
        spring (SpringCentral): Central set of the `spring` variant: N/m, N·s/m.
    """

    electromechanical: ElectromechanicalCentral
    spring: SpringCentral

    def to_dict(self) -> dict[str, Any]:
        electromechanical = self.electromechanical.to_dict()

        spring = self.spring.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "electromechanical": electromechanical,
                "spring": spring,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.electromechanical_central import ElectromechanicalCentral  # noqa: PLC0415
        from ..models.spring_central import SpringCentral  # noqa: PLC0415

        d = dict(src_dict)
        electromechanical = ElectromechanicalCentral.from_dict(d.pop("electromechanical"))

        spring = SpringCentral.from_dict(d.pop("spring"))

        vehicle_variants = cls(
            electromechanical=electromechanical,
            spring=spring,
        )

        return vehicle_variants
