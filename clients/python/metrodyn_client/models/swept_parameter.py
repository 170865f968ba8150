from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="SweptParameter")


@_attrs_define
class SweptParameter:
    """One swept parameter: a list of `values`, or an even range `from`, `to`, `steps`.

    Example:
        {'from': 1600, 'path': 'variants.electromechanical.k_e', 'steps': 7, 'to': 3400}

    Attributes:
        path (str): A numeric vehicle parameter by its dotted path, as in `vehicle.overrides`
            (`body.mass`, `variants.electromechanical.r_n`, …), or a number of one of the study's
            control laws, `control_laws.<name>.<field>` (`control_laws.sky.c_sky_n_s_m`).
        from_ (float | None | Unset):
        steps (int | None | Unset): Number of evenly spaced values from `from` to `to`, both included (2–100).
        to (float | None | Unset):
        values (list[float] | None | Unset):
    """

    path: str
    from_: float | None | Unset = UNSET
    steps: int | None | Unset = UNSET
    to: float | None | Unset = UNSET
    values: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        path = self.path

        from_: float | None | Unset
        if isinstance(self.from_, Unset):
            from_ = UNSET
        else:
            from_ = self.from_

        steps: int | None | Unset
        if isinstance(self.steps, Unset):
            steps = UNSET
        else:
            steps = self.steps

        to: float | None | Unset
        if isinstance(self.to, Unset):
            to = UNSET
        else:
            to = self.to

        values: list[float] | None | Unset
        if isinstance(self.values, Unset):
            values = UNSET
        elif isinstance(self.values, list):
            values = self.values

        else:
            values = self.values

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "path": path,
            }
        )
        if from_ is not UNSET:
            field_dict["from"] = from_
        if steps is not UNSET:
            field_dict["steps"] = steps
        if to is not UNSET:
            field_dict["to"] = to
        if values is not UNSET:
            field_dict["values"] = values

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        path = d.pop("path")

        def _parse_from_(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        from_ = _parse_from_(d.pop("from", UNSET))

        def _parse_steps(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        steps = _parse_steps(d.pop("steps", UNSET))

        def _parse_to(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        to = _parse_to(d.pop("to", UNSET))

        def _parse_values(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                values_type_0 = cast(list[float], data)

                return values_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        values = _parse_values(d.pop("values", UNSET))

        swept_parameter = cls(
            path=path,
            from_=from_,
            steps=steps,
            to=to,
            values=values,
        )

        return swept_parameter
