from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.case_result_allowable_speed import CaseResultAllowableSpeed
    from ..models.case_result_controlled_allowable_speed import CaseResultControlledAllowableSpeed
    from ..models.case_result_linear_limits import CaseResultLinearLimits
    from ..models.case_result_parameters import CaseResultParameters
    from ..models.comparison import Comparison
    from ..models.power_point import PowerPoint


T = TypeVar("T", bound="CaseResult")


@_attrs_define
class CaseResult:
    """One case of a sweep.

    Attributes:
        allowable_speed (CaseResultAllowableSpeed):
        case (int):
        comparison (list[Comparison]):
        controlled_allowable_speed (CaseResultControlledAllowableSpeed): Allowable speed [v] per controlled variant, by
            its control law's name.
        parameters (CaseResultParameters):
        pieces_done (int):
        power_curve (list[PowerPoint]):
        linear_limits (CaseResultLinearLimits | Unset):
    """

    allowable_speed: CaseResultAllowableSpeed
    case: int
    comparison: list[Comparison]
    controlled_allowable_speed: CaseResultControlledAllowableSpeed
    parameters: CaseResultParameters
    pieces_done: int
    power_curve: list[PowerPoint]
    linear_limits: CaseResultLinearLimits | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        allowable_speed = self.allowable_speed.to_dict()

        case = self.case

        comparison = []
        for comparison_item_data in self.comparison:
            comparison_item = comparison_item_data.to_dict()
            comparison.append(comparison_item)

        controlled_allowable_speed = self.controlled_allowable_speed.to_dict()

        parameters = self.parameters.to_dict()

        pieces_done = self.pieces_done

        power_curve = []
        for power_curve_item_data in self.power_curve:
            power_curve_item = power_curve_item_data.to_dict()
            power_curve.append(power_curve_item)

        linear_limits: dict[str, Any] | Unset = UNSET
        if not isinstance(self.linear_limits, Unset):
            linear_limits = self.linear_limits.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "allowable_speed": allowable_speed,
                "case": case,
                "comparison": comparison,
                "controlled_allowable_speed": controlled_allowable_speed,
                "parameters": parameters,
                "pieces_done": pieces_done,
                "power_curve": power_curve,
            }
        )
        if linear_limits is not UNSET:
            field_dict["linear_limits"] = linear_limits

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.case_result_allowable_speed import CaseResultAllowableSpeed  # noqa: PLC0415
        from ..models.case_result_controlled_allowable_speed import CaseResultControlledAllowableSpeed  # noqa: PLC0415
        from ..models.case_result_linear_limits import CaseResultLinearLimits  # noqa: PLC0415
        from ..models.case_result_parameters import CaseResultParameters  # noqa: PLC0415
        from ..models.comparison import Comparison  # noqa: PLC0415
        from ..models.power_point import PowerPoint  # noqa: PLC0415

        d = dict(src_dict)
        allowable_speed = CaseResultAllowableSpeed.from_dict(d.pop("allowable_speed"))

        case = d.pop("case")

        comparison = []
        _comparison = d.pop("comparison")
        for comparison_item_data in _comparison:
            comparison_item = Comparison.from_dict(comparison_item_data)

            comparison.append(comparison_item)

        controlled_allowable_speed = CaseResultControlledAllowableSpeed.from_dict(d.pop("controlled_allowable_speed"))

        parameters = CaseResultParameters.from_dict(d.pop("parameters"))

        pieces_done = d.pop("pieces_done")

        power_curve = []
        _power_curve = d.pop("power_curve")
        for power_curve_item_data in _power_curve:
            power_curve_item = PowerPoint.from_dict(power_curve_item_data)

            power_curve.append(power_curve_item)

        _linear_limits = d.pop("linear_limits", UNSET)
        linear_limits: CaseResultLinearLimits | Unset
        if isinstance(_linear_limits, Unset):
            linear_limits = UNSET
        else:
            linear_limits = CaseResultLinearLimits.from_dict(_linear_limits)

        case_result = cls(
            allowable_speed=allowable_speed,
            case=case,
            comparison=comparison,
            controlled_allowable_speed=controlled_allowable_speed,
            parameters=parameters,
            pieces_done=pieces_done,
            power_curve=power_curve,
            linear_limits=linear_limits,
        )

        case_result.additional_properties = d
        return case_result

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
