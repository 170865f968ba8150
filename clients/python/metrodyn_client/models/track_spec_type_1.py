from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.track_spec_type_1_kind import TrackSpecType1Kind
from ..types import UNSET, Unset

T = TypeVar("T", bound="TrackSpecType1")


@_attrs_define
class TrackSpecType1:
    """A harmonic irregularity on both rails (in phase unless a phase is given).

    Attributes:
        amplitude_m (float):
        kind (TrackSpecType1Kind):
        wavelength_m (float):
        right_phase_rad (float | Unset):
    """

    amplitude_m: float
    kind: TrackSpecType1Kind
    wavelength_m: float
    right_phase_rad: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        amplitude_m = self.amplitude_m

        kind = self.kind.value

        wavelength_m = self.wavelength_m

        right_phase_rad = self.right_phase_rad

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "amplitude_m": amplitude_m,
                "kind": kind,
                "wavelength_m": wavelength_m,
            }
        )
        if right_phase_rad is not UNSET:
            field_dict["right_phase_rad"] = right_phase_rad

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        amplitude_m = d.pop("amplitude_m")

        kind = TrackSpecType1Kind(d.pop("kind"))

        wavelength_m = d.pop("wavelength_m")

        right_phase_rad = d.pop("right_phase_rad", UNSET)

        track_spec_type_1 = cls(
            amplitude_m=amplitude_m,
            kind=kind,
            wavelength_m=wavelength_m,
            right_phase_rad=right_phase_rad,
        )

        return track_spec_type_1
