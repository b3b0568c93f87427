#!/usr/bin/env python3
"""Writes the fuzzers' seed corpus (tests/fuzz/corpus/<target>/): small valid files of every
format each decoder reads, and every example request of proto/README.md. Re-run after a format
gains a feature; the output is deterministic. Inputs the fuzzers found crashing live apart, in
tests/fuzz/regressions/<target>/, and are replayed by every CI run."""
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

POINTS = [(0.0, 0.0, 0.0), (0.01, 0.0, 0.002), (0.0, 0.01, 0.004), (float("nan"), 0.0, 0.0)]
NORMALS = [(0.0, 0.0, 1.0), (0.0, 0.6, 0.8), (0.6, 0.0, 0.8), (0.0, 0.0, 1.0)]


def write(target, name, data):
    folder = os.path.join(HERE, "corpus", target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def pcd_header(data, fields=("x", "y", "z", "normal_x", "normal_y", "normal_z"), width=4,
               height=1):
    n = len(fields)
    return ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
            f"FIELDS {' '.join(fields)}\nSIZE {' '.join(['4'] * n)}\nTYPE {' '.join(['F'] * n)}\n"
            f"COUNT {' '.join(['1'] * n)}\nWIDTH {width}\nHEIGHT {height}\n"
            "VIEWPOINT 0 0 0.5 1 0 0 0\n"
            f"POINTS {width * height}\nDATA {data}\n")


def lzf_literals(raw):
    """LZF with literal runs only (control byte < 32: copy the next control+1 bytes)."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def clouds():
    rows = [p + n for p, n in zip(POINTS, NORMALS)]
    write("fuzz_cloud_readers", "ascii.pcd",
          pcd_header("ascii") + "".join(" ".join(repr(v) for v in r) + "\n" for r in rows))
    write("fuzz_cloud_readers", "xyz_ascii.pcd",
          pcd_header("ascii", ("x", "y", "z"), 2, 2) +
          "".join(" ".join(repr(v) for v in p) + "\n" for p in POINTS))
    binary = b"".join(struct.pack("<6f", *r) for r in rows)
    write("fuzz_cloud_readers", "binary.pcd", pcd_header("binary").encode() + binary)
    columns = b"".join(struct.pack(f"<{len(rows)}f", *[r[k] for r in rows]) for k in range(6))
    packed = lzf_literals(columns)
    write("fuzz_cloud_readers", "compressed.pcd",
          pcd_header("binary_compressed").encode() + struct.pack("<II", len(packed), len(columns)) +
          packed)
    ply = ("ply\nformat {fmt} 1.0\ncomment graspd fuzz seed\nelement vertex 4\n"
           "property float x\nproperty float y\nproperty float z\nproperty float nx\n"
           "property float ny\nproperty float nz\nelement face 1\n"
           "property list uchar int vertex_indices\nend_header\n")
    write("fuzz_cloud_readers", "ascii.ply", ply.format(fmt="ascii") +
          "".join(" ".join(repr(v) for v in r) + "\n" for r in rows) + "3 0 1 2\n")
    for name, order in (("binary_le.ply", "<"), ("binary_be.ply", ">")):
        fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
        body = b"".join(struct.pack(order + "6f", *r) for r in rows)
        body += struct.pack(order + "B3i", 3, 0, 1, 2)
        write("fuzz_cloud_readers", name, ply.format(fmt=fmt).encode() + body)


TETRAHEDRON = [(0, 0, 0), (0.05, 0, 0), (0, 0.05, 0), (0, 0, 0.05)]
FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def meshes():
    stl = "solid seed\n"
    for f in FACES:
        stl += " facet normal 0 0 0\n  outer loop\n"
        stl += "".join("   vertex %g %g %g\n" % TETRAHEDRON[i] for i in f)
        stl += "  endloop\n endfacet\n"
    write("fuzz_mesh_reader", "tetrahedron.stl", b"\x00" + (stl + "endsolid seed\n").encode())
    obj = "".join("v %g %g %g\n" % v for v in TETRAHEDRON)
    obj += "".join("f %d %d %d\n" % tuple(i + 1 for i in f) for f in FACES)
    write("fuzz_mesh_reader", "tetrahedron.obj", b"\x01" + obj.encode())
    ply = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
           "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
           "end_header\n")
    ply += "".join("%g %g %g\n" % v for v in TETRAHEDRON)
    ply += "".join("3 %d %d %d\n" % f for f in FACES)
    write("fuzz_mesh_reader", "tetrahedron.ply", b"\x02" + ply.encode())
    positions = " ".join("%g %g %g" % v for v in TETRAHEDRON)
    indices = " ".join("%d %d %d" % f for f in FACES)
    dae = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit meter="0.01" name="centimeter"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="g"><mesh>
  <source id="p"><float_array id="pa" count="12">{positions}</float_array>
   <technique_common><accessor source="#pa" count="4" stride="3">
    <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
   </accessor></technique_common></source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>{indices}</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="s"><node id="n">
  <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"""
    write("fuzz_mesh_reader", "tetrahedron.dae", b"\x03" + dae.encode())


def model_files():
    """The repository's own URDF and SDF files (first byte 0: URDF, 1: SDF)."""
    for name, prefix, path in (("tee.urdf", b"\x00", "data/objects/urdf_tee/tee.urdf"),
                               ("can.sdf", b"\x01", "data/objects/coke_can/model.sdf"),
                               ("drill.sdf", b"\x01", "data/objects/cordless_drill/model.sdf")):
        with open(os.path.join(ROOT, path), "rb") as f:
            write("fuzz_model_files", name, prefix + f.read())


def shard_manifests():
    """A manifest as `graspd sweep --shard` writes one, and one of a single shard."""
    manifest = ('{"attempts": 6, "attempts_total": 24, "command": "sweep", "configuration": '
                '{"objects": ["can", "hammer"], "seed": 1}, "graspd_shard_manifest": 1, '
                '"graspd_version": "0.1.0", "plan_digest": "0123456789abcdef", '
                '"records_digest": "fedcba9876543210", "records_file": "shard-0.jsonl", '
                '"shard": 0, "shards": 4}\n')
    write("fuzz_shard_manifest", "shard-0-of-4.shard.json", manifest)
    write("fuzz_shard_manifest", "whole.shard.json",
          manifest.replace('"attempts": 6', '"attempts": 24').replace('"shards": 4', '"shards": 1'))


def requests():
    with open(os.path.join(ROOT, "proto", "README.md"), encoding="utf-8") as f:
        lines = [l[2:].strip() for l in f if l.startswith("→ ")]
    for i, line in enumerate(lines):
        write("fuzz_request_line", "example_%02d.json" % i, line)


if __name__ == "__main__":
    clouds()
    meshes()
    model_files()
    shard_manifests()
    requests()
    sys.exit(0)
