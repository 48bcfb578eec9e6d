"""The suite runs against a real geardyn service: GEARDYN_URL (default
http://127.0.0.1:8080). `.ci/run` starts one on a free loopback port with small limits."""

import os

import httpx
import pytest

from geardyn_client import GeardynClient


@pytest.fixture(scope="session")
def base_url() -> str:
    url = os.environ.get("GEARDYN_URL", "http://127.0.0.1:8080")
    try:
        httpx.get(url + "/healthz", timeout=5).raise_for_status()
    except httpx.HTTPError as e:
        pytest.exit(f"no geardyn service at {url} ({e}); start one or set GEARDYN_URL", returncode=2)
    return url


@pytest.fixture()
def gd(base_url: str):
    with GeardynClient(base_url, timeout=120) as client:
        yield client
