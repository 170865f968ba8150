from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="BoundedParameter")


@_attrs_define
class BoundedParameter:
    """A parameter of the search with its bounds.

    Example:
        {'max': 400, 'min': 10, 'path': 'variants.electromechanical.r_n'}

    Attributes:
        max_ (float):
        min_ (float):
        path (str): A numeric vehicle parameter by dotted path, as in `vehicle.overrides`, or a number of
            one of the study's control laws, `control_laws.<name>.<field>`.
    """

    max_: float
    min_: float
    path: str

    def to_dict(self) -> dict[str, Any]:
        max_ = self.max_

        min_ = self.min_

        path = self.path

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "max": max_,
                "min": min_,
                "path": path,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        max_ = d.pop("max")

        min_ = d.pop("min")

        path = d.pop("path")

        bounded_parameter = cls(
            max_=max_,
            min_=min_,
            path=path,
        )

        return bounded_parameter
