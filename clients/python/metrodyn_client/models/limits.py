from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="Limits")


@_attrs_define
class Limits:
    """Permissible values (Table 1, eq. 15); every one may be overridden.

    Attributes:
        acceleration_g (float | Unset): Maximum vertical floor acceleration, in g (Table 1: 0.35). Default: 0.35.
        coupler_m (float | Unset): Coupler displacement, m (eq. 15: 0.055). Default: 0.055.
        kdb (float | Unset): Dynamic coefficient of the axle-box sets (Table 1: 0.35). Default: 0.35.
        kdc (float | Unset): Dynamic coefficient of the central sets (Table 1: 0.2). Default: 0.2.
        smoothness (float | Unset): Smoothness coefficient C (Table 1: 3.25). Default: 3.25.
        wheel_unloading (float | Unset): Wheel unloading ΔF/P; informative, does not decide [v] (default 1: the wheel
            lifts). Default: 1.0.
    """

    acceleration_g: float | Unset = 0.35
    coupler_m: float | Unset = 0.055
    kdb: float | Unset = 0.35
    kdc: float | Unset = 0.2
    smoothness: float | Unset = 3.25
    wheel_unloading: float | Unset = 1.0

    def to_dict(self) -> dict[str, Any]:
        acceleration_g = self.acceleration_g

        coupler_m = self.coupler_m

        kdb = self.kdb

        kdc = self.kdc

        smoothness = self.smoothness

        wheel_unloading = self.wheel_unloading

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if acceleration_g is not UNSET:
            field_dict["acceleration_g"] = acceleration_g
        if coupler_m is not UNSET:
            field_dict["coupler_m"] = coupler_m
        if kdb is not UNSET:
            field_dict["kdb"] = kdb
        if kdc is not UNSET:
            field_dict["kdc"] = kdc
        if smoothness is not UNSET:
            field_dict["smoothness"] = smoothness
        if wheel_unloading is not UNSET:
            field_dict["wheel_unloading"] = wheel_unloading

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        acceleration_g = d.pop("acceleration_g", UNSET)

        coupler_m = d.pop("coupler_m", UNSET)

        kdb = d.pop("kdb", UNSET)

        kdc = d.pop("kdc", UNSET)

        smoothness = d.pop("smoothness", UNSET)

        wheel_unloading = d.pop("wheel_unloading", UNSET)

        limits = cls(
            acceleration_g=acceleration_g,
            coupler_m=coupler_m,
            kdb=kdb,
            kdc=kdc,
            smoothness=smoothness,
            wheel_unloading=wheel_unloading,
        )

        return limits
