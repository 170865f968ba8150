from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.stop_series import StopSeries
    from ..models.wheel_series import WheelSeries


T = TypeVar("T", bound="NonlinearSeries")


@_attrs_define
class NonlinearSeries:
    """The series of one realization: bin k spans [k·`step_s`, (k+1)·`step_s`) from the record's
    start (the end of the warm-up); the last bin may be shorter. Forces are rounded to 1 N and
    strokes to 1 µm (the stored result stays small).

        Attributes:
            bins (int): Bins of every series (4 s of record, or the whole record when shorter).
            step_s (float): The width of a bin, s (10 ms, to within the time step).
            central_stops (None | StopSeries | Unset):
            primary_stops (None | StopSeries | Unset):
            wheels (list[WheelSeries] | Unset): With a contact: each wheel 1L … 4R.
    """

    bins: int
    step_s: float
    central_stops: None | StopSeries | Unset = UNSET
    primary_stops: None | StopSeries | Unset = UNSET
    wheels: list[WheelSeries] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.stop_series import StopSeries  # noqa: PLC0415

        bins = self.bins

        step_s = self.step_s

        central_stops: dict[str, Any] | None | Unset
        if isinstance(self.central_stops, Unset):
            central_stops = UNSET
        elif isinstance(self.central_stops, StopSeries):
            central_stops = self.central_stops.to_dict()
        else:
            central_stops = self.central_stops

        primary_stops: dict[str, Any] | None | Unset
        if isinstance(self.primary_stops, Unset):
            primary_stops = UNSET
        elif isinstance(self.primary_stops, StopSeries):
            primary_stops = self.primary_stops.to_dict()
        else:
            primary_stops = self.primary_stops

        wheels: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.wheels, Unset):
            wheels = []
            for wheels_item_data in self.wheels:
                wheels_item = wheels_item_data.to_dict()
                wheels.append(wheels_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "bins": bins,
                "step_s": step_s,
            }
        )
        if central_stops is not UNSET:
            field_dict["central_stops"] = central_stops
        if primary_stops is not UNSET:
            field_dict["primary_stops"] = primary_stops
        if wheels is not UNSET:
            field_dict["wheels"] = wheels

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.stop_series import StopSeries  # noqa: PLC0415
        from ..models.wheel_series import WheelSeries  # noqa: PLC0415

        d = dict(src_dict)
        bins = d.pop("bins")

        step_s = d.pop("step_s")

        def _parse_central_stops(data: object) -> None | StopSeries | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                central_stops_type_0 = StopSeries.from_dict(data)

                return central_stops_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StopSeries | Unset, data)

        central_stops = _parse_central_stops(d.pop("central_stops", UNSET))

        def _parse_primary_stops(data: object) -> None | StopSeries | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                primary_stops_type_0 = StopSeries.from_dict(data)

                return primary_stops_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StopSeries | Unset, data)

        primary_stops = _parse_primary_stops(d.pop("primary_stops", UNSET))

        _wheels = d.pop("wheels", UNSET)
        wheels: list[WheelSeries] | Unset = UNSET
        if _wheels is not UNSET:
            wheels = []
            for wheels_item_data in _wheels:
                wheels_item = WheelSeries.from_dict(wheels_item_data)

                wheels.append(wheels_item)

        nonlinear_series = cls(
            bins=bins,
            step_s=step_s,
            central_stops=central_stops,
            primary_stops=primary_stops,
            wheels=wheels,
        )

        nonlinear_series.additional_properties = d
        return nonlinear_series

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
