"""bathyray.wire reads packed fields from serialized bytes exactly as protobuf parses them."""

import numpy as np

from bathyray import wire
from bathyray.v1 import multibeam_pb2, side_scan_pb2


def test_packed_varints_of_every_length():
    for values in ([], list(range(100)), list(range(0, 70000, 7)),
                   [0, 127, 128, 16383, 16384, 2 ** 21, 2 ** 28, 2 ** 32 - 1, 5]):
        raw = side_scan_pb2.SideScanResult(port_quantised=values).SerializeToString()
        spans = wire.length_delimited(raw).get(5, [])
        got = wire.packed_varint(raw, spans, np.uint32)
        assert got.dtype == np.uint32 and got.tolist() == values


def test_packed_floats_and_doubles():
    rng = np.random.default_rng(3)
    port = rng.normal(120, 20, 2048).astype(np.float32)
    m = side_scan_pb2.SideScanResult(port=port.tolist(), sample_spacing_m=0.03)
    raw = m.SerializeToString()
    got = wire.packed_fixed(raw, wire.length_delimited(raw)[3], "<f4")
    assert np.array_equal(got, port) and got.flags.writeable
    beam = multibeam_pb2.MultibeamBeam(point_ned_m=[1.0 / 3.0, -2.5, 40.125])
    raw = beam.SerializeToString()
    assert wire.packed_fixed(raw, wire.length_delimited(raw)[5], "<f8").tolist() == \
        list(beam.point_ned_m)


def test_sub_message_spans_and_skipped_fields():
    inner = side_scan_pb2.SideScanResult(t_s=2.5, port=[1.5, 2.5], rays_traced=77)
    raw = inner.SerializeToString()
    fields = wire.length_delimited(raw)
    assert set(fields) == {3}  # t_s (64-bit) and rays_traced (varint) are skipped
    start, end = fields[3][0]
    assert end - start == 8
