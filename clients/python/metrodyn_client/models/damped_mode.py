from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mode_kind import ModeKind

T = TypeVar("T", bound="DampedMode")


@_attrs_define
class DampedMode:
    """One mode of the damped system: an eigenvalue λ of the state matrix A (one of each
    conjugate pair).

        Attributes:
            damping_ratio (float): −Re λ/|λ|.
            eigenvalue_im (float):
            eigenvalue_re (float):
            frequency_hz (float): Damped frequency |Im λ|/2π (0 for an overdamped or absorber-circuit mode).
            kind (ModeKind): Kind of motion a mode is labelled with. The eight mechanical labels are those of
                Table 3 (and of `fit.table3_paper_hz` in the preset); "absorber circuit" marks the
                current modes of the electromechanical variant.
            natural_hz (float): |λ|/2π, the undamped frequency of a single-degree-of-freedom mode with this λ.
            share (float): Kinetic-energy share of `kind` in the displacement part of the eigenvector; for an
                absorber-circuit mode, the share of the inductances' magnetic energy in the mode's
                total energy.
    """

    damping_ratio: float
    eigenvalue_im: float
    eigenvalue_re: float
    frequency_hz: float
    kind: ModeKind
    natural_hz: float
    share: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        damping_ratio = self.damping_ratio

        eigenvalue_im = self.eigenvalue_im

        eigenvalue_re = self.eigenvalue_re

        frequency_hz = self.frequency_hz

        kind = self.kind.value

        natural_hz = self.natural_hz

        share = self.share

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "damping_ratio": damping_ratio,
                "eigenvalue_im": eigenvalue_im,
                "eigenvalue_re": eigenvalue_re,
                "frequency_hz": frequency_hz,
                "kind": kind,
                "natural_hz": natural_hz,
                "share": share,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        damping_ratio = d.pop("damping_ratio")

        eigenvalue_im = d.pop("eigenvalue_im")

        eigenvalue_re = d.pop("eigenvalue_re")

        frequency_hz = d.pop("frequency_hz")

        kind = ModeKind(d.pop("kind"))

        natural_hz = d.pop("natural_hz")

        share = d.pop("share")

        damped_mode = cls(
            damping_ratio=damping_ratio,
            eigenvalue_im=eigenvalue_im,
            eigenvalue_re=eigenvalue_re,
            frequency_hz=frequency_hz,
            kind=kind,
            natural_hz=natural_hz,
            share=share,
        )

        damped_mode.additional_properties = d
        return damped_mode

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
