from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.evaluation_parameters import EvaluationParameters


T = TypeVar("T", bound="Evaluation")


@_attrs_define
class Evaluation:
    """One evaluation as reported: the point, what it scored, and (for calibration) the residuals.

    Attributes:
        feasible (bool):
        parameters (EvaluationParameters):
        start (int):
        error (None | str | Unset): Why the point could not be evaluated (an invalid car, a mode that does not decay).
        objective (float | None | Unset): The objective (optimisation: the indicator's mean over the speeds;
            calibration: Σ r²).
        violation (float | None | Unset): Σ max(0, value/limit − 1) over the constrained indicators and speeds (0:
            feasible).
    """

    feasible: bool
    parameters: EvaluationParameters
    start: int
    error: None | str | Unset = UNSET
    objective: float | None | Unset = UNSET
    violation: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        feasible = self.feasible

        parameters = self.parameters.to_dict()

        start = self.start

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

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
                "start": start,
            }
        )
        if error is not UNSET:
            field_dict["error"] = error
        if objective is not UNSET:
            field_dict["objective"] = objective
        if violation is not UNSET:
            field_dict["violation"] = violation

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.evaluation_parameters import EvaluationParameters  # noqa: PLC0415

        d = dict(src_dict)
        feasible = d.pop("feasible")

        parameters = EvaluationParameters.from_dict(d.pop("parameters"))

        start = d.pop("start")

        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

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

        evaluation = cls(
            feasible=feasible,
            parameters=parameters,
            start=start,
            error=error,
            objective=objective,
            violation=violation,
        )

        evaluation.additional_properties = d
        return evaluation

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
