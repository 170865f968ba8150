from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="KeyQuotas")


@_attrs_define
class KeyQuotas:
    """Quotas of the tenant while it submits with a key; `None` takes the server's default.

    Attributes:
        max_queued_pieces (int | None | Unset): Pieces of the tenant's studies queued or running above which a
            submission gets 429.
        submission_burst (int | None | Unset): Submissions that may arrive at once (the size of the bucket).
        submissions_per_minute (int | None | Unset): Accepted submissions per minute (the refill rate of the token
            bucket).
    """

    max_queued_pieces: int | None | Unset = UNSET
    submission_burst: int | None | Unset = UNSET
    submissions_per_minute: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        max_queued_pieces: int | None | Unset
        if isinstance(self.max_queued_pieces, Unset):
            max_queued_pieces = UNSET
        else:
            max_queued_pieces = self.max_queued_pieces

        submission_burst: int | None | Unset
        if isinstance(self.submission_burst, Unset):
            submission_burst = UNSET
        else:
            submission_burst = self.submission_burst

        submissions_per_minute: int | None | Unset
        if isinstance(self.submissions_per_minute, Unset):
            submissions_per_minute = UNSET
        else:
            submissions_per_minute = self.submissions_per_minute

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if max_queued_pieces is not UNSET:
            field_dict["max_queued_pieces"] = max_queued_pieces
        if submission_burst is not UNSET:
            field_dict["submission_burst"] = submission_burst
        if submissions_per_minute is not UNSET:
            field_dict["submissions_per_minute"] = submissions_per_minute

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)

        def _parse_max_queued_pieces(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_queued_pieces = _parse_max_queued_pieces(d.pop("max_queued_pieces", UNSET))

        def _parse_submission_burst(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        submission_burst = _parse_submission_burst(d.pop("submission_burst", UNSET))

        def _parse_submissions_per_minute(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        submissions_per_minute = _parse_submissions_per_minute(d.pop("submissions_per_minute", UNSET))

        key_quotas = cls(
            max_queued_pieces=max_queued_pieces,
            submission_burst=submission_burst,
            submissions_per_minute=submissions_per_minute,
        )

        key_quotas.additional_properties = d
        return key_quotas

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
