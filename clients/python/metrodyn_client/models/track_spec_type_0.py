from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..models.spectral_psd import SpectralPsd
from ..models.spectrum_name import SpectrumName
from ..models.track_spec_type_0_kind import TrackSpecType0Kind
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.psd_component import PsdComponent


T = TypeVar("T", bound="TrackSpecType0")


@_attrs_define
class TrackSpecType0:
    """Random irregularity of eq. 5 by sliding summation (eq. 6–7).

    Attributes:
        coherence (float | Unset): Coherence γ of the right rail with the left (default 0: independent).
        components (list[PsdComponent] | Unset): Components of eq. 5 (default Table 2).
        kind (TrackSpecType0Kind | Unset):
        mean_mm (float | Unset): Mean irregularity η̄, mm (default 0).
        spectral_psd (SpectralPsd | Unset):
        spectrum (SpectrumName | Unset): Names of the spectra a random track may take (`"track": {"spectrum": …}`).
        variance_mm2 (float | Unset): S², mm² (default 13.01).
        weights (int | Unset): Number of weights 2M (default 9600, the paper's).
    """

    coherence: float | Unset = UNSET
    components: list[PsdComponent] | Unset = UNSET
    kind: TrackSpecType0Kind | Unset = UNSET
    mean_mm: float | Unset = UNSET
    spectral_psd: SpectralPsd | Unset = UNSET
    spectrum: SpectrumName | Unset = UNSET
    variance_mm2: float | Unset = UNSET
    weights: int | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        coherence = self.coherence

        components: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.components, Unset):
            components = []
            for components_item_data in self.components:
                components_item = components_item_data.to_dict()
                components.append(components_item)

        kind: str | Unset = UNSET
        if not isinstance(self.kind, Unset):
            kind = self.kind.value

        mean_mm = self.mean_mm

        spectral_psd: str | Unset = UNSET
        if not isinstance(self.spectral_psd, Unset):
            spectral_psd = self.spectral_psd.value

        spectrum: str | Unset = UNSET
        if not isinstance(self.spectrum, Unset):
            spectrum = self.spectrum.value

        variance_mm2 = self.variance_mm2

        weights = self.weights

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if coherence is not UNSET:
            field_dict["coherence"] = coherence
        if components is not UNSET:
            field_dict["components"] = components
        if kind is not UNSET:
            field_dict["kind"] = kind
        if mean_mm is not UNSET:
            field_dict["mean_mm"] = mean_mm
        if spectral_psd is not UNSET:
            field_dict["spectral_psd"] = spectral_psd
        if spectrum is not UNSET:
            field_dict["spectrum"] = spectrum
        if variance_mm2 is not UNSET:
            field_dict["variance_mm2"] = variance_mm2
        if weights is not UNSET:
            field_dict["weights"] = weights

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.psd_component import PsdComponent  # noqa: PLC0415

        d = dict(src_dict)
        coherence = d.pop("coherence", UNSET)

        _components = d.pop("components", UNSET)
        components: list[PsdComponent] | Unset = UNSET
        if _components is not UNSET:
            components = []
            for components_item_data in _components:
                components_item = PsdComponent.from_dict(components_item_data)

                components.append(components_item)

        _kind = d.pop("kind", UNSET)
        kind: TrackSpecType0Kind | Unset
        if isinstance(_kind, Unset):
            kind = UNSET
        else:
            kind = TrackSpecType0Kind(_kind)

        mean_mm = d.pop("mean_mm", UNSET)

        _spectral_psd = d.pop("spectral_psd", UNSET)
        spectral_psd: SpectralPsd | Unset
        if isinstance(_spectral_psd, Unset):
            spectral_psd = UNSET
        else:
            spectral_psd = SpectralPsd(_spectral_psd)

        _spectrum = d.pop("spectrum", UNSET)
        spectrum: SpectrumName | Unset
        if isinstance(_spectrum, Unset):
            spectrum = UNSET
        else:
            spectrum = SpectrumName(_spectrum)

        variance_mm2 = d.pop("variance_mm2", UNSET)

        weights = d.pop("weights", UNSET)

        track_spec_type_0 = cls(
            coherence=coherence,
            components=components,
            kind=kind,
            mean_mm=mean_mm,
            spectral_psd=spectral_psd,
            spectrum=spectrum,
            variance_mm2=variance_mm2,
            weights=weights,
        )

        return track_spec_type_0
