from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Spectra")


@_attrs_define
class Spectra:
    """
    Attributes:
        f_hz (list[float]): Bin centres, Hz.
        floor_psd (list[list[float]]): Floor acceleration above pivot 1 and pivot 2, (m/s²)²/Hz.
        track_filter (list[float] | None | Unset): The truncated sliding-summation filter, |Σ c_j e^{-ijωΔt}|²/ω_c,
            m²/Hz.
        track_generated (list[float] | None | Unset): The generated irregularity of the left rail over the record, m²/Hz
            (time method).
        track_target (list[float] | None | Unset): G(ω, v) of eq. 5, m²/Hz.
    """

    f_hz: list[float]
    floor_psd: list[list[float]]
    track_filter: list[float] | None | Unset = UNSET
    track_generated: list[float] | None | Unset = UNSET
    track_target: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        f_hz = self.f_hz

        floor_psd = []
        for floor_psd_item_data in self.floor_psd:
            floor_psd_item = floor_psd_item_data

            floor_psd.append(floor_psd_item)

        track_filter: list[float] | None | Unset
        if isinstance(self.track_filter, Unset):
            track_filter = UNSET
        elif isinstance(self.track_filter, list):
            track_filter = self.track_filter

        else:
            track_filter = self.track_filter

        track_generated: list[float] | None | Unset
        if isinstance(self.track_generated, Unset):
            track_generated = UNSET
        elif isinstance(self.track_generated, list):
            track_generated = self.track_generated

        else:
            track_generated = self.track_generated

        track_target: list[float] | None | Unset
        if isinstance(self.track_target, Unset):
            track_target = UNSET
        elif isinstance(self.track_target, list):
            track_target = self.track_target

        else:
            track_target = self.track_target

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "f_hz": f_hz,
                "floor_psd": floor_psd,
            }
        )
        if track_filter is not UNSET:
            field_dict["track_filter"] = track_filter
        if track_generated is not UNSET:
            field_dict["track_generated"] = track_generated
        if track_target is not UNSET:
            field_dict["track_target"] = track_target

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        f_hz = cast(list[float], d.pop("f_hz"))

        floor_psd = []
        _floor_psd = d.pop("floor_psd")
        for floor_psd_item_data in _floor_psd:
            floor_psd_item = cast(list[float], floor_psd_item_data)

            floor_psd.append(floor_psd_item)

        def _parse_track_filter(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                track_filter_type_0 = cast(list[float], data)

                return track_filter_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        track_filter = _parse_track_filter(d.pop("track_filter", UNSET))

        def _parse_track_generated(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                track_generated_type_0 = cast(list[float], data)

                return track_generated_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        track_generated = _parse_track_generated(d.pop("track_generated", UNSET))

        def _parse_track_target(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                track_target_type_0 = cast(list[float], data)

                return track_target_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        track_target = _parse_track_target(d.pop("track_target", UNSET))

        spectra = cls(
            f_hz=f_hz,
            floor_psd=floor_psd,
            track_filter=track_filter,
            track_generated=track_generated,
            track_target=track_target,
        )

        spectra.additional_properties = d
        return spectra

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
