from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="Stop")


@_attrs_define
class Stop:
    """A bump stop: a clearance each way from the static position and a stiffness, with an
    optional cubic (progressive) term: F = k·x + k3·x³ for a penetration x past the clearance.
    The clearances without a stiffness are a declared clearance: not integrated, the car stays
    linear, and its stroke is checked against them.

        Attributes:
            clearance_down_m (float): Clearance in compression, m.
            clearance_up_m (float): Clearance in extension (the upper body moving away from the lower one), m.
            k3_n_m3 (float | None | Unset): Cubic stiffness of the stop, N/m³ (default 0).
            k_n_m (float | None | Unset): Stiffness of the stop, N/m.
    """

    clearance_down_m: float
    clearance_up_m: float
    k3_n_m3: float | None | Unset = UNSET
    k_n_m: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        clearance_down_m = self.clearance_down_m

        clearance_up_m = self.clearance_up_m

        k3_n_m3: float | None | Unset
        if isinstance(self.k3_n_m3, Unset):
            k3_n_m3 = UNSET
        else:
            k3_n_m3 = self.k3_n_m3

        k_n_m: float | None | Unset
        if isinstance(self.k_n_m, Unset):
            k_n_m = UNSET
        else:
            k_n_m = self.k_n_m

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "clearance_down_m": clearance_down_m,
                "clearance_up_m": clearance_up_m,
            }
        )
        if k3_n_m3 is not UNSET:
            field_dict["k3_n_m3"] = k3_n_m3
        if k_n_m is not UNSET:
            field_dict["k_n_m"] = k_n_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        clearance_down_m = d.pop("clearance_down_m")

        clearance_up_m = d.pop("clearance_up_m")

        def _parse_k3_n_m3(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        k3_n_m3 = _parse_k3_n_m3(d.pop("k3_n_m3", UNSET))

        def _parse_k_n_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        k_n_m = _parse_k_n_m(d.pop("k_n_m", UNSET))

        stop = cls(
            clearance_down_m=clearance_down_m,
            clearance_up_m=clearance_up_m,
            k3_n_m3=k3_n_m3,
            k_n_m=k_n_m,
        )

        return stop
