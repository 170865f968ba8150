from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.continuous_comfort import ContinuousComfort


T = TypeVar("T", bound="ComfortDetails")


@_attrs_define
class ComfortDetails:
    """What the EN 12299 indicators of a piece rest on, and the comfort class of the vertical
    term of N_MV (docs/model.md §5).

        Attributes:
            block_s (float): Length of the running window and of the blocks, s.
            blocks (int): Whole 5 s blocks in each realization's record; 0 by the spectral method, or when the
                record is shorter than 5 s (the windowed terms are then absent, and a flag says why).
            nmv_vertical_class (list[None | str]): The comfort class of the vertical term of N_MV above pivots 1 and 2
                (`en12299_nmv_z1`,
                `en12299_nmv_z2`): `very comfortable` (< 1), `comfortable` (1–2), `medium` (2–4),
                `uncomfortable` (4–5), `very uncomfortable` (≥ 5); null where the term is absent or
                rests on fewer than `blocks_required` blocks (`nmv_blocks`).
            blocks_required (int | Unset): The blocks EN 12299's mean comfort takes (60, 5 min of running): with fewer
                `nmv_blocks`, the N_MV terms are reported without a comfort class, and a flag says so.
            continuous_comfort (ContinuousComfort | None | Unset):
            nmv_blocks (int | None | Unset): The 5 s blocks the N_MV terms rest on: every realization's, pooled (`blocks` ×
                `realizations`); absent in results stored before the terms were pooled.
    """

    block_s: float
    blocks: int
    nmv_vertical_class: list[None | str]
    blocks_required: int | Unset = UNSET
    continuous_comfort: ContinuousComfort | None | Unset = UNSET
    nmv_blocks: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.continuous_comfort import ContinuousComfort  # noqa: PLC0415

        block_s = self.block_s

        blocks = self.blocks

        nmv_vertical_class = []
        for nmv_vertical_class_item_data in self.nmv_vertical_class:
            nmv_vertical_class_item: None | str
            nmv_vertical_class_item = nmv_vertical_class_item_data
            nmv_vertical_class.append(nmv_vertical_class_item)

        blocks_required = self.blocks_required

        continuous_comfort: dict[str, Any] | None | Unset
        if isinstance(self.continuous_comfort, Unset):
            continuous_comfort = UNSET
        elif isinstance(self.continuous_comfort, ContinuousComfort):
            continuous_comfort = self.continuous_comfort.to_dict()
        else:
            continuous_comfort = self.continuous_comfort

        nmv_blocks: int | None | Unset
        if isinstance(self.nmv_blocks, Unset):
            nmv_blocks = UNSET
        else:
            nmv_blocks = self.nmv_blocks

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "block_s": block_s,
                "blocks": blocks,
                "nmv_vertical_class": nmv_vertical_class,
            }
        )
        if blocks_required is not UNSET:
            field_dict["blocks_required"] = blocks_required
        if continuous_comfort is not UNSET:
            field_dict["continuous_comfort"] = continuous_comfort
        if nmv_blocks is not UNSET:
            field_dict["nmv_blocks"] = nmv_blocks

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.continuous_comfort import ContinuousComfort  # noqa: PLC0415

        d = dict(src_dict)
        block_s = d.pop("block_s")

        blocks = d.pop("blocks")

        nmv_vertical_class = []
        _nmv_vertical_class = d.pop("nmv_vertical_class")
        for nmv_vertical_class_item_data in _nmv_vertical_class:

            def _parse_nmv_vertical_class_item(data: object) -> None | str:
                if data is None:
                    return data
                return cast(None | str, data)

            nmv_vertical_class_item = _parse_nmv_vertical_class_item(nmv_vertical_class_item_data)

            nmv_vertical_class.append(nmv_vertical_class_item)

        blocks_required = d.pop("blocks_required", UNSET)

        def _parse_continuous_comfort(data: object) -> ContinuousComfort | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                continuous_comfort_type_0 = ContinuousComfort.from_dict(data)

                return continuous_comfort_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ContinuousComfort | None | Unset, data)

        continuous_comfort = _parse_continuous_comfort(d.pop("continuous_comfort", UNSET))

        def _parse_nmv_blocks(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        nmv_blocks = _parse_nmv_blocks(d.pop("nmv_blocks", UNSET))

        comfort_details = cls(
            block_s=block_s,
            blocks=blocks,
            nmv_vertical_class=nmv_vertical_class,
            blocks_required=blocks_required,
            continuous_comfort=continuous_comfort,
            nmv_blocks=nmv_blocks,
        )

        comfort_details.additional_properties = d
        return comfort_details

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
