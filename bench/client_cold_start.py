#!/usr/bin/env python3
"""Cold start of the thin dynamics_client: from starting the process to its first gRPC
request on the wire.

A stand-in render server listens on loopback and speaks just enough HTTP/2 for a gRPC
client to send its first call (it answers the connection preface with SETTINGS and
acknowledges the client's); the time of the first HEADERS frame of a client stream is
the first request. The client is started RUNS times on a scenario (default: the URIS
survey) with --server pointing there, then killed. Prints min / median / max in ms and
the time to the TCP connection, for the report (docs/benchmarks.md).

Usage: client_cold_start.py --client build/dynamics_client/dynamics_client
                            [--scenario FILE] [--runs 15]
"""
import argparse
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time

PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n"
SETTINGS, HEADERS = 0x4, 0x1
ACK = 0x1


def frame(kind, flags, stream, payload=b""):
    return len(payload).to_bytes(3, "big") + bytes([kind, flags]) + stream.to_bytes(4, "big") + payload


def read_exact(conn, n):
    data = b""
    while len(data) < n:
        chunk = conn.recv(n - len(data))
        if not chunk:
            raise EOFError("the client closed the connection")
        data += chunk
    return data


def one_run(client, scenario, out_dir):
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.bind(("127.0.0.1", 0))
    listener.listen(4)
    listener.settimeout(20)
    port = listener.getsockname()[1]
    start = time.monotonic()
    proc = subprocess.Popen([client, "run", "--scenario", scenario, "--server", f"127.0.0.1:{port}",
                             "--out", out_dir], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        conn, _ = listener.accept()
        connected = time.monotonic()
        conn.settimeout(20)
        if read_exact(conn, len(PREFACE)) != PREFACE:
            raise RuntimeError("not an HTTP/2 client preface")
        conn.sendall(frame(SETTINGS, 0, 0))
        while True:
            header = read_exact(conn, 9)
            length = int.from_bytes(header[0:3], "big")
            kind, flags = header[3], header[4]
            stream = int.from_bytes(header[5:9], "big") & 0x7FFFFFFF
            read_exact(conn, length)
            if kind == SETTINGS and not flags & ACK:
                conn.sendall(frame(SETTINGS, ACK, 0))
            if kind == HEADERS and stream % 2 == 1:
                first = time.monotonic()
                break
        conn.close()
    finally:
        proc.kill()
        proc.wait()
        listener.close()
    return (connected - start) * 1e3, (first - start) * 1e3


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser()
    parser.add_argument("--client", required=True)
    parser.add_argument("--scenario", default=os.path.join(here, "..", "dynamics_client", "scenarios",
                                                           "uris_survey.yaml"))
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()
    connects, firsts = [], []
    with tempfile.TemporaryDirectory() as tmp:
        one_run(args.client, args.scenario, os.path.join(tmp, "warmup"))  # page cache
        for i in range(args.runs):
            c, f = one_run(args.client, args.scenario, os.path.join(tmp, f"run{i}"))
            connects.append(c)
            firsts.append(f)
    def row(name, values):
        return (f"{name}: median {statistics.median(values):.1f} ms "
                f"(min {min(values):.1f}, max {max(values):.1f}, {len(values)} runs)")
    print(row("client cold start to its TCP connection", connects))
    print(row("client cold start to its first request", firsts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
