from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="StudyEvent")


@_attrs_define
class StudyEvent:
    """One event of the stream, as the fields of its `text/event-stream` frame.

    Example:
        {'data': '{"id":"019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b","status":"running",…}', 'event': 'progress', 'id': '0'}

    Attributes:
        data (str): The study resource (`StudyResource`, without `request`) as JSON text.
        event (str): `progress` while the study is queued or running; `end` once, when it is final.
        id (str): Number of the event in this stream, from 0.
    """

    data: str
    event: str
    id: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        data = self.data

        event = self.event

        id = self.id

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "data": data,
                "event": event,
                "id": id,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        data = d.pop("data")

        event = d.pop("event")

        id = d.pop("id")

        study_event = cls(
            data=data,
            event=event,
            id=id,
        )

        study_event.additional_properties = d
        return study_event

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
