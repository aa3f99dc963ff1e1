"""Bathyray's programs, as the package finds and runs them.

The package leaves to Bathyray's own programs what must match the C++ client byte for
byte: ``dynamics_client bundle`` reads scene files and computes their content id,
``dynamics_client spec`` resolves sensor specs (default spec + file), ``render_server``
renders, ``dynamics_client run`` flies. Each is looked for in this order: the variable
``BATHYRAY_RENDER_SERVER`` / ``BATHYRAY_DYNAMICS_CLIENT`` (a full path), the folders the
build or the install recorded in ``bathyray/_locations.py``, then ``PATH``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from typing import Callable, List, Sequence

from bathyray.errors import BathyrayError

try:
    from bathyray._locations import PROGRAM_DIRS
except ImportError:  # the sources tree, not a built package
    PROGRAM_DIRS = {}

_VARIABLES = {"render_server": "BATHYRAY_RENDER_SERVER",
              "dynamics_client": "BATHYRAY_DYNAMICS_CLIENT"}


def find_program(name: str) -> str:
    """Full path of render_server or dynamics_client; BathyrayError naming where it looked."""
    variable = _VARIABLES[name]
    tried: List[str] = []
    explicit = os.environ.get(variable)
    if explicit:
        if os.access(explicit, os.X_OK):
            return explicit
        raise BathyrayError(f"{variable}={explicit!r} is not an executable file")
    for folder in PROGRAM_DIRS.get(name, ()):
        candidate = os.path.join(folder, name)
        tried.append(candidate)
        if os.access(candidate, os.X_OK):
            return candidate
    found = shutil.which(name)
    if found:
        return found
    raise BathyrayError(f"cannot find the program {name}: tried {', '.join(tried) or 'no folder'} "
                        f"and PATH; set {variable} to its full path")


def run_tool(name: str, args: Sequence[str], what: str) -> str:
    """Runs a Bathyray program to completion; its stdout, or BathyrayError with its stderr."""
    program = find_program(name)
    completed = subprocess.run([program, *args], capture_output=True, text=True, check=False)
    if completed.returncode != 0:
        message = completed.stderr.strip() or completed.stdout.strip()
        raise BathyrayError(f"{what}: {message} (exit code {completed.returncode})",
                            details=message)
    return completed.stdout


def wait_for_port_file(process: subprocess.Popen, port_file: str, timeout_s: float,
                       describe: Callable[[], str]) -> int:
    """The port a starting program writes to its --port-file (render_server,
    dynamics_client --control-port-file); BathyrayError with describe()'s text when the
    program exits first or timeout_s passes."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise BathyrayError(f"{describe()} exited with code {process.returncode} before "
                                "its port opened")
        try:
            with open(port_file, encoding="ascii") as f:
                text = f.read().strip()
            if text:
                return int(text)
        except FileNotFoundError:
            pass
        time.sleep(0.02)
    raise BathyrayError(f"{describe()} did not open its port within {timeout_s} s")
