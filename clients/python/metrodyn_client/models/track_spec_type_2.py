from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.track_spec_type_2_kind import TrackSpecType2Kind
from ..types import UNSET, Unset

T = TypeVar("T", bound="TrackSpecType2")


@_attrs_define
class TrackSpecType2:
    """An isolated 1 − cos bump on both rails.

    Attributes:
        height_m (float):
        kind (TrackSpecType2Kind):
        length_m (float):
        start_m (float | None | Unset): Where the bump starts, m along the track (default: under the leading wheelset at
            the start of the record).
    """

    height_m: float
    kind: TrackSpecType2Kind
    length_m: float
    start_m: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        height_m = self.height_m

        kind = self.kind.value

        length_m = self.length_m

        start_m: float | None | Unset
        if isinstance(self.start_m, Unset):
            start_m = UNSET
        else:
            start_m = self.start_m

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "height_m": height_m,
                "kind": kind,
                "length_m": length_m,
            }
        )
        if start_m is not UNSET:
            field_dict["start_m"] = start_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        height_m = d.pop("height_m")

        kind = TrackSpecType2Kind(d.pop("kind"))

        length_m = d.pop("length_m")

        def _parse_start_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        start_m = _parse_start_m(d.pop("start_m", UNSET))

        track_spec_type_2 = cls(
            height_m=height_m,
            kind=kind,
            length_m=length_m,
            start_m=start_m,
        )

        return track_spec_type_2
