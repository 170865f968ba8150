from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.contact import Contact
    from ..models.geometry import Geometry
    from ..models.primary import Primary
    from ..models.rigid_body import RigidBody
    from ..models.stops import Stops
    from ..models.track_support import TrackSupport
    from ..models.vehicle_variants import VehicleVariants
    from ..models.wheelset import Wheelset


T = TypeVar("T", bound="VehicleParams")


@_attrs_define
class VehicleParams:
    """The full parameter set of a car, field names as in the preset `metro-81-717.json`, SI units
    (`GET /v1/presets/metro-81-717` is one).

        Attributes:
            body (RigidBody): A rigid body with bounce, pitch and roll (kg, kg·m²).
            bogie (RigidBody): A rigid body with bounce, pitch and roll (kg, kg·m²).
            geometry (Geometry): Geometry in metres: pivots at x = ±l, wheelsets at ±l ± a, springs at y = ±b1 (primary),
                ±b2 (central), wheels at ±s, couplers at x = ±l_c.
            primary (Primary): Primary (axle-box) set, per set: N/m, N·s/m.
            track_support (TrackSupport): Equivalent track and contact support under each wheel: N/m, N·s/m.
            variants (VehicleVariants):
            wheelset (Wheelset): A wheelset: bounce and roll only (kg, kg·m²).
            contact (Contact | None | Unset):
            description (None | str | Unset):
            fit (Any | Unset): How the preset was fitted (free-form).
            name (str | Unset):
            sources (Any | Unset): Provenance of the values (free-form, kept so a preset round-trips).
            stops (None | Stops | Unset):
    """

    body: RigidBody
    bogie: RigidBody
    geometry: Geometry
    primary: Primary
    track_support: TrackSupport
    variants: VehicleVariants
    wheelset: Wheelset
    contact: Contact | None | Unset = UNSET
    description: None | str | Unset = UNSET
    fit: Any | Unset = UNSET
    name: str | Unset = UNSET
    sources: Any | Unset = UNSET
    stops: None | Stops | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.contact import Contact  # noqa: PLC0415
        from ..models.stops import Stops  # noqa: PLC0415

        body = self.body.to_dict()

        bogie = self.bogie.to_dict()

        geometry = self.geometry.to_dict()

        primary = self.primary.to_dict()

        track_support = self.track_support.to_dict()

        variants = self.variants.to_dict()

        wheelset = self.wheelset.to_dict()

        contact: dict[str, Any] | None | Unset
        if isinstance(self.contact, Unset):
            contact = UNSET
        elif isinstance(self.contact, Contact):
            contact = self.contact.to_dict()
        else:
            contact = self.contact

        description: None | str | Unset
        if isinstance(self.description, Unset):
            description = UNSET
        else:
            description = self.description

        fit = self.fit

        name = self.name

        sources = self.sources

        stops: dict[str, Any] | None | Unset
        if isinstance(self.stops, Unset):
            stops = UNSET
        elif isinstance(self.stops, Stops):
            stops = self.stops.to_dict()
        else:
            stops = self.stops

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "body": body,
                "bogie": bogie,
                "geometry": geometry,
                "primary": primary,
                "track_support": track_support,
                "variants": variants,
                "wheelset": wheelset,
            }
        )
        if contact is not UNSET:
            field_dict["contact"] = contact
        if description is not UNSET:
            field_dict["description"] = description
        if fit is not UNSET:
            field_dict["fit"] = fit
        if name is not UNSET:
            field_dict["name"] = name
        if sources is not UNSET:
            field_dict["sources"] = sources
        if stops is not UNSET:
            field_dict["stops"] = stops

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.contact import Contact  # noqa: PLC0415
        from ..models.geometry import Geometry  # noqa: PLC0415
        from ..models.primary import Primary  # noqa: PLC0415
        from ..models.rigid_body import RigidBody  # noqa: PLC0415
        from ..models.stops import Stops  # noqa: PLC0415
        from ..models.track_support import TrackSupport  # noqa: PLC0415
        from ..models.vehicle_variants import VehicleVariants  # noqa: PLC0415
        from ..models.wheelset import Wheelset  # noqa: PLC0415

        d = dict(src_dict)
        body = RigidBody.from_dict(d.pop("body"))

        bogie = RigidBody.from_dict(d.pop("bogie"))

        geometry = Geometry.from_dict(d.pop("geometry"))

        primary = Primary.from_dict(d.pop("primary"))

        track_support = TrackSupport.from_dict(d.pop("track_support"))

        variants = VehicleVariants.from_dict(d.pop("variants"))

        wheelset = Wheelset.from_dict(d.pop("wheelset"))

        def _parse_contact(data: object) -> Contact | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                contact_type_0 = Contact.from_dict(data)

                return contact_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Contact | None | Unset, data)

        contact = _parse_contact(d.pop("contact", UNSET))

        def _parse_description(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        description = _parse_description(d.pop("description", UNSET))

        fit = d.pop("fit", UNSET)

        name = d.pop("name", UNSET)

        sources = d.pop("sources", UNSET)

        def _parse_stops(data: object) -> None | Stops | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                stops_type_0 = Stops.from_dict(data)

                return stops_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Stops | Unset, data)

        stops = _parse_stops(d.pop("stops", UNSET))

        vehicle_params = cls(
            body=body,
            bogie=bogie,
            geometry=geometry,
            primary=primary,
            track_support=track_support,
            variants=variants,
            wheelset=wheelset,
            contact=contact,
            description=description,
            fit=fit,
            name=name,
            sources=sources,
            stops=stops,
        )

        return vehicle_params
