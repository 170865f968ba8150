from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.vehicle_preset_overrides_contact_law import VehiclePresetOverridesContactLaw
from ..types import UNSET, Unset

T = TypeVar("T", bound="VehiclePresetOverrides")


@_attrs_define
class VehiclePresetOverrides:
    """Parameters of the preset replaced by their dotted path in the full parameter object (docs/reference-vehicle.md),
    each with its bounds. The nonlinear elements, which the preset may lack, are added so.

        Attributes:
            body_mass (float | Unset):
            body_pitch_inertia (float | Unset):
            body_roll_inertia (float | Unset):
            bogie_mass (float | Unset):
            bogie_pitch_inertia (float | Unset):
            bogie_roll_inertia (float | Unset):
            contact_c_h (float | Unset): Hertz constant, N/m^1.5 (`hertz` only); by default Hertz theory's from the two
                radii
                (see `hertz_constant`).
            contact_law (VehiclePresetOverridesContactLaw | Unset): The wheel–rail contact law (field `contact.law`).
            contact_rail_head_radius_m (float | Unset): The rail head's transverse radius, m (`hertz` only; default 0.3, the
                R65 rail's crown).
            contact_wheel_radius_m (float | Unset): The wheel's rolling radius, m (`hertz` only; default 0.39, the 81-717's
                780 mm wheel).
            geometry_a (float | Unset):
            geometry_b1 (float | Unset):
            geometry_b2 (float | Unset):
            geometry_l (float | Unset):
            geometry_l_c (float | Unset):
            geometry_s (float | Unset):
            primary_c1 (float | Unset):
            primary_k1 (float | Unset):
            stops_central_clearance_down_m (float | Unset): Clearance in compression, m.
            stops_central_clearance_up_m (float | Unset): Clearance in extension (the upper body moving away from the lower
                one), m.
            stops_central_k3_n_m3 (float | Unset): Cubic stiffness of the stop, N/m³ (default 0).
            stops_central_k_n_m (float | Unset): Stiffness of the stop, N/m.
            stops_primary_clearance_down_m (float | Unset): Clearance in compression, m.
            stops_primary_clearance_up_m (float | Unset): Clearance in extension (the upper body moving away from the lower
                one), m.
            stops_primary_k3_n_m3 (float | Unset): Cubic stiffness of the stop, N/m³ (default 0).
            stops_primary_k_n_m (float | Unset): Stiffness of the stop, N/m.
            track_support_c3 (float | Unset):
            track_support_k3 (float | Unset):
            variants_electromechanical_c2 (float | Unset):
            variants_electromechanical_i_max_a (float | Unset): Current limit of the machine, A (docs/nonlinear.md §1): off
                when absent.
            variants_electromechanical_k2 (float | Unset):
            variants_electromechanical_k_e (float | Unset):
            variants_electromechanical_l_a (float | Unset):
            variants_electromechanical_r_a (float | Unset):
            variants_electromechanical_r_n (float | Unset):
            variants_spring_c2 (float | Unset):
            variants_spring_k2 (float | Unset):
            wheelset_mass (float | Unset):
            wheelset_roll_inertia (float | Unset):
    """

    body_mass: float | Unset = UNSET
    body_pitch_inertia: float | Unset = UNSET
    body_roll_inertia: float | Unset = UNSET
    bogie_mass: float | Unset = UNSET
    bogie_pitch_inertia: float | Unset = UNSET
    bogie_roll_inertia: float | Unset = UNSET
    contact_c_h: float | Unset = UNSET
    contact_law: VehiclePresetOverridesContactLaw | Unset = UNSET
    contact_rail_head_radius_m: float | Unset = UNSET
    contact_wheel_radius_m: float | Unset = UNSET
    geometry_a: float | Unset = UNSET
    geometry_b1: float | Unset = UNSET
    geometry_b2: float | Unset = UNSET
    geometry_l: float | Unset = UNSET
    geometry_l_c: float | Unset = UNSET
    geometry_s: float | Unset = UNSET
    primary_c1: float | Unset = UNSET
    primary_k1: float | Unset = UNSET
    stops_central_clearance_down_m: float | Unset = UNSET
    stops_central_clearance_up_m: float | Unset = UNSET
    stops_central_k3_n_m3: float | Unset = UNSET
    stops_central_k_n_m: float | Unset = UNSET
    stops_primary_clearance_down_m: float | Unset = UNSET
    stops_primary_clearance_up_m: float | Unset = UNSET
    stops_primary_k3_n_m3: float | Unset = UNSET
    stops_primary_k_n_m: float | Unset = UNSET
    track_support_c3: float | Unset = UNSET
    track_support_k3: float | Unset = UNSET
    variants_electromechanical_c2: float | Unset = UNSET
    variants_electromechanical_i_max_a: float | Unset = UNSET
    variants_electromechanical_k2: float | Unset = UNSET
    variants_electromechanical_k_e: float | Unset = UNSET
    variants_electromechanical_l_a: float | Unset = UNSET
    variants_electromechanical_r_a: float | Unset = UNSET
    variants_electromechanical_r_n: float | Unset = UNSET
    variants_spring_c2: float | Unset = UNSET
    variants_spring_k2: float | Unset = UNSET
    wheelset_mass: float | Unset = UNSET
    wheelset_roll_inertia: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        body_mass = self.body_mass

        body_pitch_inertia = self.body_pitch_inertia

        body_roll_inertia = self.body_roll_inertia

        bogie_mass = self.bogie_mass

        bogie_pitch_inertia = self.bogie_pitch_inertia

        bogie_roll_inertia = self.bogie_roll_inertia

        contact_c_h = self.contact_c_h

        contact_law: str | Unset = UNSET
        if not isinstance(self.contact_law, Unset):
            contact_law = self.contact_law.value

        contact_rail_head_radius_m = self.contact_rail_head_radius_m

        contact_wheel_radius_m = self.contact_wheel_radius_m

        geometry_a = self.geometry_a

        geometry_b1 = self.geometry_b1

        geometry_b2 = self.geometry_b2

        geometry_l = self.geometry_l

        geometry_l_c = self.geometry_l_c

        geometry_s = self.geometry_s

        primary_c1 = self.primary_c1

        primary_k1 = self.primary_k1

        stops_central_clearance_down_m = self.stops_central_clearance_down_m

        stops_central_clearance_up_m = self.stops_central_clearance_up_m

        stops_central_k3_n_m3 = self.stops_central_k3_n_m3

        stops_central_k_n_m = self.stops_central_k_n_m

        stops_primary_clearance_down_m = self.stops_primary_clearance_down_m

        stops_primary_clearance_up_m = self.stops_primary_clearance_up_m

        stops_primary_k3_n_m3 = self.stops_primary_k3_n_m3

        stops_primary_k_n_m = self.stops_primary_k_n_m

        track_support_c3 = self.track_support_c3

        track_support_k3 = self.track_support_k3

        variants_electromechanical_c2 = self.variants_electromechanical_c2

        variants_electromechanical_i_max_a = self.variants_electromechanical_i_max_a

        variants_electromechanical_k2 = self.variants_electromechanical_k2

        variants_electromechanical_k_e = self.variants_electromechanical_k_e

        variants_electromechanical_l_a = self.variants_electromechanical_l_a

        variants_electromechanical_r_a = self.variants_electromechanical_r_a

        variants_electromechanical_r_n = self.variants_electromechanical_r_n

        variants_spring_c2 = self.variants_spring_c2

        variants_spring_k2 = self.variants_spring_k2

        wheelset_mass = self.wheelset_mass

        wheelset_roll_inertia = self.wheelset_roll_inertia

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if body_mass is not UNSET:
            field_dict["body.mass"] = body_mass
        if body_pitch_inertia is not UNSET:
            field_dict["body.pitch_inertia"] = body_pitch_inertia
        if body_roll_inertia is not UNSET:
            field_dict["body.roll_inertia"] = body_roll_inertia
        if bogie_mass is not UNSET:
            field_dict["bogie.mass"] = bogie_mass
        if bogie_pitch_inertia is not UNSET:
            field_dict["bogie.pitch_inertia"] = bogie_pitch_inertia
        if bogie_roll_inertia is not UNSET:
            field_dict["bogie.roll_inertia"] = bogie_roll_inertia
        if contact_c_h is not UNSET:
            field_dict["contact.c_h"] = contact_c_h
        if contact_law is not UNSET:
            field_dict["contact.law"] = contact_law
        if contact_rail_head_radius_m is not UNSET:
            field_dict["contact.rail_head_radius_m"] = contact_rail_head_radius_m
        if contact_wheel_radius_m is not UNSET:
            field_dict["contact.wheel_radius_m"] = contact_wheel_radius_m
        if geometry_a is not UNSET:
            field_dict["geometry.a"] = geometry_a
        if geometry_b1 is not UNSET:
            field_dict["geometry.b1"] = geometry_b1
        if geometry_b2 is not UNSET:
            field_dict["geometry.b2"] = geometry_b2
        if geometry_l is not UNSET:
            field_dict["geometry.l"] = geometry_l
        if geometry_l_c is not UNSET:
            field_dict["geometry.l_c"] = geometry_l_c
        if geometry_s is not UNSET:
            field_dict["geometry.s"] = geometry_s
        if primary_c1 is not UNSET:
            field_dict["primary.c1"] = primary_c1
        if primary_k1 is not UNSET:
            field_dict["primary.k1"] = primary_k1
        if stops_central_clearance_down_m is not UNSET:
            field_dict["stops.central.clearance_down_m"] = stops_central_clearance_down_m
        if stops_central_clearance_up_m is not UNSET:
            field_dict["stops.central.clearance_up_m"] = stops_central_clearance_up_m
        if stops_central_k3_n_m3 is not UNSET:
            field_dict["stops.central.k3_n_m3"] = stops_central_k3_n_m3
        if stops_central_k_n_m is not UNSET:
            field_dict["stops.central.k_n_m"] = stops_central_k_n_m
        if stops_primary_clearance_down_m is not UNSET:
            field_dict["stops.primary.clearance_down_m"] = stops_primary_clearance_down_m
        if stops_primary_clearance_up_m is not UNSET:
            field_dict["stops.primary.clearance_up_m"] = stops_primary_clearance_up_m
        if stops_primary_k3_n_m3 is not UNSET:
            field_dict["stops.primary.k3_n_m3"] = stops_primary_k3_n_m3
        if stops_primary_k_n_m is not UNSET:
            field_dict["stops.primary.k_n_m"] = stops_primary_k_n_m
        if track_support_c3 is not UNSET:
            field_dict["track_support.c3"] = track_support_c3
        if track_support_k3 is not UNSET:
            field_dict["track_support.k3"] = track_support_k3
        if variants_electromechanical_c2 is not UNSET:
            field_dict["variants.electromechanical.c2"] = variants_electromechanical_c2
        if variants_electromechanical_i_max_a is not UNSET:
            field_dict["variants.electromechanical.i_max_a"] = variants_electromechanical_i_max_a
        if variants_electromechanical_k2 is not UNSET:
            field_dict["variants.electromechanical.k2"] = variants_electromechanical_k2
        if variants_electromechanical_k_e is not UNSET:
            field_dict["variants.electromechanical.k_e"] = variants_electromechanical_k_e
        if variants_electromechanical_l_a is not UNSET:
            field_dict["variants.electromechanical.l_a"] = variants_electromechanical_l_a
        if variants_electromechanical_r_a is not UNSET:
            field_dict["variants.electromechanical.r_a"] = variants_electromechanical_r_a
        if variants_electromechanical_r_n is not UNSET:
            field_dict["variants.electromechanical.r_n"] = variants_electromechanical_r_n
        if variants_spring_c2 is not UNSET:
            field_dict["variants.spring.c2"] = variants_spring_c2
        if variants_spring_k2 is not UNSET:
            field_dict["variants.spring.k2"] = variants_spring_k2
        if wheelset_mass is not UNSET:
            field_dict["wheelset.mass"] = wheelset_mass
        if wheelset_roll_inertia is not UNSET:
            field_dict["wheelset.roll_inertia"] = wheelset_roll_inertia

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        body_mass = d.pop("body.mass", UNSET)

        body_pitch_inertia = d.pop("body.pitch_inertia", UNSET)

        body_roll_inertia = d.pop("body.roll_inertia", UNSET)

        bogie_mass = d.pop("bogie.mass", UNSET)

        bogie_pitch_inertia = d.pop("bogie.pitch_inertia", UNSET)

        bogie_roll_inertia = d.pop("bogie.roll_inertia", UNSET)

        contact_c_h = d.pop("contact.c_h", UNSET)

        _contact_law = d.pop("contact.law", UNSET)
        contact_law: VehiclePresetOverridesContactLaw | Unset
        if isinstance(_contact_law, Unset):
            contact_law = UNSET
        else:
            contact_law = VehiclePresetOverridesContactLaw(_contact_law)

        contact_rail_head_radius_m = d.pop("contact.rail_head_radius_m", UNSET)

        contact_wheel_radius_m = d.pop("contact.wheel_radius_m", UNSET)

        geometry_a = d.pop("geometry.a", UNSET)

        geometry_b1 = d.pop("geometry.b1", UNSET)

        geometry_b2 = d.pop("geometry.b2", UNSET)

        geometry_l = d.pop("geometry.l", UNSET)

        geometry_l_c = d.pop("geometry.l_c", UNSET)

        geometry_s = d.pop("geometry.s", UNSET)

        primary_c1 = d.pop("primary.c1", UNSET)

        primary_k1 = d.pop("primary.k1", UNSET)

        stops_central_clearance_down_m = d.pop("stops.central.clearance_down_m", UNSET)

        stops_central_clearance_up_m = d.pop("stops.central.clearance_up_m", UNSET)

        stops_central_k3_n_m3 = d.pop("stops.central.k3_n_m3", UNSET)

        stops_central_k_n_m = d.pop("stops.central.k_n_m", UNSET)

        stops_primary_clearance_down_m = d.pop("stops.primary.clearance_down_m", UNSET)

        stops_primary_clearance_up_m = d.pop("stops.primary.clearance_up_m", UNSET)

        stops_primary_k3_n_m3 = d.pop("stops.primary.k3_n_m3", UNSET)

        stops_primary_k_n_m = d.pop("stops.primary.k_n_m", UNSET)

        track_support_c3 = d.pop("track_support.c3", UNSET)

        track_support_k3 = d.pop("track_support.k3", UNSET)

        variants_electromechanical_c2 = d.pop("variants.electromechanical.c2", UNSET)

        variants_electromechanical_i_max_a = d.pop("variants.electromechanical.i_max_a", UNSET)

        variants_electromechanical_k2 = d.pop("variants.electromechanical.k2", UNSET)

        variants_electromechanical_k_e = d.pop("variants.electromechanical.k_e", UNSET)

        variants_electromechanical_l_a = d.pop("variants.electromechanical.l_a", UNSET)

        variants_electromechanical_r_a = d.pop("variants.electromechanical.r_a", UNSET)

        variants_electromechanical_r_n = d.pop("variants.electromechanical.r_n", UNSET)

        variants_spring_c2 = d.pop("variants.spring.c2", UNSET)

        variants_spring_k2 = d.pop("variants.spring.k2", UNSET)

        wheelset_mass = d.pop("wheelset.mass", UNSET)

        wheelset_roll_inertia = d.pop("wheelset.roll_inertia", UNSET)

        vehicle_preset_overrides = cls(
            body_mass=body_mass,
            body_pitch_inertia=body_pitch_inertia,
            body_roll_inertia=body_roll_inertia,
            bogie_mass=bogie_mass,
            bogie_pitch_inertia=bogie_pitch_inertia,
            bogie_roll_inertia=bogie_roll_inertia,
            contact_c_h=contact_c_h,
            contact_law=contact_law,
            contact_rail_head_radius_m=contact_rail_head_radius_m,
            contact_wheel_radius_m=contact_wheel_radius_m,
            geometry_a=geometry_a,
            geometry_b1=geometry_b1,
            geometry_b2=geometry_b2,
            geometry_l=geometry_l,
            geometry_l_c=geometry_l_c,
            geometry_s=geometry_s,
            primary_c1=primary_c1,
            primary_k1=primary_k1,
            stops_central_clearance_down_m=stops_central_clearance_down_m,
            stops_central_clearance_up_m=stops_central_clearance_up_m,
            stops_central_k3_n_m3=stops_central_k3_n_m3,
            stops_central_k_n_m=stops_central_k_n_m,
            stops_primary_clearance_down_m=stops_primary_clearance_down_m,
            stops_primary_clearance_up_m=stops_primary_clearance_up_m,
            stops_primary_k3_n_m3=stops_primary_k3_n_m3,
            stops_primary_k_n_m=stops_primary_k_n_m,
            track_support_c3=track_support_c3,
            track_support_k3=track_support_k3,
            variants_electromechanical_c2=variants_electromechanical_c2,
            variants_electromechanical_i_max_a=variants_electromechanical_i_max_a,
            variants_electromechanical_k2=variants_electromechanical_k2,
            variants_electromechanical_k_e=variants_electromechanical_k_e,
            variants_electromechanical_l_a=variants_electromechanical_l_a,
            variants_electromechanical_r_a=variants_electromechanical_r_a,
            variants_electromechanical_r_n=variants_electromechanical_r_n,
            variants_spring_c2=variants_spring_c2,
            variants_spring_k2=variants_spring_k2,
            wheelset_mass=wheelset_mass,
            wheelset_roll_inertia=wheelset_roll_inertia,
        )

        return vehicle_preset_overrides
