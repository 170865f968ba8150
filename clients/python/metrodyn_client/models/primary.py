from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Primary")


@_attrs_define
class Primary:
    """Primary (axle-box) set, per set: N/m, N·s/m.

    Attributes:
        c1 (float):
        k1 (float):
    """

    c1: float
    k1: float

    def to_dict(self) -> dict[str, Any]:
        c1 = self.c1

        k1 = self.k1

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "c1": c1,
                "k1": k1,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        c1 = d.pop("c1")

        k1 = d.pop("k1")

        primary = cls(
            c1=c1,
            k1=k1,
        )

        return primary
