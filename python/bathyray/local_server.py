"""A render_server of one's own on a free loopback port, for as long as a with-block."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import tempfile
from dataclasses import dataclass
from typing import Iterator, Optional, Sequence

from bathyray.programs import find_program, wait_for_port_file


@dataclass
class LocalServer:
    """The running server: ``address`` ("127.0.0.1:PORT") for RenderClient."""
    address: str
    port: int
    process: subprocess.Popen


@contextlib.contextmanager
def local_server(threads: Optional[int] = None, memory_limit_mb: Optional[int] = None,
                 extra_args: Sequence[str] = (), startup_timeout_s: float = 30.0,
                 log_path: Optional[str] = None) -> Iterator[LocalServer]:
    """Starts ``render_server --listen 127.0.0.1:0`` (the port it picked is read from its
    --port-file), yields a LocalServer, and stops the server (SIGTERM, then SIGKILL after
    5 s) when the block ends, also when the block raises. ``log_path`` receives the
    server's output (default: discarded)."""
    program = find_program("render_server")
    with tempfile.TemporaryDirectory(prefix="bathyray-server-") as folder:
        port_file = os.path.join(folder, "port")
        args = [program, "--listen", "127.0.0.1:0", "--port-file", port_file, "--drain-seconds", "0"]
        if threads is not None:
            args += ["--threads", str(threads)]
        if memory_limit_mb is not None:
            args += ["--memory-limit-mb", str(memory_limit_mb)]
        args += list(extra_args)
        log = open(log_path, "ab") if log_path else subprocess.DEVNULL
        try:
            process = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT
                                       if log_path else subprocess.DEVNULL)
        finally:
            if log_path:
                log.close()
        try:
            port = wait_for_port_file(process, port_file, startup_timeout_s,
                                      lambda: "render_server (give log_path= to see its output)")
            yield LocalServer(f"127.0.0.1:{port}", port, process)
        finally:
            _stop(process)


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is not None:
        return
    process.send_signal(signal.SIGTERM)
    try:
        process.wait(timeout=5.0)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
