from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.contact_law import ContactLaw
from ..types import UNSET, Unset

T = TypeVar("T", bound="Contact")


@_attrs_define
class Contact:
    """The wheel–rail contact (field `contact`). Without it the wheel is held on its support by the
    linear, two-sided spring of docs/model.md §1.

        Attributes:
            law (ContactLaw): The wheel–rail contact law (field `contact.law`).
            c_h (float | None | Unset): Hertz constant, N/m^1.5 (`hertz` only); by default Hertz theory's from the two radii
                (see `hertz_constant`).
            rail_head_radius_m (float | None | Unset): The rail head's transverse radius, m (`hertz` only; default 0.3, the
                R65 rail's crown).
            wheel_radius_m (float | None | Unset): The wheel's rolling radius, m (`hertz` only; default 0.39, the 81-717's
                780 mm wheel).
    """

    law: ContactLaw
    c_h: float | None | Unset = UNSET
    rail_head_radius_m: float | None | Unset = UNSET
    wheel_radius_m: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        law = self.law.value

        c_h: float | None | Unset
        if isinstance(self.c_h, Unset):
            c_h = UNSET
        else:
            c_h = self.c_h

        rail_head_radius_m: float | None | Unset
        if isinstance(self.rail_head_radius_m, Unset):
            rail_head_radius_m = UNSET
        else:
            rail_head_radius_m = self.rail_head_radius_m

        wheel_radius_m: float | None | Unset
        if isinstance(self.wheel_radius_m, Unset):
            wheel_radius_m = UNSET
        else:
            wheel_radius_m = self.wheel_radius_m

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "law": law,
            }
        )
        if c_h is not UNSET:
            field_dict["c_h"] = c_h
        if rail_head_radius_m is not UNSET:
            field_dict["rail_head_radius_m"] = rail_head_radius_m
        if wheel_radius_m is not UNSET:
            field_dict["wheel_radius_m"] = wheel_radius_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        law = ContactLaw(d.pop("law"))

        def _parse_c_h(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        c_h = _parse_c_h(d.pop("c_h", UNSET))

        def _parse_rail_head_radius_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        rail_head_radius_m = _parse_rail_head_radius_m(d.pop("rail_head_radius_m", UNSET))

        def _parse_wheel_radius_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        wheel_radius_m = _parse_wheel_radius_m(d.pop("wheel_radius_m", UNSET))

        contact = cls(
            law=law,
            c_h=c_h,
            rail_head_radius_m=rail_head_radius_m,
            wheel_radius_m=wheel_radius_m,
        )

        return contact
