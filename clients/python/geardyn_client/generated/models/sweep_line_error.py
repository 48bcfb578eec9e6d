from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.sweep_line_error_type import (
    SweepLineErrorType,
    check_sweep_line_error_type,
)
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.field_problem import FieldProblem


T = TypeVar("T", bound="SweepLineError")


@_attrs_define
class SweepLineError:
    """The last line of a sweep that failed midway (time limit, shutdown, integration).

    Attributes:
        problem_type (str): The problem's URI, `urn:geardyn:problem:<kind>` (see `Problem.type`).
        title (str): A short summary of the kind of problem.
        status (int): The HTTP status the request would have had, had it failed before streaming.
        detail (str): What went wrong.
        type_ (SweepLineErrorType):
        errors (list[FieldProblem] | Unset): The offending fields, if any.
    """

    problem_type: str
    title: str
    status: int
    detail: str
    type_: SweepLineErrorType
    errors: list[FieldProblem] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        problem_type = self.problem_type

        title = self.title

        status = self.status

        detail = self.detail

        type_: str = self.type_

        errors: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.errors, Unset):
            errors = []
            for errors_item_data in self.errors:
                errors_item = errors_item_data.to_dict()
                errors.append(errors_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "problem_type": problem_type,
                "title": title,
                "status": status,
                "detail": detail,
                "type": type_,
            }
        )
        if errors is not UNSET:
            field_dict["errors"] = errors

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.field_problem import FieldProblem

        d = dict(src_dict)
        problem_type = d.pop("problem_type")

        title = d.pop("title")

        status = d.pop("status")

        detail = d.pop("detail")

        type_ = check_sweep_line_error_type(d.pop("type"))

        _errors = d.pop("errors", UNSET)
        errors: list[FieldProblem] | Unset = UNSET
        if _errors is not UNSET:
            errors = []
            for errors_item_data in _errors:
                errors_item = FieldProblem.from_dict(errors_item_data)

                errors.append(errors_item)

        sweep_line_error = cls(
            problem_type=problem_type,
            title=title,
            status=status,
            detail=detail,
            type_=type_,
            errors=errors,
        )

        sweep_line_error.additional_properties = d
        return sweep_line_error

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
