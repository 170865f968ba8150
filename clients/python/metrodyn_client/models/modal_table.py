from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.damped_mode import DampedMode
    from ..models.kind_frequency import KindFrequency
    from ..models.natural_mode import NaturalMode
    from ..models.partial_frequency import PartialFrequency
    from ..models.resonant_speed import ResonantSpeed


T = TypeVar("T", bound="ModalTable")


@_attrs_define
class ModalTable:
    """The modal analysis of one variant (docs/model.md §6).

    Attributes:
        by_kind (list[KindFrequency]): Mean frequency per mechanical kind, in the order of Table 3 (kinds without a mode
            are left out).
        damped (list[DampedMode]): Damped modes, ascending in |λ|; the absorber-circuit modes are the real eigenvalues
            near −(R_a + R_n)/L_a.
        natural (list[NaturalMode]): The 17 undamped natural modes, ascending in frequency.
        partial (list[PartialFrequency]): Partial frequencies of the 17 coordinates, in coordinate order.
        resonant_speeds (list[ResonantSpeed]): Every body mode against every spectral peak with ω_j > 0.
        variant (str): Suspension variant: `spring`, `electromechanical`, or the name of one of the study's
            `control_laws` (`[a-z0-9-]{1,32}`).
    """

    by_kind: list[KindFrequency]
    damped: list[DampedMode]
    natural: list[NaturalMode]
    partial: list[PartialFrequency]
    resonant_speeds: list[ResonantSpeed]
    variant: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        by_kind = []
        for by_kind_item_data in self.by_kind:
            by_kind_item = by_kind_item_data.to_dict()
            by_kind.append(by_kind_item)

        damped = []
        for damped_item_data in self.damped:
            damped_item = damped_item_data.to_dict()
            damped.append(damped_item)

        natural = []
        for natural_item_data in self.natural:
            natural_item = natural_item_data.to_dict()
            natural.append(natural_item)

        partial = []
        for partial_item_data in self.partial:
            partial_item = partial_item_data.to_dict()
            partial.append(partial_item)

        resonant_speeds = []
        for resonant_speeds_item_data in self.resonant_speeds:
            resonant_speeds_item = resonant_speeds_item_data.to_dict()
            resonant_speeds.append(resonant_speeds_item)

        variant = self.variant

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "by_kind": by_kind,
                "damped": damped,
                "natural": natural,
                "partial": partial,
                "resonant_speeds": resonant_speeds,
                "variant": variant,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.damped_mode import DampedMode  # noqa: PLC0415
        from ..models.kind_frequency import KindFrequency  # noqa: PLC0415
        from ..models.natural_mode import NaturalMode  # noqa: PLC0415
        from ..models.partial_frequency import PartialFrequency  # noqa: PLC0415
        from ..models.resonant_speed import ResonantSpeed  # noqa: PLC0415

        d = dict(src_dict)
        by_kind = []
        _by_kind = d.pop("by_kind")
        for by_kind_item_data in _by_kind:
            by_kind_item = KindFrequency.from_dict(by_kind_item_data)

            by_kind.append(by_kind_item)

        damped = []
        _damped = d.pop("damped")
        for damped_item_data in _damped:
            damped_item = DampedMode.from_dict(damped_item_data)

            damped.append(damped_item)

        natural = []
        _natural = d.pop("natural")
        for natural_item_data in _natural:
            natural_item = NaturalMode.from_dict(natural_item_data)

            natural.append(natural_item)

        partial = []
        _partial = d.pop("partial")
        for partial_item_data in _partial:
            partial_item = PartialFrequency.from_dict(partial_item_data)

            partial.append(partial_item)

        resonant_speeds = []
        _resonant_speeds = d.pop("resonant_speeds")
        for resonant_speeds_item_data in _resonant_speeds:
            resonant_speeds_item = ResonantSpeed.from_dict(resonant_speeds_item_data)

            resonant_speeds.append(resonant_speeds_item)

        variant = d.pop("variant")

        modal_table = cls(
            by_kind=by_kind,
            damped=damped,
            natural=natural,
            partial=partial,
            resonant_speeds=resonant_speeds,
            variant=variant,
        )

        modal_table.additional_properties = d
        return modal_table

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
