from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.sweep_direction import SweepDirection, check_sweep_direction
from ..models.sweep_line_attractors_type import (
    SweepLineAttractorsType,
    check_sweep_line_attractors_type,
)

if TYPE_CHECKING:
    from ..models.found_attractor import FoundAttractor


T = TypeVar("T", bound="SweepLineAttractors")


@_attrs_define
class SweepLineAttractors:
    """With `attractors`: the attractors at one parameter value, with persistent ids, born
    and lost.

        Attributes:
            index (int): Position in the stream, from 0.
            value (float): The parameter's value.
            direction (SweepDirection): Which way a sweep runs.
            attractors (list[FoundAttractor]): The attractors at this value; ids persist from value to value while an
                attractor
                exists (matched by continuation from its previous state, else by the distance of
                Poincaré sets).
            born (list[int]): Ids that appear at this value (all of them at the first value).
            lost (list[int]): Ids of the previous value that are gone.
            type_ (SweepLineAttractorsType):
    """

    index: int
    value: float
    direction: SweepDirection
    attractors: list[FoundAttractor]
    born: list[int]
    lost: list[int]
    type_: SweepLineAttractorsType
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        index = self.index

        value = self.value

        direction: str = self.direction

        attractors = []
        for attractors_item_data in self.attractors:
            attractors_item = attractors_item_data.to_dict()
            attractors.append(attractors_item)

        born = self.born

        lost = self.lost

        type_: str = self.type_

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "index": index,
                "value": value,
                "direction": direction,
                "attractors": attractors,
                "born": born,
                "lost": lost,
                "type": type_,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.found_attractor import FoundAttractor

        d = dict(src_dict)
        index = d.pop("index")

        value = d.pop("value")

        direction = check_sweep_direction(d.pop("direction"))

        attractors = []
        _attractors = d.pop("attractors")
        for attractors_item_data in _attractors:
            attractors_item = FoundAttractor.from_dict(attractors_item_data)

            attractors.append(attractors_item)

        born = cast(list[int], d.pop("born"))

        lost = cast(list[int], d.pop("lost"))

        type_ = check_sweep_line_attractors_type(d.pop("type"))

        sweep_line_attractors = cls(
            index=index,
            value=value,
            direction=direction,
            attractors=attractors,
            born=born,
            lost=lost,
            type_=type_,
        )

        sweep_line_attractors.additional_properties = d
        return sweep_line_attractors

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
