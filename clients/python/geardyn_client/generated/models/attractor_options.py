from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.attractor_method import AttractorMethod, check_attractor_method
from ..types import UNSET, Unset

T = TypeVar("T", bound="AttractorOptions")


@_attrs_define
class AttractorOptions:
    """Where attractors are looked for, and how (the `attractors` object of a sweep, and the
    body of `POST /v1/attractors` besides its model and run settings).

        Attributes:
            method (AttractorMethod | Unset): How the initial states are followed to their attractors. Default: 'direct'.
            x_range (list[float] | Unset): Range of x0 `[min, max]` of the initial states. Default `[-2, 2]` (the paper's
                box).
            v_range (list[float] | Unset): Range of v0 `[min, max]` of the initial states. Default `[-2, 1]`.
            grid (list[int] | Unset): Grid `[nx, ny]` of initial states (direct, unless `samples` > 0) or of cells (cell
                mapping), both ends of each range included. Default `[40, 30]`.
            samples (int | Unset): Direct method: this many initial states drawn uniformly at random over the box
                instead of the grid (0 = use the grid). Basin fractions then come with their
                binomial standard error. Default 0. Default: 0.
            seed (int | Unset): Seed of the random initial states (the same seed gives the same states). Default 1. Default:
                1.
            margin (float | Unset): Cell mapping: margin of the cell space beyond the box, as a fraction of each range
                (as for impact maps). 0 ≤ margin ≤ 2; default 0.5. Default: 0.5.
            map_periods (int | Unset): Cell mapping: mesh periods per map step, 1 ≤ map_periods ≤ 16. Default 4. Default: 4.
            map_tolerance (float | Unset): Cell mapping: dopri5 tolerance of the cell images, 1e-12 ≤ map_tolerance ≤ 1e-3
                (exact images with the exact solver). Default 1e-6. Default: 1e-06.
            refine_boundaries (bool | Unset): Cell mapping: give every cell on a basin boundary of the cell map (a
                neighbour, of
                the 8, in another basin or the sink) a direct run from its centre, and then the
                neighbours of every cell whose run disagreed, until no run disagrees: the basins are
                then those of direct runs from the cell centres, at a fraction of the runs. Default
                true (false: Hsu's plain cell mapping). Default: True.
            match_distance (float | Unset): Sweeps: largest distance (in (x, v), between Poincaré sets) at which an
                attractor at
                one value is taken to continue one at the previous value when no continuation run
                decided it. 0 < match_distance ≤ 100; default 0.5. Default: 0.5.
    """

    method: AttractorMethod | Unset = "direct"
    x_range: list[float] | Unset = UNSET
    v_range: list[float] | Unset = UNSET
    grid: list[int] | Unset = UNSET
    samples: int | Unset = 0
    seed: int | Unset = 1
    margin: float | Unset = 0.5
    map_periods: int | Unset = 4
    map_tolerance: float | Unset = 1e-06
    refine_boundaries: bool | Unset = True
    match_distance: float | Unset = 0.5

    def to_dict(self) -> dict[str, Any]:
        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method

        x_range: list[float] | Unset = UNSET
        if not isinstance(self.x_range, Unset):
            x_range = self.x_range

        v_range: list[float] | Unset = UNSET
        if not isinstance(self.v_range, Unset):
            v_range = self.v_range

        grid: list[int] | Unset = UNSET
        if not isinstance(self.grid, Unset):
            grid = self.grid

        samples = self.samples

        seed = self.seed

        margin = self.margin

        map_periods = self.map_periods

        map_tolerance = self.map_tolerance

        refine_boundaries = self.refine_boundaries

        match_distance = self.match_distance

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if method is not UNSET:
            field_dict["method"] = method
        if x_range is not UNSET:
            field_dict["x_range"] = x_range
        if v_range is not UNSET:
            field_dict["v_range"] = v_range
        if grid is not UNSET:
            field_dict["grid"] = grid
        if samples is not UNSET:
            field_dict["samples"] = samples
        if seed is not UNSET:
            field_dict["seed"] = seed
        if margin is not UNSET:
            field_dict["margin"] = margin
        if map_periods is not UNSET:
            field_dict["map_periods"] = map_periods
        if map_tolerance is not UNSET:
            field_dict["map_tolerance"] = map_tolerance
        if refine_boundaries is not UNSET:
            field_dict["refine_boundaries"] = refine_boundaries
        if match_distance is not UNSET:
            field_dict["match_distance"] = match_distance

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        _method = d.pop("method", UNSET)
        method: AttractorMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = check_attractor_method(_method)

        x_range = cast(list[float], d.pop("x_range", UNSET))

        v_range = cast(list[float], d.pop("v_range", UNSET))

        grid = cast(list[int], d.pop("grid", UNSET))

        samples = d.pop("samples", UNSET)

        seed = d.pop("seed", UNSET)

        margin = d.pop("margin", UNSET)

        map_periods = d.pop("map_periods", UNSET)

        map_tolerance = d.pop("map_tolerance", UNSET)

        refine_boundaries = d.pop("refine_boundaries", UNSET)

        match_distance = d.pop("match_distance", UNSET)

        attractor_options = cls(
            method=method,
            x_range=x_range,
            v_range=v_range,
            grid=grid,
            samples=samples,
            seed=seed,
            margin=margin,
            map_periods=map_periods,
            map_tolerance=map_tolerance,
            refine_boundaries=refine_boundaries,
            match_distance=match_distance,
        )

        return attractor_options
