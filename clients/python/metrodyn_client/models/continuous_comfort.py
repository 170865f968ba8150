from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ContinuousComfort")


@_attrs_define
class ContinuousComfort:
    """The continuous comfort C_Cz(t) of EN 12299, vertical: the r.m.s. of the Wb-weighted floor
    acceleration over the 5 s window ending at t, every `step_s` from the first whole window
    on, of the first realization (every variant at a speed runs on its rails: the curves of a
    study's variants are one ride). Value k is at t = `start_s` + k·`step_s`, from the
    record's start (the end of the warm-up).

        Attributes:
            cc_z1 (list[float]): C_Cz(t) above pivot 1 (the body point of `zdd1`), m/s².
            cc_z2 (list[float]): C_Cz(t) above pivot 2 (the body point of `zdd2`), m/s².
            start_s (float): Time of the first value: the end of the first whole window, s.
            step_s (float): Time between two values, s (0.5, to within the time step).
    """

    cc_z1: list[float]
    cc_z2: list[float]
    start_s: float
    step_s: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cc_z1 = self.cc_z1

        cc_z2 = self.cc_z2

        start_s = self.start_s

        step_s = self.step_s

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cc_z1": cc_z1,
                "cc_z2": cc_z2,
                "start_s": start_s,
                "step_s": step_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cc_z1 = cast(list[float], d.pop("cc_z1"))

        cc_z2 = cast(list[float], d.pop("cc_z2"))

        start_s = d.pop("start_s")

        step_s = d.pop("step_s")

        continuous_comfort = cls(
            cc_z1=cc_z1,
            cc_z2=cc_z2,
            start_s=start_s,
            step_s=step_s,
        )

        continuous_comfort.additional_properties = d
        return continuous_comfort

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
