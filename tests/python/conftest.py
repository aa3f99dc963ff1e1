"""Shared fixtures: one render_server for the module, the repository's files."""

import os

import pytest

import bathyray

SOURCE_DIR = os.environ.get("BATHYRAY_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


def source_path(*parts: str) -> str:
    return os.path.join(SOURCE_DIR, *parts)


@pytest.fixture(scope="module")
def server():
    with bathyray.local_server(threads=2) as running:
        yield running


@pytest.fixture(scope="module")
def client(server):
    with bathyray.RenderClient(server.address) as c:
        c.wait_until_ready()
        yield c
