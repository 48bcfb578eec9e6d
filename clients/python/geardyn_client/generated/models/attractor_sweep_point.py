from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.sweep_direction import SweepDirection, check_sweep_direction

if TYPE_CHECKING:
    from ..models.found_attractor import FoundAttractor


T = TypeVar("T", bound="AttractorSweepPoint")


@_attrs_define
class AttractorSweepPoint:
    """One parameter value of a sweep with attractors (one NDJSON line, `"type": "attractors"`).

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
    """

    index: int
    value: float
    direction: SweepDirection
    attractors: list[FoundAttractor]
    born: list[int]
    lost: list[int]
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

        attractor_sweep_point = cls(
            index=index,
            value=value,
            direction=direction,
            attractors=attractors,
            born=born,
            lost=lost,
        )

        attractor_sweep_point.additional_properties = d
        return attractor_sweep_point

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
