from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.swept_parameter import SweptParameter


T = TypeVar("T", bound="SweepSpec")


@_attrs_define
class SweepSpec:
    """The sweep of a study document.

    Example:
        {'parameters': [{'path': 'variants.electromechanical.r_n', 'values': [30, 90, 270]}, {'from': 1600, 'path':
            'variants.electromechanical.k_e', 'steps': 7, 'to': 3400}]}

    Attributes:
        parameters (list[SweptParameter]): 1–4 parameters; the cases are their Cartesian product, the last parameter
            varying
            fastest.
    """

    parameters: list[SweptParameter]

    def to_dict(self) -> dict[str, Any]:
        parameters = []
        for parameters_item_data in self.parameters:
            parameters_item = parameters_item_data.to_dict()
            parameters.append(parameters_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "parameters": parameters,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.swept_parameter import SweptParameter  # noqa: PLC0415

        d = dict(src_dict)
        parameters = []
        _parameters = d.pop("parameters")
        for parameters_item_data in _parameters:
            parameters_item = SweptParameter.from_dict(parameters_item_data)

            parameters.append(parameters_item)

        sweep_spec = cls(
            parameters=parameters,
        )

        return sweep_spec
