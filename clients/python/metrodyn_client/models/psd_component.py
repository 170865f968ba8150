from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="PsdComponent")


@_attrs_define
class PsdComponent:
    """One Gaussian component of eq. 5 (a row of Table 2).

    Attributes:
        a (float): a_j, share of the variance in this peak.
        alpha_rad_m (float): α_j, half-width of the peak at half height, rad/m (Table 2 prints it
            as (rad/s)/(m/s), the same unit).
        omega_rad_m (float): ω_j, position of the peak, rad/m.
    """

    a: float
    alpha_rad_m: float
    omega_rad_m: float

    def to_dict(self) -> dict[str, Any]:
        a = self.a

        alpha_rad_m = self.alpha_rad_m

        omega_rad_m = self.omega_rad_m

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "a": a,
                "alpha_rad_m": alpha_rad_m,
                "omega_rad_m": omega_rad_m,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        a = d.pop("a")

        alpha_rad_m = d.pop("alpha_rad_m")

        omega_rad_m = d.pop("omega_rad_m")

        psd_component = cls(
            a=a,
            alpha_rad_m=alpha_rad_m,
            omega_rad_m=omega_rad_m,
        )

        return psd_component
