"""Checks of batch outputs that do not use fbaplayer's code: a PNG and a GLB
reader of their own (from the PNG 1.2 and glTF 2.0 specifications), and the
manifest against the files on disk.

Based on: PNG (ISO/IEC 15948) chunk layout, CRC-32, zlib stream, scanline
filters 0-4; glTF 2.0 GLB container (12-byte header, JSON and BIN chunks),
bufferViews/accessors byte ranges.
"""
import json
import os
import struct
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def check_png(path):
    """Returns (width, height, distinct_colours) of a valid 8-bit RGB/RGBA PNG; raises ValueError."""
    data = open(path, "rb").read()
    if data[:8] != PNG_SIGNATURE:
        raise ValueError("%s: no PNG signature" % path)
    pos, idat, ihdr, ended = 8, b"", None, False
    while pos < len(data):
        if pos + 8 > len(data):
            raise ValueError("%s: truncated chunk header at byte %d" % (path, pos))
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or pos + 12 + length > len(data):
            raise ValueError("%s: truncated %r chunk" % (path, kind))
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise ValueError("%s: bad CRC in %r chunk" % (path, kind))
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            ended = True
            break
        pos += 12 + length
    if not ihdr or not ended:
        raise ValueError("%s: no IHDR or no IEND" % path)
    width, height, depth, colour, _, _, interlace = ihdr
    channels = {2: 3, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace != 0:
        raise ValueError("%s: not 8-bit RGB/RGBA non-interlaced (depth %d, colour %d)" % (path, depth, colour))
    raw = zlib.decompress(idat)
    stride = width * channels
    if len(raw) != height * (stride + 1):
        raise ValueError("%s: %d bytes of image data, expected %d" % (path, len(raw), height * (stride + 1)))
    prev = bytearray(stride)
    colours = set()
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            elif f != 0:
                raise ValueError("%s: row %d has filter type %d" % (path, y, f))
        if len(colours) < 64:
            for x in range(0, stride, channels * 7):
                colours.add(bytes(line[x:x + 3]))
        prev = line
    return width, height, len(colours)


COMPONENT_BYTES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
TYPE_COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


def check_glb(path):
    """Returns the parsed glTF JSON of a valid GLB (every accessor inside its buffer); raises ValueError."""
    data = open(path, "rb").read()
    if len(data) < 20:
        raise ValueError("%s: %d bytes, too short for a GLB" % (path, len(data)))
    magic, version, length = struct.unpack("<4sII", data[:12])
    if magic != b"glTF" or version != 2:
        raise ValueError("%s: not a glTF 2.0 GLB" % path)
    if length != len(data):
        raise ValueError("%s: header says %d bytes, file has %d" % (path, length, len(data)))
    chunks, pos = [], 12
    while pos < len(data):
        clen, ctype = struct.unpack("<I4s", data[pos:pos + 8])
        if pos + 8 + clen > len(data) or clen % 4:
            raise ValueError("%s: chunk %r overruns the file or is not 4-byte aligned" % (path, ctype))
        chunks.append((ctype, data[pos + 8:pos + 8 + clen]))
        pos += 8 + clen
    if not chunks or chunks[0][0] != b"JSON":
        raise ValueError("%s: the first chunk is not JSON" % path)
    gltf = json.loads(chunks[0][1].decode("utf-8").rstrip(" \0"))
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == b"BIN\0" else b""
    buffers = gltf.get("buffers", [])
    if buffers and buffers[0].get("byteLength", 0) > len(binary):
        raise ValueError("%s: buffer 0 declares %d bytes, BIN has %d" % (path, buffers[0]["byteLength"], len(binary)))
    views = gltf.get("bufferViews", [])
    for i, v in enumerate(views):
        if v.get("buffer", 0) != 0 or v.get("byteOffset", 0) + v["byteLength"] > len(binary):
            raise ValueError("%s: bufferView %d lies outside the BIN chunk" % (path, i))
    for i, a in enumerate(gltf.get("accessors", [])):
        if "bufferView" not in a:
            continue
        v = views[a["bufferView"]]
        elem = COMPONENT_BYTES[a["componentType"]] * TYPE_COUNT[a["type"]]
        stride = v.get("byteStride", elem)
        end = a.get("byteOffset", 0) + stride * (a["count"] - 1) + elem
        if a["count"] < 1 or end > v["byteLength"]:
            raise ValueError("%s: accessor %d (%d x %d bytes) overruns bufferView %d" % (path, i, a["count"], elem, a["bufferView"]))
    if not gltf.get("meshes"):
        raise ValueError("%s: no mesh" % path)
    return gltf


def read_manifest(path):
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def output_size(path):
    if os.path.isdir(path):
        return sum(os.path.getsize(os.path.join(d, n)) for d, _, ns in os.walk(path) for n in ns)
    return os.path.getsize(path)
