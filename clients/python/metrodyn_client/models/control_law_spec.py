from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.law_kind import LawKind
from ..types import UNSET, Unset

T = TypeVar("T", bound="ControlLawSpec")


@_attrs_define
class ControlLawSpec:
    """One controlled variant: the electromechanical car (its preset and overrides) with R_n(t)
    set by `law` from the velocities it measures at each control instant, held until the next.

        Example:
            {'c_sky_n_s_m': 40000, 'law': 'skyhook', 'name': 'sky', 'r_max_ohm': 2000, 'r_min_ohm': 5}

        Attributes:
            law (LawKind): The laws (field `law`).
            name (str): The variant's name: `[a-z0-9-]{1,32}`, unique, neither `spring` nor `electromechanical`.
            r_max_ohm (float): Highest load resistance, Ω (smallest damping).
            r_min_ohm (float): Lowest load resistance the law may set, Ω (largest damping).
            alpha (float | None | Unset): Blend of the two in [0, 1]: 1 is skyhook, 0 groundhook (`hybrid`).
            c_ground_n_s_m (float | None | Unset): Groundhook gain, N·s/m (`groundhook`, `hybrid`).
            c_sky_n_s_m (float | None | Unset): Skyhook gain, N·s/m (`skyhook`, `hybrid`).
            control_period_ms (float | Unset): The controller's period T_c, ms (default 1): it samples its sensors every T_c
                and
                holds the R_n it sets until the next sample. The time step `dt_s` must divide it.
            deadband_m_s (float | None | Unset): `skyhook-on-off`: a hysteresis on its test of v_body·v_rel, m/s (default
                0): R_n goes
                to r_min once the product exceeds d², to r_max once it falls below −d², and keeps
                its value in between.
            r_ohm (float | None | Unset): `constant`: the load resistance held, Ω, within [r_min_ohm, r_max_ohm].
            sensor_lag_ms (float | Unset): Time constant of a first-order lag on the measured velocities, ms (default 0).
    """

    law: LawKind
    name: str
    r_max_ohm: float
    r_min_ohm: float
    alpha: float | None | Unset = UNSET
    c_ground_n_s_m: float | None | Unset = UNSET
    c_sky_n_s_m: float | None | Unset = UNSET
    control_period_ms: float | Unset = UNSET
    deadband_m_s: float | None | Unset = UNSET
    r_ohm: float | None | Unset = UNSET
    sensor_lag_ms: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        law = self.law.value

        name = self.name

        r_max_ohm = self.r_max_ohm

        r_min_ohm = self.r_min_ohm

        alpha: float | None | Unset
        if isinstance(self.alpha, Unset):
            alpha = UNSET
        else:
            alpha = self.alpha

        c_ground_n_s_m: float | None | Unset
        if isinstance(self.c_ground_n_s_m, Unset):
            c_ground_n_s_m = UNSET
        else:
            c_ground_n_s_m = self.c_ground_n_s_m

        c_sky_n_s_m: float | None | Unset
        if isinstance(self.c_sky_n_s_m, Unset):
            c_sky_n_s_m = UNSET
        else:
            c_sky_n_s_m = self.c_sky_n_s_m

        control_period_ms = self.control_period_ms

        deadband_m_s: float | None | Unset
        if isinstance(self.deadband_m_s, Unset):
            deadband_m_s = UNSET
        else:
            deadband_m_s = self.deadband_m_s

        r_ohm: float | None | Unset
        if isinstance(self.r_ohm, Unset):
            r_ohm = UNSET
        else:
            r_ohm = self.r_ohm

        sensor_lag_ms = self.sensor_lag_ms

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "law": law,
                "name": name,
                "r_max_ohm": r_max_ohm,
                "r_min_ohm": r_min_ohm,
            }
        )
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if c_ground_n_s_m is not UNSET:
            field_dict["c_ground_n_s_m"] = c_ground_n_s_m
        if c_sky_n_s_m is not UNSET:
            field_dict["c_sky_n_s_m"] = c_sky_n_s_m
        if control_period_ms is not UNSET:
            field_dict["control_period_ms"] = control_period_ms
        if deadband_m_s is not UNSET:
            field_dict["deadband_m_s"] = deadband_m_s
        if r_ohm is not UNSET:
            field_dict["r_ohm"] = r_ohm
        if sensor_lag_ms is not UNSET:
            field_dict["sensor_lag_ms"] = sensor_lag_ms

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        law = LawKind(d.pop("law"))

        name = d.pop("name")

        r_max_ohm = d.pop("r_max_ohm")

        r_min_ohm = d.pop("r_min_ohm")

        def _parse_alpha(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        alpha = _parse_alpha(d.pop("alpha", UNSET))

        def _parse_c_ground_n_s_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        c_ground_n_s_m = _parse_c_ground_n_s_m(d.pop("c_ground_n_s_m", UNSET))

        def _parse_c_sky_n_s_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        c_sky_n_s_m = _parse_c_sky_n_s_m(d.pop("c_sky_n_s_m", UNSET))

        control_period_ms = d.pop("control_period_ms", UNSET)

        def _parse_deadband_m_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        deadband_m_s = _parse_deadband_m_s(d.pop("deadband_m_s", UNSET))

        def _parse_r_ohm(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        r_ohm = _parse_r_ohm(d.pop("r_ohm", UNSET))

        sensor_lag_ms = d.pop("sensor_lag_ms", UNSET)

        control_law_spec = cls(
            law=law,
            name=name,
            r_max_ohm=r_max_ohm,
            r_min_ohm=r_min_ohm,
            alpha=alpha,
            c_ground_n_s_m=c_ground_n_s_m,
            c_sky_n_s_m=c_sky_n_s_m,
            control_period_ms=control_period_ms,
            deadband_m_s=deadband_m_s,
            r_ohm=r_ohm,
            sensor_lag_ms=sensor_lag_ms,
        )

        return control_law_spec
