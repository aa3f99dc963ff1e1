#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into tests/fuzz/corpus/<target>/.

Small valid inputs per format (plus a few near-misses the readers must refuse), written
from this one script so that they can be regenerated and reviewed. Binary protobuf seeds
are encoded from the text protos below with `protoc --encode`. Run from anywhere:
    python3 tests/fuzz/make_seeds.py
"""
import pathlib
import shutil
import struct
import subprocess
import zlib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"


def write(target, name, content):
    path = CORPUS / target / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(content if isinstance(content, bytes) else content.encode())


# ---- terrain grids -------------------------------------------------------------------
def asc(rows, cols, corner=False, nodata=None, value=lambda r, c: -30.0 - 0.5 * r + 0.25 * c, crlf=False):
    lines = [f"ncols {cols}", f"nrows {rows}",
             f"{'xllcorner' if corner else 'xllcenter'} 100",
             f"{'yllcorner' if corner else 'yllcenter'} 200", "cellsize 2"]
    if nodata is not None:
        lines.append(f"NODATA_value {nodata}")
    for r in range(rows):
        lines.append(" ".join(
            str(nodata) if nodata is not None and (r + c) % 5 == 4 else f"{value(r, c):.3f}" for c in range(cols)))
    return ("\r\n" if crlf else "\n").join(lines) + "\n"


write("fuzz_esri_ascii", "grid_3x4.asc", asc(3, 4))
write("fuzz_esri_ascii", "grid_corner_nodata.asc", asc(4, 5, corner=True, nodata=-9999))
write("fuzz_esri_ascii", "grid_crlf.asc", asc(2, 3, crlf=True))
write("fuzz_esri_ascii", "grid_upper_keys.asc",
      "NCOLS 2\nNROWS 2\nXLLCENTER 0\nYLLCENTER 0\nCELLSIZE 1.5\n-1 -2\n-3 -4e0\n")
# The first 3 rows of terrains/flat_30m.asc (41 x 41), declared as 3 rows.
flat = (ROOT / "terrains" / "flat_30m.asc").read_text().splitlines()
write("fuzz_esri_ascii", "flat_30m_cut.asc", "\n".join([flat[0], "nrows 3"] + flat[2:9]) + "\n")

# ---- soundings -----------------------------------------------------------------------
write("fuzz_xyz_soundings", "square.xyz", "# easting northing elevation\n0 0 -30\n10 0 -31\n0 10 -29\n10 10 -30.5\n")
write("fuzz_xyz_soundings", "commas.xyz", "100.5,200.25,-12\n101,200,-12.5\n100,201,-13 # comment\n\n102,203,-11\n")
write("fuzz_xyz_soundings", "repeat.xyz", "0 0 -5\n1 0 -5\n0 1 -6\n0 0 -5\n2 2 -7\n")
write("fuzz_xyz_soundings", "grid5.xyz",
      "".join(f"{e} {n} {-20 - 0.1 * e * n:.2f}\n" for e in range(5) for n in range(5)))

# ---- object meshes -------------------------------------------------------------------
CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]

obj = "# unit cube\no cube\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_V)
obj += "vt 0 0\nvn 0 0 1\ng sides\ns off\nusemtl steel\n"
obj += "".join("f " + " ".join(f"{i + 1}/1/1" for i in q) + "\n" for q in CUBE_Q)
write("fuzz_obj", "cube.obj", obj)
write("fuzz_obj", "triangle_negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n")
write("fuzz_obj", "pentagon.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n")
write("fuzz_obj", "concave_hexagon.obj",
      "v 0 0 0\nv 3 0 0\nv 3 3 0\nv 2 3 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4 5 6\nf 1//1 3//1 5//1\n")

ply_header = ("element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 6\nproperty list uchar int vertex_indices\nend_header\n")
ply = "ply\nformat ascii 1.0\ncomment unit cube\n" + ply_header
ply += "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V) + "".join("4 " + " ".join(map(str, q)) + "\n" for q in CUBE_Q)
write("fuzz_ply", "cube_ascii.ply", ply)
for endian, mark in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
    body = b"".join(struct.pack(mark + "fff", *v) for v in CUBE_V)
    body += b"".join(struct.pack(mark + "B4i", 4, *q) for q in CUBE_Q)
    write("fuzz_ply", f"cube_{endian}.ply", f"ply\nformat {endian} 1.0\n{ply_header}".encode() + body)
write("fuzz_ply", "triangle_extra_props.ply",
      "ply\nformat ascii 1.0\nobj_info x\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nelement face 1\nproperty list uint8 uint32 vertex_index\n"
      "property float quality\nelement edge 0\nproperty int vertex1\nend_header\n"
      "0 0 0 255\n1 0 0 0\n0 1 0 7\n3 0 1 2 0.5\n")

write("fuzz_off", "box_2x2x1.off", (ROOT / "terrains" / "objects" / "box_2x2x1.off").read_bytes())
write("fuzz_off", "tetra_coff.off",
      "COFF\n4 4 6\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n0 0 1 9 9 9\n"
      "3 0 2 1 90 90 90\n3 0 1 3 0 0 0\n3 1 2 3 10 20 30\n3 2 0 3 255 255 255\n")
write("fuzz_off", "quad_noff_counts_inline.off", "NOFF 4 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n4 0 1 2 3\n")
write("fuzz_off", "pentagon.off", "OFF\n5 1 5\n0 0 0\n2 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n")


# ---- PNG heightmaps ------------------------------------------------------------------
def png(width, height, bit_depth, pixel):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    raw = b""
    for r in range(height):
        raw += b"\x00"  # filter: none
        for c in range(width):
            raw += struct.pack(">H" if bit_depth == 16 else "B", pixel(r, c))
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


write("fuzz_png_heightmap", "grey16_5x4.png", png(5, 4, 16, lambda r, c: 1000 * r + 7 * c + 1))
write("fuzz_png_heightmap", "grey8_6x3_nodata.png", png(6, 3, 8, lambda r, c: 0 if (r + c) % 4 == 0 else 10 * c + r))
write("fuzz_png_heightmap", "grey16_1x1.png", png(1, 1, 16, lambda r, c: 65535))

write("fuzz_png_sidecar", "minimal.yaml", "cell_size_m: 2\nelevation_scale_m: -0.01\n")
write("fuzz_png_sidecar", "full.yaml",
      "# bay heightmap\ncell_size_m: 0.5\nelevation_scale_m: 0.001\nelevation_offset_m: -40\n"
      "north_of_row0_m: 500\neast_of_col0_m: -20.5\nnodata_value: 7\n")
write("fuzz_png_sidecar", "flow.yaml", "{cell_size_m: 1e1, elevation_scale_m: +2.5, nodata_value: 65535}\n")

# ---- scenario files ------------------------------------------------------------------
for scenario in sorted((ROOT / "dynamics_client" / "scenarios").glob("*.yaml")):
    write("fuzz_message_file", scenario.name, scenario.read_bytes())
write("fuzz_message_file", "small.json",
      '{"name": "json run", "duration_s": 2.5, "seed": "7", "initial_pose_ned": {"position_m": {"x": 1, "y": 2, '
      '"z": 3}, "orientation": {"w": 1}}, "pacing": {"mode": "REAL_TIME", "speedup": 4}}\n')
write("fuzz_message_file", "anchors.yaml",
      "name: 'quoted: name'\nduration_s: .5\nstep_s: 1.e-2\nseed: +3\n"
      "initial_pose_ned: &pose {position_m: {x: 1, y: 2, z: 3}, orientation: {w: 1}}\n"
      "vehicles:\n  - name: a\n    initial_pose_ned: *pose\n  - {name: \"b\", vehicle_file: x.yaml}\n")


# ---- binary protobuf messages (text protos encoded with protoc) -----------------------
def encode(target, name, message_type, proto_file, text):
    protoc = shutil.which("protoc")
    encoded = subprocess.run([protoc, f"-I{ROOT / 'proto'}", f"--encode={message_type}",
                              str(ROOT / "proto" / proto_file)], input=text.encode(),
                             stdout=subprocess.PIPE, check=True).stdout
    write(target, name, encoded)


POSE = "position_m {x: 0 y: 0 z: 5} orientation {w: 1}"
CONTEXT = f"context {{ scene_id: \"0123456789abcdef\" vehicle_pose_ned {{ {POSE} }} seed: 42 t_s: 1.5 }}"
DOWN = "mount_body { position_m {z: 0.1} orientation {w: 0.70710678 y: -0.70710678} }"
SIGNAL = ("signal { frequency_hz: 300000 source_level_db: 210 noise_floor_db: 50 tvg: \"40log\" speckle: true "
          "quantisation_min_db: 80 quantisation_max_db: 200 quantisation_bits: 8 "
          "water { temperature_c: 10 salinity_psu: 35 sound_speed_profile { depth_m: 0 speed_mps: 1500 } "
          "sound_speed_profile { depth_m: 50 speed_mps: 1490 } } }")
REQUESTS = {
    "echo_sounder.bin": f"sequence: 1 echo_sounder {{ {CONTEXT} spec {{ {DOWN} cone_half_angle_rad: 0.05 "
                        "max_range_m: 100 range_resolution_m: 0.1 ray_count: 256 range_noise_stddev_m: 0.01 } }",
    "side_scan.bin": f"sequence: 2 side_scan {{ {CONTEXT} spec {{ "
                     "port { position_body_m {y: -0.2 z: 0.1} depression_angle_rad: 0.26 } "
                     "starboard { position_body_m {y: 0.2 z: 0.1} depression_angle_rad: 0.26 } "
                     "max_range_m: 50 samples_per_channel: 256 along_track { shape: gaussian beamwidth_rad: 0.02 } "
                     "across_track { shape: sinc beamwidth_rad: 0.87 side_lobes: true } rays_per_sample: 2 "
                     f"{SIGNAL} ground_truth: true }} }}",
    "multibeam.bin": f"sequence: 3 multibeam {{ {CONTEXT} spec {{ {DOWN} beam_count: 64 swath_angle_rad: 2.0 "
                     "spacing: equidistant along_track { beamwidth_rad: 0.02 } across_track { beamwidth_rad: 0.02 } "
                     f"rays_per_beam: 4 max_range_m: 80 range_resolution_m: 0.1 {SIGNAL} water_column: true }} }}",
    "camera.bin": f"sequence: 4 camera {{ {CONTEXT} spec {{ {DOWN} width_px: 64 height_px: 48 horizontal_fov_deg: 70 "
                  "near_m: 0.1 far_m: 50 water_type: \"IB\" surface_irradiance: 1 "
                  "lamps { position_body_m {y: 0.3} direction_body {z: 1} cone_half_angle_rad: 0.6 intensity: 20 } "
                  "distortion { k1: -0.1 p2: 0.001 } noise { gain: 1 gaussian_stddev_dn: 2 salt_pepper_fraction: 0.01 } "
                  "encoding: IMAGE_ENCODING_JPEG jpeg_quality: 80 want_depth: true want_mask: true "
                  "texture_contrast: 0.3 } }",
    "camera_intrinsics.bin": f"camera {{ {CONTEXT} spec {{ {DOWN} width_px: 32 height_px: 32 fx_px: 30 fy_px: 30 "
                             "cx_px: 16 cy_px: 16 near_m: 0.5 far_m: 20 water_type: \"3C\" } }",
}
for name, text in REQUESTS.items():
    encode("fuzz_render_request", name, "bathyray.v1.RenderRequest", "bathyray/v1/render_service.proto", text)


def text_bytes(data):
    return "".join(chr(b) if 32 <= b < 127 and chr(b) not in "\"\\" else f"\\{b:03o}" for b in data)


BOX = text_bytes((ROOT / "terrains" / "objects" / "box_2x2x1.off").read_bytes())
GRID = text_bytes(asc(4, 5, nodata=-9999).encode())
SCENES = {
    "grid_and_box.bin": f"name: \"grid and box\" terrain {{ file {{ name: \"bay.asc\" content: \"{GRID}\" }} "
                        "origin_northing_m: 200 origin_easting_m: 100 material: \"mud\" } "
                        f"objects {{ id: 1 name: \"box\" mesh {{ name: \"box.off\" content: \"{BOX}\" }} "
                        "pose_ned { position_m {x: 2 y: 3 z: 30} orientation {w: 0.8 z: 0.6} } scale: 0.5 "
                        "material: \"steel\" }",
    "soundings_and_obj.bin": "terrain { file { name: \"s.xyz\" content: \"0 0 -30\\n10 0 -31\\n0 10 -29\\n\" } } "
                             "objects { id: 7 mesh { name: \"t.obj\" content: \"v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n\" } "
                             "pose_ned { position_m {z: 29} orientation {w: 1} } }",
    "png.bin": "terrain { file { name: \"h.png\" content: \"" +
               text_bytes(png(3, 3, 8, lambda r, c: 3 * r + c + 1)) +
               "\" sidecar_content: \"cell_size_m: 1\\nelevation_scale_m: -1\\n\" } }",
}
for name, text in SCENES.items():
    encode("fuzz_scene_description", name, "bathyray.v1.SceneDescription", "bathyray/v1/scene.proto", text)


# ---- scene memory estimate: a format byte (0 asc, 1 png, 2 xyz, 3 obj, 4 ply, 5 off),
# then the file; the other targets' seeds of each format.
for index, target in enumerate(["fuzz_esri_ascii", "fuzz_png_heightmap", "fuzz_xyz_soundings",
                                "fuzz_obj", "fuzz_ply", "fuzz_off"]):
    for seed in sorted((CORPUS / target).iterdir())[:2]:
        write("fuzz_scene_memory_estimate", f"{index}_{seed.name}", bytes([index]) + seed.read_bytes())
