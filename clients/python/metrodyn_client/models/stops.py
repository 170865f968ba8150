from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.stop import Stop


T = TypeVar("T", bound="Stops")


@_attrs_define
class Stops:
    """The bump stops of the central (secondary) and the primary (axle-box) sets.

    Attributes:
        central (None | Stop | Unset):
        primary (None | Stop | Unset):
    """

    central: None | Stop | Unset = UNSET
    primary: None | Stop | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.stop import Stop  # noqa: PLC0415

        central: dict[str, Any] | None | Unset
        if isinstance(self.central, Unset):
            central = UNSET
        elif isinstance(self.central, Stop):
            central = self.central.to_dict()
        else:
            central = self.central

        primary: dict[str, Any] | None | Unset
        if isinstance(self.primary, Unset):
            primary = UNSET
        elif isinstance(self.primary, Stop):
            primary = self.primary.to_dict()
        else:
            primary = self.primary

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if central is not UNSET:
            field_dict["central"] = central
        if primary is not UNSET:
            field_dict["primary"] = primary

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.stop import Stop  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_central(data: object) -> None | Stop | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                central_type_0 = Stop.from_dict(data)

                return central_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Stop | Unset, data)

        central = _parse_central(d.pop("central", UNSET))

        def _parse_primary(data: object) -> None | Stop | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                primary_type_0 = Stop.from_dict(data)

                return primary_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Stop | Unset, data)

        primary = _parse_primary(d.pop("primary", UNSET))

        stops = cls(
            central=central,
            primary=primary,
        )

        return stops
