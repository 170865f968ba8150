from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bound_hit import BoundHit
    from ..models.calibration_fitted import CalibrationFitted
    from ..models.residual import Residual


T = TypeVar("T", bound="Calibration")


@_attrs_define
class Calibration:
    """The calibration: fitted values, every target's residual, parameters that ended at a bound.

    Attributes:
        at_bound (list[BoundHit]):
        fitted (CalibrationFitted):
        residuals (list[Residual]):
        cost (float | None | Unset): Σ ((model − target)/target)².
    """

    at_bound: list[BoundHit]
    fitted: CalibrationFitted
    residuals: list[Residual]
    cost: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        at_bound = []
        for at_bound_item_data in self.at_bound:
            at_bound_item = at_bound_item_data.to_dict()
            at_bound.append(at_bound_item)

        fitted = self.fitted.to_dict()

        residuals = []
        for residuals_item_data in self.residuals:
            residuals_item = residuals_item_data.to_dict()
            residuals.append(residuals_item)

        cost: float | None | Unset
        if isinstance(self.cost, Unset):
            cost = UNSET
        else:
            cost = self.cost

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "at_bound": at_bound,
                "fitted": fitted,
                "residuals": residuals,
            }
        )
        if cost is not UNSET:
            field_dict["cost"] = cost

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.bound_hit import BoundHit  # noqa: PLC0415
        from ..models.calibration_fitted import CalibrationFitted  # noqa: PLC0415
        from ..models.residual import Residual  # noqa: PLC0415

        d = dict(src_dict)
        at_bound = []
        _at_bound = d.pop("at_bound")
        for at_bound_item_data in _at_bound:
            at_bound_item = BoundHit.from_dict(at_bound_item_data)

            at_bound.append(at_bound_item)

        fitted = CalibrationFitted.from_dict(d.pop("fitted"))

        residuals = []
        _residuals = d.pop("residuals")
        for residuals_item_data in _residuals:
            residuals_item = Residual.from_dict(residuals_item_data)

            residuals.append(residuals_item)

        def _parse_cost(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        cost = _parse_cost(d.pop("cost", UNSET))

        calibration = cls(
            at_bound=at_bound,
            fitted=fitted,
            residuals=residuals,
            cost=cost,
        )

        calibration.additional_properties = d
        return calibration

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
