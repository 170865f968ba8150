from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Geometry")


@_attrs_define
class Geometry:
    """Geometry in metres: pivots at x = ±l, wheelsets at ±l ± a, springs at y = ±b1 (primary),
    ±b2 (central), wheels at ±s, couplers at x = ±l_c.

        Attributes:
            a (float):
            b1 (float):
            b2 (float):
            l (float):
            l_c (float):
            s (float):
    """

    a: float
    b1: float
    b2: float
    l: float
    l_c: float
    s: float

    def to_dict(self) -> dict[str, Any]:
        a = self.a

        b1 = self.b1

        b2 = self.b2

        l = self.l

        l_c = self.l_c

        s = self.s

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "a": a,
                "b1": b1,
                "b2": b2,
                "l": l,
                "l_c": l_c,
                "s": s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        a = d.pop("a")

        b1 = d.pop("b1")

        b2 = d.pop("b2")

        l = d.pop("l")

        l_c = d.pop("l_c")

        s = d.pop("s")

        geometry = cls(
            a=a,
            b1=b1,
            b2=b2,
            l=l,
            l_c=l_c,
            s=s,
        )

        return geometry
