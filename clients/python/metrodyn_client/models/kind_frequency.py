from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mode_kind import ModeKind

T = TypeVar("T", bound="KindFrequency")


@_attrs_define
class KindFrequency:
    """Mean natural frequency of the modes of one kind: the number Table 3 is compared with.

    Attributes:
        kind (ModeKind): Kind of motion a mode is labelled with. The eight mechanical labels are those of
            Table 3 (and of `fit.table3_paper_hz` in the preset); "absorber circuit" marks the
            current modes of the electromechanical variant.
        mean_hz (float):
        modes (int): How many modes have this kind (1 per body motion, 2 per bogie motion, 4 per wheelset
            motion for a car like the preset).
    """

    kind: ModeKind
    mean_hz: float
    modes: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        mean_hz = self.mean_hz

        modes = self.modes

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "mean_hz": mean_hz,
                "modes": modes,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = ModeKind(d.pop("kind"))

        mean_hz = d.pop("mean_hz")

        modes = d.pop("modes")

        kind_frequency = cls(
            kind=kind,
            mean_hz=mean_hz,
            modes=modes,
        )

        kind_frequency.additional_properties = d
        return kind_frequency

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
