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
            c_h (float | None | Unset): Hertz constant, N/m^1.5; by default the one whose tangent stiffness at the static
                wheel
                load is k3 (see `hertz_constant`).
    """

    law: ContactLaw
    c_h: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        law = self.law.value

        c_h: float | None | Unset
        if isinstance(self.c_h, Unset):
            c_h = UNSET
        else:
            c_h = self.c_h

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "law": law,
            }
        )
        if c_h is not UNSET:
            field_dict["c_h"] = c_h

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

        contact = cls(
            law=law,
            c_h=c_h,
        )

        return contact
