from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mode_kind import ModeKind

T = TypeVar("T", bound="NaturalMode")


@_attrs_define
class NaturalMode:
    """One undamped natural mode of the coupled model.

    Attributes:
        frequency_hz (float):
        kind (ModeKind): Kind of motion a mode is labelled with. The eight mechanical labels are those of
            Table 3 (and of `fit.table3_paper_hz` in the preset); "absorber circuit" marks the
            current modes of the electromechanical variant.
        share (float): Share of the modal kinetic energy in the coordinates of `kind` (0..1).
    """

    frequency_hz: float
    kind: ModeKind
    share: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        frequency_hz = self.frequency_hz

        kind = self.kind.value

        share = self.share

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "frequency_hz": frequency_hz,
                "kind": kind,
                "share": share,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        frequency_hz = d.pop("frequency_hz")

        kind = ModeKind(d.pop("kind"))

        share = d.pop("share")

        natural_mode = cls(
            frequency_hz=frequency_hz,
            kind=kind,
            share=share,
        )

        natural_mode.additional_properties = d
        return natural_mode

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
