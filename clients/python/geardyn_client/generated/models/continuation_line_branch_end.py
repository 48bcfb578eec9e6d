from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.continuation_line_branch_end_type import (
    ContinuationLineBranchEndType,
    check_continuation_line_branch_end_type,
)
from ..models.end_reason import EndReason, check_end_reason
from ..types import UNSET, Unset

T = TypeVar("T", bound="ContinuationLineBranchEnd")


@_attrs_define
class ContinuationLineBranchEnd:
    """The end of a branch or a curve, with the reason.

    Attributes:
        branch (int):
        reason (EndReason): Why a branch or a curve ended.
        value (float): The first parameter's value at the last point.
        detail (str):
        type_ (ContinuationLineBranchEndType):
        curve (int | None | Unset): For a curve's end: the curve's id (`branch` is then its branch of origin).
    """

    branch: int
    reason: EndReason
    value: float
    detail: str
    type_: ContinuationLineBranchEndType
    curve: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        branch = self.branch

        reason: str = self.reason

        value = self.value

        detail = self.detail

        type_: str = self.type_

        curve: int | None | Unset
        if isinstance(self.curve, Unset):
            curve = UNSET
        else:
            curve = self.curve

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "branch": branch,
                "reason": reason,
                "value": value,
                "detail": detail,
                "type": type_,
            }
        )
        if curve is not UNSET:
            field_dict["curve"] = curve

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        branch = d.pop("branch")

        reason = check_end_reason(d.pop("reason"))

        value = d.pop("value")

        detail = d.pop("detail")

        type_ = check_continuation_line_branch_end_type(d.pop("type"))

        def _parse_curve(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("int | None | Unset", data)

        curve = _parse_curve(d.pop("curve", UNSET))

        continuation_line_branch_end = cls(
            branch=branch,
            reason=reason,
            value=value,
            detail=detail,
            type_=type_,
            curve=curve,
        )

        continuation_line_branch_end.additional_properties = d
        return continuation_line_branch_end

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
