"""POST /v1/mesh-stiffness against the involute contact ratio; problems as exceptions."""

import math

import numpy as np
import pytest

from geardyn_client import ProblemError
from geardyn_client.generated.models import GearGeometry, MeshStiffnessReport


def involute_contact_ratio(z1, z2, m, alpha_deg=20.0, ha=1.0):
    """ε = (√(ra1² − rb1²) + √(ra2² − rb2²) − a sin α) / (π m cos α), standard gears."""
    al = math.radians(alpha_deg)
    r1, r2 = z1 * m / 2, z2 * m / 2
    path = (
        math.sqrt((r1 + ha * m) ** 2 - (r1 * math.cos(al)) ** 2)
        + math.sqrt((r2 + ha * m) ** 2 - (r2 * math.cos(al)) ** 2)
        - (r1 + r2) * math.sin(al)
    )
    return path / (math.pi * m * math.cos(al))


@pytest.mark.parametrize("z1,z2", [(34, 34), (20, 50)])
def test_mesh_stiffness_contact_ratio_is_the_involute_one(gd, z1, z2):
    r = gd.mesh_stiffness(GearGeometry(z1=z1, z2=z2, module_mm=3, face_width_mm=20))
    assert isinstance(r, MeshStiffnessReport)
    assert r.contact_ratio == pytest.approx(involute_contact_ratio(z1, z2, 3), abs=1e-9)
    if (z1, z2) == (34, 34):
        assert r.contact_ratio == pytest.approx(1.68, abs=0.005)  # the paper's ε
    k = np.asarray(r.mesh.stiffness)
    theta = np.asarray(r.mesh.theta)
    assert k.shape == theta.shape and (k > 0).all()
    # The exact mean and the mean of the samples agree to the sampling error.
    assert float(np.mean(k)) == pytest.approx(r.mean_stiffness, rel=0.02)
    # Two pairs in contact over the first ε − 1 of the period.
    two = np.asarray(r.mesh.pairs_in_contact) == 2
    assert two.mean() == pytest.approx(r.contact_ratio - 1, abs=0.02)


def test_invalid_request_raises_a_problem_naming_the_field(gd):
    with pytest.raises(ProblemError) as e:
        gd.simulate(model={"stiffness": {"kind": "rectangular", "contact_ratio": 2.5}})
    p = e.value
    assert p.status == 422
    assert p.type.startswith("urn:geardyn:problem:")
    assert "model.stiffness.contact_ratio" in p.fields
    assert p.title and p.detail
    assert p.raw["status"] == 422


def test_over_limit_sweep_is_refused_before_streaming(gd):
    with pytest.raises(ProblemError) as e:
        gd.sweep(points=10**9)
    assert e.value.status == 422 and e.value.fields == ["points"]


def test_unknown_field_and_unknown_route(gd):
    with pytest.raises(ProblemError) as e:
        gd.impact_map(grid=[4, 4], colour="red")
    assert e.value.status == 422 and any(
        "colour" in f or "colour" in m.message for f, m in zip(e.value.fields, e.value.errors)
    )
    with pytest.raises(ProblemError) as e:
        gd.request_json("GET", "/v1/nothing-here")
    assert e.value.status == 404 and e.value.type.startswith("urn:geardyn:problem:")
