from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.optimum_parameters import OptimumParameters
    from ..models.optimum_pieces_item import OptimumPiecesItem


T = TypeVar("T", bound="Optimum")


@_attrs_define
class Optimum:
    """The optimum of a design study over the starts done so far.

    Attributes:
        feasible (bool): Every constrained indicator within its limit at every design speed. When no evaluated
            point is feasible this is the least infeasible one, marked `false`.
        parameters (OptimumParameters):
        pieces (list[OptimumPiecesItem]): The full indicator table of the optimum at every design speed (pieces as in
            `StudyResult.pieces`).
        objective (float | None | Unset): The objective indicator's mean over the design speeds (calibration: Σ r²).
        violation (float | None | Unset):
    """

    feasible: bool
    parameters: OptimumParameters
    pieces: list[OptimumPiecesItem]
    objective: float | None | Unset = UNSET
    violation: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        feasible = self.feasible

        parameters = self.parameters.to_dict()

        pieces = []
        for pieces_item_data in self.pieces:
            pieces_item = pieces_item_data.to_dict()
            pieces.append(pieces_item)

        objective: float | None | Unset
        if isinstance(self.objective, Unset):
            objective = UNSET
        else:
            objective = self.objective

        violation: float | None | Unset
        if isinstance(self.violation, Unset):
            violation = UNSET
        else:
            violation = self.violation

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "feasible": feasible,
                "parameters": parameters,
                "pieces": pieces,
            }
        )
        if objective is not UNSET:
            field_dict["objective"] = objective
        if violation is not UNSET:
            field_dict["violation"] = violation

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.optimum_parameters import OptimumParameters  # noqa: PLC0415
        from ..models.optimum_pieces_item import OptimumPiecesItem  # noqa: PLC0415

        d = dict(src_dict)
        feasible = d.pop("feasible")

        parameters = OptimumParameters.from_dict(d.pop("parameters"))

        pieces = []
        _pieces = d.pop("pieces")
        for pieces_item_data in _pieces:
            pieces_item = OptimumPiecesItem.from_dict(pieces_item_data)

            pieces.append(pieces_item)

        def _parse_objective(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        objective = _parse_objective(d.pop("objective", UNSET))

        def _parse_violation(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        violation = _parse_violation(d.pop("violation", UNSET))

        optimum = cls(
            feasible=feasible,
            parameters=parameters,
            pieces=pieces,
            objective=objective,
            violation=violation,
        )

        optimum.additional_properties = d
        return optimum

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
