"""Scenes: a scene file (or bare terrain) as the render service receives it."""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from typing import Iterator

from bathyray.programs import run_tool
from bathyray.v1 import render_service_pb2, scene_pb2

CHUNK_BYTES = 1 << 20  # as the C++ client cuts bundles (proto/scene_upload.h)


@dataclass
class Scene:
    """A scene the client has uploaded: its content id (SHA-256) and its bundle.

    ``info`` is the server's SceneInfo (bounds, triangle count, ...). The bundle is kept
    so that a server of a farm that lacks the scene gets it on demand.
    """
    scene_id: str
    path: str
    bundle: bytes = field(repr=False)
    info: scene_pb2.SceneInfo = field(default_factory=scene_pb2.SceneInfo, repr=False)

    def chunks(self) -> Iterator[render_service_pb2.SceneUploadChunk]:
        """The bundle in SceneUploadChunk slices of at most 1 MiB, in order."""
        total = len(self.bundle)
        for offset in range(0, total, CHUNK_BYTES):
            yield render_service_pb2.SceneUploadChunk(
                scene_id=self.scene_id, total_bytes=total, offset=offset,
                data=self.bundle[offset:offset + CHUNK_BYTES])


def read_scene(path: str) -> Scene:
    """The bundle and id of a scene file or bare terrain, by ``dynamics_client bundle``
    (the C++ client's reader: the same files give the same id)."""
    with tempfile.TemporaryDirectory(prefix="bathyray-scene-") as folder:
        out = os.path.join(folder, "bundle.pb")
        printed = run_tool("dynamics_client", ["bundle", "--scene", os.fspath(path), "--out", out],
                           f"scene {path}")
        with open(out, "rb") as bundle:
            data = bundle.read()
    return Scene(json.loads(printed)["scene_id"], os.fspath(path), data)
