from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.variant import Variant
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bounded_parameter import BoundedParameter
    from ..models.target import Target


T = TypeVar("T", bound="CalibrateSpec")


@_attrs_define
class CalibrateSpec:
    """`"calibrate"` of a study document.

    Example:
        {'parameters': [{'max': 2000, 'min': 10, 'path': 'variants.electromechanical.r_n'}, {'max': 4000, 'min': 500,
            'path': 'variants.electromechanical.k_e'}], 'targets': [{'indicator': 'power_total', 'speed_kmh': 60, 'value':
            46}, {'indicator': 'power_total', 'speed_kmh': 100, 'value': 189}]}

    Attributes:
        parameters (list[BoundedParameter]):
        targets (list[Target]): 1–50 targets; the fit minimises Σ ((model − value)/value)².
        control_law (None | str | Unset): A control law of the study whose variant is evaluated, as for `optimize`.
            Example: sky.
        max_evaluations (int | Unset):
        starts (int | Unset):
        variant (Variant | Unset): Suspension variant of the central stage (docs/model.md §2).
    """

    parameters: list[BoundedParameter]
    targets: list[Target]
    control_law: None | str | Unset = UNSET
    max_evaluations: int | Unset = UNSET
    starts: int | Unset = UNSET
    variant: Variant | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        parameters = []
        for parameters_item_data in self.parameters:
            parameters_item = parameters_item_data.to_dict()
            parameters.append(parameters_item)

        targets = []
        for targets_item_data in self.targets:
            targets_item = targets_item_data.to_dict()
            targets.append(targets_item)

        control_law: None | str | Unset
        if isinstance(self.control_law, Unset):
            control_law = UNSET
        else:
            control_law = self.control_law

        max_evaluations = self.max_evaluations

        starts = self.starts

        variant: str | Unset = UNSET
        if not isinstance(self.variant, Unset):
            variant = self.variant.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "parameters": parameters,
                "targets": targets,
            }
        )
        if control_law is not UNSET:
            field_dict["control_law"] = control_law
        if max_evaluations is not UNSET:
            field_dict["max_evaluations"] = max_evaluations
        if starts is not UNSET:
            field_dict["starts"] = starts
        if variant is not UNSET:
            field_dict["variant"] = variant

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.bounded_parameter import BoundedParameter  # noqa: PLC0415
        from ..models.target import Target  # noqa: PLC0415

        d = dict(src_dict)
        parameters = []
        _parameters = d.pop("parameters")
        for parameters_item_data in _parameters:
            parameters_item = BoundedParameter.from_dict(parameters_item_data)

            parameters.append(parameters_item)

        targets = []
        _targets = d.pop("targets")
        for targets_item_data in _targets:
            targets_item = Target.from_dict(targets_item_data)

            targets.append(targets_item)

        def _parse_control_law(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        control_law = _parse_control_law(d.pop("control_law", UNSET))

        max_evaluations = d.pop("max_evaluations", UNSET)

        starts = d.pop("starts", UNSET)

        _variant = d.pop("variant", UNSET)
        variant: Variant | Unset
        if isinstance(_variant, Unset):
            variant = UNSET
        else:
            variant = Variant(_variant)

        calibrate_spec = cls(
            parameters=parameters,
            targets=targets,
            control_law=control_law,
            max_evaluations=max_evaluations,
            starts=starts,
            variant=variant,
        )

        return calibrate_spec
