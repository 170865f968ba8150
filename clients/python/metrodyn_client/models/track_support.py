from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="TrackSupport")


@_attrs_define
class TrackSupport:
    """Equivalent track and contact support under each wheel: N/m, N·s/m.

    Attributes:
        c3 (float):
        k3 (float):
    """

    c3: float
    k3: float

    def to_dict(self) -> dict[str, Any]:
        c3 = self.c3

        k3 = self.k3

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "c3": c3,
                "k3": k3,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        c3 = d.pop("c3")

        k3 = d.pop("k3")

        track_support = cls(
            c3=c3,
            k3=k3,
        )

        return track_support
