from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="ElectromechanicalCentral")


@_attrs_define
class ElectromechanicalCentral:
    """Central set of the `electromechanical` variant: spring, parasitic damping and the machine
    (k_e in N/A = V·s/m, resistances in Ω, inductance in H).

        Attributes:
            c2 (float):
            k2 (float):
            k_e (float):
            l_a (float):
            r_a (float):
            r_n (float):
            i_max_a (float | None | Unset): Current limit of the machine, A (docs/nonlinear.md §1): off when absent.
    """

    c2: float
    k2: float
    k_e: float
    l_a: float
    r_a: float
    r_n: float
    i_max_a: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        c2 = self.c2

        k2 = self.k2

        k_e = self.k_e

        l_a = self.l_a

        r_a = self.r_a

        r_n = self.r_n

        i_max_a: float | None | Unset
        if isinstance(self.i_max_a, Unset):
            i_max_a = UNSET
        else:
            i_max_a = self.i_max_a

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "c2": c2,
                "k2": k2,
                "k_e": k_e,
                "l_a": l_a,
                "r_a": r_a,
                "r_n": r_n,
            }
        )
        if i_max_a is not UNSET:
            field_dict["i_max_a"] = i_max_a

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        c2 = d.pop("c2")

        k2 = d.pop("k2")

        k_e = d.pop("k_e")

        l_a = d.pop("l_a")

        r_a = d.pop("r_a")

        r_n = d.pop("r_n")

        def _parse_i_max_a(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        i_max_a = _parse_i_max_a(d.pop("i_max_a", UNSET))

        electromechanical_central = cls(
            c2=c2,
            k2=k2,
            k_e=k_e,
            l_a=l_a,
            r_a=r_a,
            r_n=r_n,
            i_max_a=i_max_a,
        )

        return electromechanical_central
