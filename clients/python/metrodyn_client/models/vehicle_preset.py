from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..models.vehicle_preset_preset import VehiclePresetPreset
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.vehicle_preset_overrides import VehiclePresetOverrides


T = TypeVar("T", bound="VehiclePreset")


@_attrs_define
class VehiclePreset:
    """A preset with some of its numbers replaced: `{"preset": "metro-81-717", "overrides": {"body.mass": 30000}}`. `{}` is
    the default preset, the paper's car.

        Attributes:
            overrides (VehiclePresetOverrides | Unset): Parameters of the preset replaced by their dotted path in the full
                parameter object (docs/reference-vehicle.md), each with its bounds. The nonlinear elements, which the preset may
                lack, are added so.
            preset (VehiclePresetPreset | Unset): A built-in car (`GET /v1/presets`). Default:
                VehiclePresetPreset.METRO_81_717.
    """

    overrides: VehiclePresetOverrides | Unset = UNSET
    preset: VehiclePresetPreset | Unset = VehiclePresetPreset.METRO_81_717

    def to_dict(self) -> dict[str, Any]:
        overrides: dict[str, Any] | Unset = UNSET
        if not isinstance(self.overrides, Unset):
            overrides = self.overrides.to_dict()

        preset: str | Unset = UNSET
        if not isinstance(self.preset, Unset):
            preset = self.preset.value

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if overrides is not UNSET:
            field_dict["overrides"] = overrides
        if preset is not UNSET:
            field_dict["preset"] = preset

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.vehicle_preset_overrides import VehiclePresetOverrides  # noqa: PLC0415

        d = dict(src_dict)
        _overrides = d.pop("overrides", UNSET)
        overrides: VehiclePresetOverrides | Unset
        if isinstance(_overrides, Unset):
            overrides = UNSET
        else:
            overrides = VehiclePresetOverrides.from_dict(_overrides)

        _preset = d.pop("preset", UNSET)
        preset: VehiclePresetPreset | Unset
        if isinstance(_preset, Unset):
            preset = UNSET
        else:
            preset = VehiclePresetPreset(_preset)

        vehicle_preset = cls(
            overrides=overrides,
            preset=preset,
        )

        return vehicle_preset
