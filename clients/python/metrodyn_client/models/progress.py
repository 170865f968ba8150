from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Progress")


@_attrs_define
class Progress:
    """Pieces (one speed × variant each) done, running, and in all.

    Example:
        {'percent': 21.4, 'pieces_done': 3, 'pieces_running': 2, 'pieces_total': 14}

    Attributes:
        percent (float): 100 × done / total, rounded to 0.1.
        pieces_done (int):
        pieces_running (int):
        pieces_total (int):
    """

    percent: float
    pieces_done: int
    pieces_running: int
    pieces_total: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        percent = self.percent

        pieces_done = self.pieces_done

        pieces_running = self.pieces_running

        pieces_total = self.pieces_total

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "percent": percent,
                "pieces_done": pieces_done,
                "pieces_running": pieces_running,
                "pieces_total": pieces_total,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        percent = d.pop("percent")

        pieces_done = d.pop("pieces_done")

        pieces_running = d.pop("pieces_running")

        pieces_total = d.pop("pieces_total")

        progress = cls(
            percent=percent,
            pieces_done=pieces_done,
            pieces_running=pieces_running,
            pieces_total=pieces_total,
        )

        progress.additional_properties = d
        return progress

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
