#!/usr/bin/env python3
"""Writes a GLB of about SIZE MB (default 100): an N×N grid of vertices
with positions, normals and texture coordinates (f32) and u32 indices, for
timing lumina's glTF loading (docs/PERFORMANCE.md).

    python3 bench/big_glb.py /tmp/big.glb [SIZE_MB]
"""
import json
import struct
import sys

import numpy as np

out = sys.argv[1]
size = float(sys.argv[2]) if len(sys.argv) > 2 else 100.0
# Per vertex 32 bytes of attributes and about 24 of indices (two triangles).
n = int((size * 1e6 / 56) ** 0.5)
u, v = np.meshgrid(np.linspace(0, 1, n, dtype=np.float32), np.linspace(0, 1, n, dtype=np.float32))
height = (0.1 * np.sin(8 * u) * np.cos(6 * v)).astype(np.float32)
positions = np.stack([u, height, v], axis=-1).reshape(-1, 3)
normals = np.tile(np.array([0, 1, 0], dtype=np.float32), (n * n, 1))
uvs = np.stack([u, v], axis=-1).reshape(-1, 2)
i = np.arange(n * n, dtype=np.uint32).reshape(n, n)[:-1, :-1].ravel()
indices = np.stack([i, i + n, i + 1, i + 1, i + n, i + n + 1], axis=-1).astype(np.uint32).ravel()
parts = [positions.tobytes(), normals.tobytes(), uvs.tobytes(), indices.tobytes()]
views, offset = [], 0
for p in parts:
    views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(p)})
    offset += len(p)
doc = {
    "asset": {"version": "2.0", "generator": "lumina bench/big_glb.py"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
    "buffers": [{"byteLength": offset}],
    "bufferViews": views,
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": n * n, "type": "VEC3",
         "min": positions.min(axis=0).tolist(), "max": positions.max(axis=0).tolist()},
        {"bufferView": 1, "componentType": 5126, "count": n * n, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": n * n, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5125, "count": len(indices), "type": "SCALAR"},
    ],
}
j = json.dumps(doc).encode()
j += b" " * (-len(j) % 4)
binary = b"".join(parts)
with open(out, "wb") as f:
    f.write(b"glTF" + struct.pack("<II", 2, 12 + 8 + len(j) + 8 + len(binary)))
    f.write(struct.pack("<I", len(j)) + b"JSON" + j)
    f.write(struct.pack("<I", len(binary)) + b"BIN\0" + binary)
print(f"{out}: {n}×{n} vertices, {len(indices) // 3} triangles, {12 + 8 + len(j) + 8 + len(binary)} bytes")
