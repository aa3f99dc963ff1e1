"""The one exception type of the package."""

from __future__ import annotations

from typing import Optional

import grpc


class BathyrayError(Exception):
    """A failed Bathyray call.

    ``code`` is the gRPC status (``grpc.StatusCode``) the render service or the control
    port answered, or ``None`` for failures outside gRPC (a program that exited, a file
    that could not be read); ``details`` is the server's message, which names the field
    and value it refused (``"spec.samples_per_channel must be ..."``).
    """

    def __init__(self, message: str, code: Optional[grpc.StatusCode] = None,
                 details: str = "") -> None:
        super().__init__(message)
        self.code = code
        self.details = details

    @classmethod
    def from_rpc(cls, what: str, error: grpc.RpcError) -> "BathyrayError":
        code = error.code() if hasattr(error, "code") else None
        details = error.details() if hasattr(error, "details") else str(error)
        name = code.name if code is not None else "UNKNOWN"
        return cls(f"{what} failed ({name}): {details}", code, details or "")

    @classmethod
    def from_status(cls, what: str, status_code: int, message: str) -> "BathyrayError":
        code = _CODES.get(status_code)
        name = code.name if code is not None else str(status_code)
        return cls(f"{what} failed ({name}): {message}", code, message)


_CODES = {code.value[0]: code for code in grpc.StatusCode}
