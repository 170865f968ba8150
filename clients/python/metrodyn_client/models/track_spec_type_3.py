from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.track_spec_type_3_kind import TrackSpecType3Kind
from ..types import UNSET, Unset

T = TypeVar("T", bound="TrackSpecType3")


@_attrs_define
class TrackSpecType3:
    """A measured profile: samples at `spacing_m`, linearly interpolated.

    Attributes:
        kind (TrackSpecType3Kind):
        left_m (list[float]):
        right_m (list[float]):
        spacing_m (float):
        start_m (float | None | Unset): Position of the leading wheelset at the start of the warm-up, m from the first
            sample (default 2(l + a): the last wheelset on the first sample).
    """

    kind: TrackSpecType3Kind
    left_m: list[float]
    right_m: list[float]
    spacing_m: float
    start_m: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        left_m = self.left_m

        right_m = self.right_m

        spacing_m = self.spacing_m

        start_m: float | None | Unset
        if isinstance(self.start_m, Unset):
            start_m = UNSET
        else:
            start_m = self.start_m

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "left_m": left_m,
                "right_m": right_m,
                "spacing_m": spacing_m,
            }
        )
        if start_m is not UNSET:
            field_dict["start_m"] = start_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = TrackSpecType3Kind(d.pop("kind"))

        left_m = cast(list[float], d.pop("left_m"))

        right_m = cast(list[float], d.pop("right_m"))

        spacing_m = d.pop("spacing_m")

        def _parse_start_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        start_m = _parse_start_m(d.pop("start_m", UNSET))

        track_spec_type_3 = cls(
            kind=kind,
            left_m=left_m,
            right_m=right_m,
            spacing_m=spacing_m,
            start_m=start_m,
        )

        return track_spec_type_3
