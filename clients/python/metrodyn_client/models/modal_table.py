from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.rn_bound import RnBound
from ..models.variant import Variant
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.damped_mode import DampedMode
    from ..models.kind_frequency import KindFrequency
    from ..models.natural_mode import NaturalMode
    from ..models.partial_frequency import PartialFrequency
    from ..models.resonant_speed import ResonantSpeed


T = TypeVar("T", bound="ModalTable")


@_attrs_define
class ModalTable:
    """The modal analysis of one variant (docs/model.md §6), or of one of the two passive cars
    that bound a controlled variant (docs/control.md §3): then `variant` is
    `electromechanical`, and `control_law`, `bound` and `r_n_ohm` say which.

        Attributes:
            by_kind (list[KindFrequency]): Mean frequency per mechanical kind, in the order of Table 3 (kinds without a mode
                are left out).
            damped (list[DampedMode]): Damped modes, ascending in |λ|; the absorber-circuit modes are the real eigenvalues
                near −(R_a + R_n)/L_a.
            natural (list[NaturalMode]): The 17 undamped natural modes, ascending in frequency.
            partial (list[PartialFrequency]): Partial frequencies of the 17 coordinates, in coordinate order.
            resonant_speeds (list[ResonantSpeed]): Every body mode against every spectral peak with ω_j > 0.
            variant (Variant): Suspension variant of the central stage (docs/model.md §2).
            bound (None | RnBound | Unset):
            control_law (None | str | Unset):
            r_n_ohm (float | None | Unset): The load resistance R_n of the car analysed, Ω (the cars with absorbers).
    """

    by_kind: list[KindFrequency]
    damped: list[DampedMode]
    natural: list[NaturalMode]
    partial: list[PartialFrequency]
    resonant_speeds: list[ResonantSpeed]
    variant: Variant
    bound: None | RnBound | Unset = UNSET
    control_law: None | str | Unset = UNSET
    r_n_ohm: float | None | Unset = UNSET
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

        variant = self.variant.value

        bound: None | str | Unset
        if isinstance(self.bound, Unset):
            bound = UNSET
        elif isinstance(self.bound, RnBound):
            bound = self.bound.value
        else:
            bound = self.bound

        control_law: None | str | Unset
        if isinstance(self.control_law, Unset):
            control_law = UNSET
        else:
            control_law = self.control_law

        r_n_ohm: float | None | Unset
        if isinstance(self.r_n_ohm, Unset):
            r_n_ohm = UNSET
        else:
            r_n_ohm = self.r_n_ohm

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
        if bound is not UNSET:
            field_dict["bound"] = bound
        if control_law is not UNSET:
            field_dict["control_law"] = control_law
        if r_n_ohm is not UNSET:
            field_dict["r_n_ohm"] = r_n_ohm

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

        variant = Variant(d.pop("variant"))

        def _parse_bound(data: object) -> None | RnBound | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                bound_type_0 = RnBound(data)

                return bound_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RnBound | Unset, data)

        bound = _parse_bound(d.pop("bound", UNSET))

        def _parse_control_law(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        control_law = _parse_control_law(d.pop("control_law", UNSET))

        def _parse_r_n_ohm(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        r_n_ohm = _parse_r_n_ohm(d.pop("r_n_ohm", UNSET))

        modal_table = cls(
            by_kind=by_kind,
            damped=damped,
            natural=natural,
            partial=partial,
            resonant_speeds=resonant_speeds,
            variant=variant,
            bound=bound,
            control_law=control_law,
            r_n_ohm=r_n_ohm,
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
