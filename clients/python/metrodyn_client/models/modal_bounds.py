from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.modal_table import ModalTable


T = TypeVar("T", bound="ModalBounds")


@_attrs_define
class ModalBounds:
    """The two passive cars that bound a controlled variant: the electromechanical car with
    R_n = `r_min_ohm` and with R_n = `r_max_ohm` (each table says so in `control_law`, `bound`
    and `r_n_ohm`).

        Attributes:
            r_max (ModalTable): The modal analysis of one variant (docs/model.md §6), or of one of the two passive cars
                that bound a controlled variant (docs/control.md §3): then `variant` is
                `electromechanical`, and `control_law`, `bound` and `r_n_ohm` say which.
            r_min (ModalTable): The modal analysis of one variant (docs/model.md §6), or of one of the two passive cars
                that bound a controlled variant (docs/control.md §3): then `variant` is
                `electromechanical`, and `control_law`, `bound` and `r_n_ohm` say which.
    """

    r_max: ModalTable
    r_min: ModalTable
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        r_max = self.r_max.to_dict()

        r_min = self.r_min.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "r_max": r_max,
                "r_min": r_min,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.modal_table import ModalTable  # noqa: PLC0415

        d = dict(src_dict)
        r_max = ModalTable.from_dict(d.pop("r_max"))

        r_min = ModalTable.from_dict(d.pop("r_min"))

        modal_bounds = cls(
            r_max=r_max,
            r_min=r_min,
        )

        modal_bounds.additional_properties = d
        return modal_bounds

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
