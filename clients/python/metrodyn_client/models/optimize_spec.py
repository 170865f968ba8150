from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.limits_keyword import LimitsKeyword
from ..models.variant import Variant
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bounded_parameter import BoundedParameter
    from ..models.objective_type_0 import ObjectiveType0
    from ..models.objective_type_1 import ObjectiveType1


T = TypeVar("T", bound="OptimizeSpec")


@_attrs_define
class OptimizeSpec:
    """`"optimize"` of a study document.

    Example:
        {'max_evaluations': 80, 'objective': {'maximize': 'power_total'}, 'parameters': [{'max': 400, 'min': 10, 'path':
            'variants.electromechanical.r_n'}], 'speeds_kmh': [60, 80, 100], 'subject_to': ['C1', 'C2']}

    Attributes:
        objective (ObjectiveType0 | ObjectiveType1): `{"maximize": "power_total"}` or `{"minimize": "C1"}`: an
            indicator, averaged over the
            design speeds.
        parameters (list[BoundedParameter]): 1–4 parameters with bounds.
        control_law (None | str | Unset): The name of one of the study's `control_laws`: the electromechanical car under
            that law
            is evaluated, the law's controlled variant (default: the law the parameters'
            `control_laws.<name>.…` paths name, if they name one). Example: sky.
        max_evaluations (int | Unset): Evaluations in all, shared by the starts (default 100).
        speeds_kmh (list[float] | None | Unset): Speeds of every evaluation, km/h (default: the study's).
        starts (int | Unset): Independent searches, one piece each (default 4).
        subject_to (LimitsKeyword | list[str] | Unset): `"limits"`: every indicator with a Table 1 limit; or a list of
            indicator names.
        variant (Variant | Unset): Suspension variant of the central stage (docs/model.md §2).
    """

    objective: ObjectiveType0 | ObjectiveType1
    parameters: list[BoundedParameter]
    control_law: None | str | Unset = UNSET
    max_evaluations: int | Unset = UNSET
    speeds_kmh: list[float] | None | Unset = UNSET
    starts: int | Unset = UNSET
    subject_to: LimitsKeyword | list[str] | Unset = UNSET
    variant: Variant | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.objective_type_0 import ObjectiveType0  # noqa: PLC0415

        objective: dict[str, Any]
        if isinstance(self.objective, ObjectiveType0):
            objective = self.objective.to_dict()
        else:
            objective = self.objective.to_dict()

        parameters = []
        for parameters_item_data in self.parameters:
            parameters_item = parameters_item_data.to_dict()
            parameters.append(parameters_item)

        control_law: None | str | Unset
        if isinstance(self.control_law, Unset):
            control_law = UNSET
        else:
            control_law = self.control_law

        max_evaluations = self.max_evaluations

        speeds_kmh: list[float] | None | Unset
        if isinstance(self.speeds_kmh, Unset):
            speeds_kmh = UNSET
        elif isinstance(self.speeds_kmh, list):
            speeds_kmh = self.speeds_kmh

        else:
            speeds_kmh = self.speeds_kmh

        starts = self.starts

        subject_to: list[str] | str | Unset
        if isinstance(self.subject_to, Unset):
            subject_to = UNSET
        elif isinstance(self.subject_to, LimitsKeyword):
            subject_to = self.subject_to.value
        else:
            subject_to = self.subject_to

        variant: str | Unset = UNSET
        if not isinstance(self.variant, Unset):
            variant = self.variant.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objective": objective,
                "parameters": parameters,
            }
        )
        if control_law is not UNSET:
            field_dict["control_law"] = control_law
        if max_evaluations is not UNSET:
            field_dict["max_evaluations"] = max_evaluations
        if speeds_kmh is not UNSET:
            field_dict["speeds_kmh"] = speeds_kmh
        if starts is not UNSET:
            field_dict["starts"] = starts
        if subject_to is not UNSET:
            field_dict["subject_to"] = subject_to
        if variant is not UNSET:
            field_dict["variant"] = variant

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.bounded_parameter import BoundedParameter  # noqa: PLC0415
        from ..models.objective_type_0 import ObjectiveType0  # noqa: PLC0415
        from ..models.objective_type_1 import ObjectiveType1  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_objective(data: object) -> ObjectiveType0 | ObjectiveType1:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_objective_type_0 = ObjectiveType0.from_dict(data)

                return componentsschemas_objective_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_objective_type_1 = ObjectiveType1.from_dict(data)

            return componentsschemas_objective_type_1

        objective = _parse_objective(d.pop("objective"))

        parameters = []
        _parameters = d.pop("parameters")
        for parameters_item_data in _parameters:
            parameters_item = BoundedParameter.from_dict(parameters_item_data)

            parameters.append(parameters_item)

        def _parse_control_law(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        control_law = _parse_control_law(d.pop("control_law", UNSET))

        max_evaluations = d.pop("max_evaluations", UNSET)

        def _parse_speeds_kmh(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                speeds_kmh_type_0 = cast(list[float], data)

                return speeds_kmh_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        speeds_kmh = _parse_speeds_kmh(d.pop("speeds_kmh", UNSET))

        starts = d.pop("starts", UNSET)

        def _parse_subject_to(data: object) -> LimitsKeyword | list[str] | Unset:
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                componentsschemas_subject_to_type_0 = LimitsKeyword(data)

                return componentsschemas_subject_to_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_subject_to_type_1 = cast(list[str], data)

            return componentsschemas_subject_to_type_1

        subject_to = _parse_subject_to(d.pop("subject_to", UNSET))

        _variant = d.pop("variant", UNSET)
        variant: Variant | Unset
        if isinstance(_variant, Unset):
            variant = UNSET
        else:
            variant = Variant(_variant)

        optimize_spec = cls(
            objective=objective,
            parameters=parameters,
            control_law=control_law,
            max_evaluations=max_evaluations,
            speeds_kmh=speeds_kmh,
            starts=starts,
            subject_to=subject_to,
            variant=variant,
        )

        return optimize_spec
