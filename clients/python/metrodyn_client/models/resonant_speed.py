from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mode_kind import ModeKind

T = TypeVar("T", bound="ResonantSpeed")


@_attrs_define
class ResonantSpeed:
    """Resonant speed of a body mode against one peak of the track spectrum (eq. 14).

    Attributes:
        frequency_hz (float):
        kind (ModeKind): Kind of motion a mode is labelled with. The eight mechanical labels are those of
            Table 3 (and of `fit.table3_paper_hz` in the preset); "absorber circuit" marks the
            current modes of the electromechanical variant.
        peak_rad_m (float): Spatial frequency ω_j of the spectral peak, rad/m.
        speed_as_printed_kmh (float): Eq. 14 as the paper prints it, V = 3.6·f/ω_j km/h. It lacks the 2π and is not
            dimensionally consistent (Hz over rad/m is not a speed); kept only to show that
            the paper's ranges (115–207 and 110–196 km/h) follow from neither form.
        speed_kmh (float): V = 2π·f/ω_j, in km/h: the speed at which the peak's wavelength 2π/ω_j is passed
            f times a second.
    """

    frequency_hz: float
    kind: ModeKind
    peak_rad_m: float
    speed_as_printed_kmh: float
    speed_kmh: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        frequency_hz = self.frequency_hz

        kind = self.kind.value

        peak_rad_m = self.peak_rad_m

        speed_as_printed_kmh = self.speed_as_printed_kmh

        speed_kmh = self.speed_kmh

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "frequency_hz": frequency_hz,
                "kind": kind,
                "peak_rad_m": peak_rad_m,
                "speed_as_printed_kmh": speed_as_printed_kmh,
                "speed_kmh": speed_kmh,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        frequency_hz = d.pop("frequency_hz")

        kind = ModeKind(d.pop("kind"))

        peak_rad_m = d.pop("peak_rad_m")

        speed_as_printed_kmh = d.pop("speed_as_printed_kmh")

        speed_kmh = d.pop("speed_kmh")

        resonant_speed = cls(
            frequency_hz=frequency_hz,
            kind=kind,
            peak_rad_m=peak_rad_m,
            speed_as_printed_kmh=speed_as_printed_kmh,
            speed_kmh=speed_kmh,
        )

        resonant_speed.additional_properties = d
        return resonant_speed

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
