from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.spectrum_info_parameters import SpectrumInfoParameters


T = TypeVar("T", bound="SpectrumInfo")


@_attrs_define
class SpectrumInfo:
    """One entry of `GET /v1/track-spectra`.

    Example:
        {'cross_level': 'S_θ(Ω) = (A/b²)·Ω_c²Ω²/((Ω²+Ω_r²)(Ω²+Ω_c²)(Ω²+Ω_s²)), rad²/(rad/m): the track roll angle',
            'name': 'ore-b176-low', 'notes': "Finite at every wavelength, used as published at all of them; the car's rails
            differ by 2s·θ.", 'parameters': {'a_m_rad': 4.032e-07, 'b_m': 0.75, 'omega_c_rad_m': 0.8246, 'omega_r_rad_m':
            0.0206, 'omega_s_rad_m': 0.438}, 'source': 'ORE B176 (ERRI B176) Report No. 1, Utrecht 1989, in the form of the
            ERRI B176 reports and the simulation literature', 'title': 'ORE B176, low level', 'validity_wavelengths_m':
            None, 'vertical': 'S_v(Ω) = A·Ω_c²/((Ω²+Ω_r²)(Ω²+Ω_c²)), m²/(rad/m), one-sided'}

    Attributes:
        name (str): The name to give as `track.spectrum`.
        notes (str): What this implementation does outside that band or where the formula is singular.
        parameters (SpectrumInfoParameters): Parameter values, with units in the keys.
        source (str):
        title (str):
        vertical (str): The published formula of the vertical profile, and of the cross level where given.
        cross_level (None | str | Unset):
        validity_wavelengths_m (list[float] | None | Unset): Wavelengths the source says the spectrum describes, m
            (`null`: not stated).
    """

    name: str
    notes: str
    parameters: SpectrumInfoParameters
    source: str
    title: str
    vertical: str
    cross_level: None | str | Unset = UNSET
    validity_wavelengths_m: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        notes = self.notes

        parameters = self.parameters.to_dict()

        source = self.source

        title = self.title

        vertical = self.vertical

        cross_level: None | str | Unset
        if isinstance(self.cross_level, Unset):
            cross_level = UNSET
        else:
            cross_level = self.cross_level

        validity_wavelengths_m: list[float] | None | Unset
        if isinstance(self.validity_wavelengths_m, Unset):
            validity_wavelengths_m = UNSET
        elif isinstance(self.validity_wavelengths_m, list):
            validity_wavelengths_m = self.validity_wavelengths_m

        else:
            validity_wavelengths_m = self.validity_wavelengths_m

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "notes": notes,
                "parameters": parameters,
                "source": source,
                "title": title,
                "vertical": vertical,
            }
        )
        if cross_level is not UNSET:
            field_dict["cross_level"] = cross_level
        if validity_wavelengths_m is not UNSET:
            field_dict["validity_wavelengths_m"] = validity_wavelengths_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.spectrum_info_parameters import SpectrumInfoParameters  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        notes = d.pop("notes")

        parameters = SpectrumInfoParameters.from_dict(d.pop("parameters"))

        source = d.pop("source")

        title = d.pop("title")

        vertical = d.pop("vertical")

        def _parse_cross_level(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        cross_level = _parse_cross_level(d.pop("cross_level", UNSET))

        def _parse_validity_wavelengths_m(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                validity_wavelengths_m_type_0 = cast(list[float], data)

                return validity_wavelengths_m_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        validity_wavelengths_m = _parse_validity_wavelengths_m(d.pop("validity_wavelengths_m", UNSET))

        spectrum_info = cls(
            name=name,
            notes=notes,
            parameters=parameters,
            source=source,
            title=title,
            vertical=vertical,
            cross_level=cross_level,
            validity_wavelengths_m=validity_wavelengths_m,
        )

        spectrum_info.additional_properties = d
        return spectrum_info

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
