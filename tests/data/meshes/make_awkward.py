#!/usr/bin/env python3
"""Writes the awkward mesh files of this folder (run from anywhere).

One file per case; the mesh tests assert the report or the exact error for
each. Text files are spelled out here so that their quirks (CRLF, tabs,
comments) are visible in one place; binary ones are packed with struct.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# A unit cube, outward counter-clockwise quads (1-based for OBJ below).
V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
T = [t for q in Q for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def put(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    kw = {} if mode == "wb" else {"newline": ""}
    with open(os.path.join(HERE, name), mode, **kw) as f:
        f.write(data)


def stl_binary(tris, header=b"solid cube (a binary STL whose header says solid)", count=None,
               scale=1.0, poison=None):
    out = header.ljust(80, b" ")[:80]
    out += struct.pack("<I", len(tris) if count is None else count)
    for i, t in enumerate(tris):
        out += struct.pack("<3f", 0, 0, 0)
        for j, v in enumerate(t):
            p = [c * scale for c in V[v]]
            if poison == (i, j):
                p[1] = math.nan
            out += struct.pack("<3f", *p)
        out += struct.pack("<H", 0)
    return out


def stl_ascii(name="cube", sep="\r\n"):
    lines = [f"solid {name}"]
    for t in T:
        lines.append("\tfacet normal 0.000000e+00 0.000000e+00 0.000000e+00")
        lines.append("\t\touter loop")
        for v in t:
            x, y, z = (float(c) for c in V[v])
            lines.append(f"\t\t\tvertex\t{x:e} {y:.6E}  {z:g}")
        lines.append("\t\tendloop")
        lines.append("\tendfacet")
    lines.append(f"endsolid {name}")
    return sep.join(lines) + sep


# --- STL ---
put("cube_ascii_crlf.stl", stl_ascii())
put("cube_binary_solid_header.STL", stl_binary(T))
put("cube_30mm_binary.stl", stl_binary(T, header=b"30 mm cube", scale=30.0))
put("stl_binary_truncated.stl", stl_binary(T)[: 84 + 50 * 5 + 20])
put("stl_binary_nan.stl", stl_binary(T, poison=(3, 1)))
put("stl_binary_zero_count.stl", stl_binary([], header=b"empty"))
put("stl_binary_trailing_bytes.stl", stl_binary(T, header=b"trailing") + b"\0" * 7)
put("stl_huge_count.stl", stl_binary(T[:2], header=b"huge", count=0xFFFFFFFF))
put("stl_ascii_nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
    "vertex 1 0 0\nvertex nan 1 0\nendloop\nendfacet\nendsolid x\n")
put("stl_ascii_typo.stl", "solid x\n  facet normal 0 0 1\n    outer lop\n")
put("stl_ascii_truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0")
put("stl_garbage.stl", "hello\n")
put("empty.stl", "")

# --- OBJ ---
obj = ["# a cube in quads with texture and normal references", "mtllib missing.mtl",
       "o cube", "g side", "s 1"]
obj += [f"v {x} {y} {z}" for x, y, z in V]
obj += ["vt 0 0", "vt 1 0", "vt 1 1", "vn 0 0 1", "usemtl red"]
faces = [" ".join(f"{i + 1}/1/1" for i in Q[0]), " ".join(f"{i + 1}//1" for i in Q[1]),
         " ".join(f"{i + 1}/2" for i in Q[2]), " ".join(str(i + 1) for i in Q[3]),
         " ".join(str(i - 8) for i in Q[4]),  # relative: -8 is the first vertex
         " ".join(f"{i - 8}/{-1}/{-1}" for i in Q[5])]
obj += ["f " + f for f in faces]
put("cube_quads_refs.obj", "\n".join(obj) + "\n")
put("obj_index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")
put("obj_relative_before_first.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n")
put("obj_point_cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")
put("obj_bad_number.obj", "v 0 0 0\nv 1 abc 0\n")
put("obj_inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n")
put("obj_two_corners.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")
put("obj_binary_garbage.obj", b"v 0 0 0\n\x00\x01\x02\xff garbage\n")
put("CUBE_UPPER.OBJ", "\n".join(f"v {x} {y} {z}" for x, y, z in V) + "\n" +
    "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in T))

# --- PLY ---
def ply_header(fmt, vprops, fprops, nv, nf, extra=""):
    h = ["ply", f"format {fmt} 1.0", "comment awkward", f"element vertex {nv}"]
    h += [f"property {p}" for p in vprops]
    h += [f"element face {nf}"] + [f"property {p}" for p in fprops]
    return "\n".join(h) + "\n" + extra + "end_header\n"

asc = ply_header("ascii", ["float nx", "float ny", "float nz", "uchar red", "double z", "float x",
                           "float y", "uchar green"],
                 ["uchar flags", "list uchar int vertex_indices", "float quality"], 8, 6,
                 "element edge 1\nproperty int vertex1\nproperty int vertex2\n")
asc += "".join(f"0 0 1 255 {z} {x} {y} 7\n" for x, y, z in V)
asc += "".join(f"0 4 {' '.join(map(str, q))} 0.5\n" for q in Q)
asc += "0 1\n"
put("cube_ascii_extra_props.ply", asc)

def ply_binary(be, vtype="float", ctype="uchar", itype="int", nv=None, cut=None):
    e = ">" if be else "<"
    vt = {"float": "f", "double": "d"}[vtype]
    ct = {"uchar": "B", "int": "i"}[ctype]
    it = {"int": "i", "uint": "I"}[itype]
    h = ply_header("binary_big_endian" if be else "binary_little_endian",
                   [f"{vtype} x", f"{vtype} y", f"{vtype} z", "uchar red", "uchar green",
                    "uchar blue"],
                   [f"list {ctype} {itype} vertex_indices", "list uchar float texcoord"],
                   len(V) if nv is None else nv, len(Q),
                   "element material 2\nproperty list uchar uchar name\n").encode()
    body = b"".join(struct.pack(e + "3" + vt + "3B", *v, 200, 100, 50) for v in V)
    for q in Q:
        body += struct.pack(e + ct + "4" + it, 4, *q) + struct.pack(e + "B2f", 2, 0.5, 0.5)
    body += struct.pack(e + "B3B", 3, 65, 66, 67) + struct.pack(e + "B", 0)
    data = h + body
    return data if cut is None else data[:cut]

put("cube_binary_le.ply", ply_binary(False))
put("cube_binary_be.ply", ply_binary(True, vtype="double", ctype="int", itype="uint"))
put("ply_body_short.ply", ply_binary(False)[:-60])
put("ply_huge_count.ply", ply_binary(False, nv=4000000000))
put("ply_bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\n"
    "end_header\n")
put("ply_no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n")
put("ply_index_out_of_range.ply",
    ply_header("ascii", ["float x", "float y", "float z"], ["list uchar int vertex_indices"], 3, 1)
    + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")
put("ply_not_ply.ply", "plx\nformat ascii 1.0\n")

# --- OFF ---
off = ["# a cube with comments, blank lines and face colours", "OFF", "", "# counts:",
       "8 6", ""]
off += [f"{x} {y} {z}  # vertex {i}" for i, (x, y, z) in enumerate(V)]
off += [f"4 {' '.join(map(str, q))} 1.0 0.0 0.0" for q in Q]
put("cube_comments.off", "\n".join(off) + "\n")
tet_v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
tet_f = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
tet = "".join(f"{x} {y} {z}\n" for x, y, z in tet_v) + "".join(
    f"3 {a} {b} {c}\n" for a, b, c in tet_f)
put("tetra_counts_on_header.off", "OFF 4 4 6\n" + tet)
put("tetra_no_header.off", "4 4 6\n" + tet)
put("cube_open.off", "OFF\n8 5 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in V) +
    "".join(f"4 {' '.join(map(str, q))}\n" for q in Q[:5]))
put("off_short.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n")
put("off_bad_index.off", "OFF\n4 1 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in tet_v) +
    "3 0 1 4\n")
put("off_huge_count.off", "OFF\n4000000000 1 0\n0 0 0\n")
put("off_4d.off", "4OFF\n1 1 0\n0 0 0 0\n")
