#!/usr/bin/env python3
"""Writes two_shapes_v3.serialized and two_shapes_v4.serialized: Mitsuba's serialized
mesh format as its documentation describes it (little endian; per shape uint16 0x041C,
uint16 version, then a zlib stream of flags, the name (version 4), vertex and triangle
counts, positions, normals, uvs, uint32 indices; at the end the shapes' offsets and their
count). Shape 0: a quad (2 triangles, normals, uvs, single precision); shape 1: a
tetrahedron (4 triangles, double precision, no normals). Mitsuba 0.6.0 renders both files
(tests/data/scenes/mitsuba06/serialized.xml)."""
import struct
import zlib


def shape(version, name, positions, normals, uvs, faces, double):
    flags = (0x2000 if double else 0x1000) | (0x1 if normals else 0) | (0x2 if uvs else 0)
    body = struct.pack('<I', flags)
    if version == 4:
        body += name.encode() + b'\0'
    body += struct.pack('<QQ', len(positions), len(faces))
    real = 'd' if double else 'f'

    def reals(rows):
        flat = [x for row in rows for x in row]
        return struct.pack('<%d%s' % (len(flat), real), *flat)

    body += reals(positions)
    if normals:
        body += reals(normals)
    if uvs:
        body += reals(uvs)
    flat = [i for f in faces for i in f]
    body += struct.pack('<%dI' % len(flat), *flat)
    return struct.pack('<HH', 0x041C, version) + zlib.compress(body)


quad = ([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], [(0, 0, 1)] * 4,
        [(0, 0), (1, 0), (1, 1), (0, 1)], [(0, 1, 2), (0, 2, 3)])
tetra = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], None, None,
         [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])
for version in (3, 4):
    s0 = shape(version, 'quad', *quad, double=False)
    s1 = shape(version, 'tetra', *tetra, double=True)
    table = struct.pack('<2' + ('Q' if version == 4 else 'I'), 0, len(s0)) + struct.pack('<I', 2)
    with open('two_shapes_v%d.serialized' % version, 'wb') as f:
        f.write(s0 + s1 + table)
