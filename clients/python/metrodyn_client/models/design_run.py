from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bound_hit import BoundHit
    from ..models.design_run_pieces_item import DesignRunPiecesItem
    from ..models.evaluation import Evaluation
    from ..models.residual import Residual


T = TypeVar("T", bound="DesignRun")


@_attrs_define
class DesignRun:
    """What one start (one piece) found.

    Attributes:
        best (Evaluation): One evaluation as reported: the point, what it scored, and (for calibration) the residuals.
        evaluations (list[Evaluation]):
        pieces (list[DesignRunPiecesItem]): The best point of this start with its full indicator table at every design
            speed
            (pieces as in `StudyResult.pieces`; an object here, as a piece holds this run).
        start (int):
        at_bound (list[BoundHit] | Unset):
        residuals (list[Residual] | Unset): Calibration: per target, model value and relative residual; and bounds
            reached.
    """

    best: Evaluation
    evaluations: list[Evaluation]
    pieces: list[DesignRunPiecesItem]
    start: int
    at_bound: list[BoundHit] | Unset = UNSET
    residuals: list[Residual] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        best = self.best.to_dict()

        evaluations = []
        for evaluations_item_data in self.evaluations:
            evaluations_item = evaluations_item_data.to_dict()
            evaluations.append(evaluations_item)

        pieces = []
        for pieces_item_data in self.pieces:
            pieces_item = pieces_item_data.to_dict()
            pieces.append(pieces_item)

        start = self.start

        at_bound: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.at_bound, Unset):
            at_bound = []
            for at_bound_item_data in self.at_bound:
                at_bound_item = at_bound_item_data.to_dict()
                at_bound.append(at_bound_item)

        residuals: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.residuals, Unset):
            residuals = []
            for residuals_item_data in self.residuals:
                residuals_item = residuals_item_data.to_dict()
                residuals.append(residuals_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "best": best,
                "evaluations": evaluations,
                "pieces": pieces,
                "start": start,
            }
        )
        if at_bound is not UNSET:
            field_dict["at_bound"] = at_bound
        if residuals is not UNSET:
            field_dict["residuals"] = residuals

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.bound_hit import BoundHit  # noqa: PLC0415
        from ..models.design_run_pieces_item import DesignRunPiecesItem  # noqa: PLC0415
        from ..models.evaluation import Evaluation  # noqa: PLC0415
        from ..models.residual import Residual  # noqa: PLC0415

        d = dict(src_dict)
        best = Evaluation.from_dict(d.pop("best"))

        evaluations = []
        _evaluations = d.pop("evaluations")
        for evaluations_item_data in _evaluations:
            evaluations_item = Evaluation.from_dict(evaluations_item_data)

            evaluations.append(evaluations_item)

        pieces = []
        _pieces = d.pop("pieces")
        for pieces_item_data in _pieces:
            pieces_item = DesignRunPiecesItem.from_dict(pieces_item_data)

            pieces.append(pieces_item)

        start = d.pop("start")

        _at_bound = d.pop("at_bound", UNSET)
        at_bound: list[BoundHit] | Unset = UNSET
        if _at_bound is not UNSET:
            at_bound = []
            for at_bound_item_data in _at_bound:
                at_bound_item = BoundHit.from_dict(at_bound_item_data)

                at_bound.append(at_bound_item)

        _residuals = d.pop("residuals", UNSET)
        residuals: list[Residual] | Unset = UNSET
        if _residuals is not UNSET:
            residuals = []
            for residuals_item_data in _residuals:
                residuals_item = Residual.from_dict(residuals_item_data)

                residuals.append(residuals_item)

        design_run = cls(
            best=best,
            evaluations=evaluations,
            pieces=pieces,
            start=start,
            at_bound=at_bound,
            residuals=residuals,
        )

        design_run.additional_properties = d
        return design_run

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
