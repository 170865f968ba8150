from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrackDetails")


@_attrs_define
class TrackDetails:
    """The irregularity a piece ran on; for the random track the generated variance is reported
    beside the target (docs/model.md §3).

        Attributes:
            kind (str):
            filter_variance_mm2 (float | None | Unset): Σ c_j²: the variance the truncated sliding-summation filter
                produces.
            generated_variance_mm2 (float | None | Unset): Sample variance of the generated rails (mean over rails and
                realizations).
            spectrum (None | str | Unset): The standard spectrum the random track was drawn from (absent: the paper's eq.
                5).
            target_variance_mm2 (float | None | Unset):
            weights_2m (int | None | Unset):
    """

    kind: str
    filter_variance_mm2: float | None | Unset = UNSET
    generated_variance_mm2: float | None | Unset = UNSET
    spectrum: None | str | Unset = UNSET
    target_variance_mm2: float | None | Unset = UNSET
    weights_2m: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        filter_variance_mm2: float | None | Unset
        if isinstance(self.filter_variance_mm2, Unset):
            filter_variance_mm2 = UNSET
        else:
            filter_variance_mm2 = self.filter_variance_mm2

        generated_variance_mm2: float | None | Unset
        if isinstance(self.generated_variance_mm2, Unset):
            generated_variance_mm2 = UNSET
        else:
            generated_variance_mm2 = self.generated_variance_mm2

        spectrum: None | str | Unset
        if isinstance(self.spectrum, Unset):
            spectrum = UNSET
        else:
            spectrum = self.spectrum

        target_variance_mm2: float | None | Unset
        if isinstance(self.target_variance_mm2, Unset):
            target_variance_mm2 = UNSET
        else:
            target_variance_mm2 = self.target_variance_mm2

        weights_2m: int | None | Unset
        if isinstance(self.weights_2m, Unset):
            weights_2m = UNSET
        else:
            weights_2m = self.weights_2m

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
            }
        )
        if filter_variance_mm2 is not UNSET:
            field_dict["filter_variance_mm2"] = filter_variance_mm2
        if generated_variance_mm2 is not UNSET:
            field_dict["generated_variance_mm2"] = generated_variance_mm2
        if spectrum is not UNSET:
            field_dict["spectrum"] = spectrum
        if target_variance_mm2 is not UNSET:
            field_dict["target_variance_mm2"] = target_variance_mm2
        if weights_2m is not UNSET:
            field_dict["weights_2m"] = weights_2m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = d.pop("kind")

        def _parse_filter_variance_mm2(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        filter_variance_mm2 = _parse_filter_variance_mm2(d.pop("filter_variance_mm2", UNSET))

        def _parse_generated_variance_mm2(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        generated_variance_mm2 = _parse_generated_variance_mm2(d.pop("generated_variance_mm2", UNSET))

        def _parse_spectrum(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        spectrum = _parse_spectrum(d.pop("spectrum", UNSET))

        def _parse_target_variance_mm2(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        target_variance_mm2 = _parse_target_variance_mm2(d.pop("target_variance_mm2", UNSET))

        def _parse_weights_2m(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        weights_2m = _parse_weights_2m(d.pop("weights_2m", UNSET))

        track_details = cls(
            kind=kind,
            filter_variance_mm2=filter_variance_mm2,
            generated_variance_mm2=generated_variance_mm2,
            spectrum=spectrum,
            target_variance_mm2=target_variance_mm2,
            weights_2m=weights_2m,
        )

        track_details.additional_properties = d
        return track_details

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
