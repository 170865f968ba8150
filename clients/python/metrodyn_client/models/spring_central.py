from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="SpringCentral")


@_attrs_define
class SpringCentral:
    """Central set of the `spring` variant: N/m, N·s/m.

    Attributes:
        c2 (float):
        k2 (float):
    """

    c2: float
    k2: float

    def to_dict(self) -> dict[str, Any]:
        c2 = self.c2

        k2 = self.k2

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "c2": c2,
                "k2": k2,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        c2 = d.pop("c2")

        k2 = d.pop("k2")

        spring_central = cls(
            c2=c2,
            k2=k2,
        )

        return spring_central
