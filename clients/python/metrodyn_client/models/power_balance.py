from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="PowerBalance")


@_attrs_define
class PowerBalance:
    """The energy balance of the absorbers over a record, summed over the four, W:
    `mechanical_w` (k_e·i·w, taken from the motion) = `load_w` (R_n·i², harvested) + `copper_w`
    (R_a·i²) + `stored_w` (the change of L_a·i²/2 over the record's duration).

        Attributes:
            copper_w (float):
            load_w (float):
            mechanical_w (float):
            residual (float): (mechanical − load − copper − stored)/mechanical.
            stored_w (float):
    """

    copper_w: float
    load_w: float
    mechanical_w: float
    residual: float
    stored_w: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        copper_w = self.copper_w

        load_w = self.load_w

        mechanical_w = self.mechanical_w

        residual = self.residual

        stored_w = self.stored_w

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "copper_w": copper_w,
                "load_w": load_w,
                "mechanical_w": mechanical_w,
                "residual": residual,
                "stored_w": stored_w,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        copper_w = d.pop("copper_w")

        load_w = d.pop("load_w")

        mechanical_w = d.pop("mechanical_w")

        residual = d.pop("residual")

        stored_w = d.pop("stored_w")

        power_balance = cls(
            copper_w=copper_w,
            load_w=load_w,
            mechanical_w=mechanical_w,
            residual=residual,
            stored_w=stored_w,
        )

        power_balance.additional_properties = d
        return power_balance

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
