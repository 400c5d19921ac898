#!/usr/bin/env python3
"""Writes plate.gltf and plate.glb (the same, one binary file with the texture embedded): a glTF 2.0 asset of two quads under a node hierarchy — a brushed
metal plate (metallic 1, roughness 0.1, base colour a gold tint) with the normal texture
scratches.png, raised 0.1 above a diffuse floor (base colour 0.5) — geometry in an embedded
base64 buffer. scratches.png is `glint normalmap scratches --size 256 --seed 5 --png`."""
import base64
import json
import struct


def quad(half, y):
    pos = [(-half, y, -half), (half, y, -half), (half, y, half), (-half, y, half)]
    nrm = [(0, 1, 0)] * 4
    uv = [(0, 0), (1, 0), (1, 1), (0, 1)]
    idx = [0, 2, 1, 0, 3, 2]  # counter-clockwise seen from +y
    return pos, nrm, uv, idx


blob = b''
views, accessors = [], []


def add(data, fmt, count, comp, kind, target, minmax=None):
    global blob
    while len(blob) % 4:
        blob += b'\0'
    raw = struct.pack('<' + fmt * count, *data)
    views.append({'buffer': 0, 'byteOffset': len(blob), 'byteLength': len(raw), 'target': target})
    blob += raw
    a = {'bufferView': len(views) - 1, 'componentType': comp, 'count': count, 'type': kind}
    if minmax:
        a['min'], a['max'] = minmax
    accessors.append(a)
    return len(accessors) - 1


meshes = []
for half, y, material in ((1.0, 0.0, 0), (4.0, -0.1, 1)):
    pos, nrm, uv, idx = quad(half, y)
    flat = lambda rows: [x for r in rows for x in r]
    p = add(flat(pos), 'fff', 4, 5126, 'VEC3', 34962,
            ([min(v[i] for v in pos) for i in range(3)], [max(v[i] for v in pos) for i in range(3)]))
    n = add(flat(nrm), 'fff', 4, 5126, 'VEC3', 34962)
    t = add(flat(uv), 'ff', 4, 5126, 'VEC2', 34962)
    i = add(idx, 'H', 6, 5123, 'SCALAR', 34963)
    meshes.append({'primitives': [{'attributes': {'POSITION': p, 'NORMAL': n, 'TEXCOORD_0': t},
                                   'indices': i, 'material': material}]})

gltf = {
    'asset': {'version': '2.0', 'generator': 'glint tests/data/gltf/make_plate.py'},
    'scene': 0,
    'scenes': [{'nodes': [0]}],
    'nodes': [{'children': [1, 2], 'translation': [0, 0.1, 0]}, {'mesh': 0}, {'mesh': 1}],
    'meshes': meshes,
    'materials': [
        {'name': 'scratched gold', 'normalTexture': {'index': 0},
         'pbrMetallicRoughness': {'baseColorFactor': [1.0, 0.78, 0.34, 1.0], 'metallicFactor': 1.0,
                                  'roughnessFactor': 0.1}},
        {'name': 'floor', 'pbrMetallicRoughness': {'baseColorFactor': [0.5, 0.5, 0.5, 1.0],
                                                   'metallicFactor': 0.0, 'roughnessFactor': 1.0}}],
    'textures': [{'source': 0, 'sampler': 0}],
    'samplers': [{'wrapS': 10497, 'wrapT': 10497}],
    'images': [{'uri': 'scratches.png'}],
    'accessors': accessors,
    'bufferViews': views,
    'buffers': [{'byteLength': len(blob),
                 'uri': 'data:application/octet-stream;base64,' + base64.b64encode(blob).decode()}],
}
with open('plate.gltf', 'w') as f:
    json.dump(gltf, f, indent=1)
    f.write('\n')

# plate.glb: the same asset as one binary file, scratches.png embedded in its buffer.
with open('scratches.png', 'rb') as f:
    png = f.read()
while len(blob) % 4:
    blob += b'\0'
views.append({'buffer': 0, 'byteOffset': len(blob), 'byteLength': len(png)})
blob += png
while len(blob) % 4:
    blob += b'\0'
glb = dict(gltf)
glb['images'] = [{'bufferView': len(views) - 1, 'mimeType': 'image/png'}]
glb['bufferViews'] = views
glb['buffers'] = [{'byteLength': len(blob)}]
text = json.dumps(glb).encode()
text += b' ' * (-len(text) % 4)
with open('plate.glb', 'wb') as f:
    f.write(struct.pack('<III', 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(blob)))
    f.write(struct.pack('<II', len(text), 0x4E4F534A) + text)
    f.write(struct.pack('<II', len(blob), 0x004E4942) + blob)
