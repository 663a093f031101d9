"""Checks of batch outputs that do not use fbaplayer's code: a PNG and a GLB
reader of their own (from the PNG 1.2 and glTF 2.0 specifications), and the
manifest against the files on disk. Also the set-up both front-end tests share
(arguments, ../shared, the corpus, the work folder, the job listing).

Based on: PNG (ISO/IEC 15948) chunk layout, CRC-32, zlib stream, scanline
filters 0-4; glTF 2.0 GLB container (12-byte header, JSON and BIN chunks),
bufferViews/accessors byte ranges.
"""
import json
import os
import shutil
import struct
import sys
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def check_png(path, decode=True):
    """Returns (width, height, distinct_colours) of a valid 8-bit RGB/RGBA PNG; raises ValueError.
    decode=False checks the chunks, their CRCs and the zlib stream's size only (colours = -1)."""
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
    if not decode:
        return width, height, -1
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


# ------------------------------------------------------------ the batch under test

# The per-clip commands of both batch tests: a 64x64 contact sheet and a glTF export.
# Each with the suffixes of its outputs, in argument order.
COMMANDS = [
    ("render {in} --size 64x64 -o {out}.frames --sheet {out}.sheet.png --threads 1 --quiet --skip-existing",
     [".frames", ".sheet.png"]),
    ("export {in} -o {out}.glb --skip-existing", [".glb"]),
]

# Frames of the real .fba streams, as ../shared/conformance/fba/README.md states them (no skipped frames).
FBA_FRAMES = {"audio_en.lproj_enter-location.FBA": 98, "audio_es.lproj_vote-unlock.FBA": 45, "angry_0.fba": 102,
              "partial_0.fba": 123, "thinking_0.fba": 116, "yes_0.fba": 58, "headmotion_long.fba": 2253,
              "perfumist_basicMotion.FBA": 321}


def output_frames(path):
    """Output frames of a stream: last frame number + 1 (a .fap read here: header, then mask and value lines)."""
    name = os.path.basename(path)
    if name in FBA_FRAMES:
        return FBA_FRAMES[name]
    lines = []
    with open(path, encoding="latin-1") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                lines.append(line)
    numbers = [int(float(lines[k].split()[0])) for k in range(2, len(lines), 2)]
    return max(numbers) + 1


def corpus(shared):
    """Every real stream and .fap file of ../shared, sorted (as the front ends sort them)."""
    found = []
    for folder, pick in ((os.path.join(shared, "conformance/fba/streams"), lambda n: True),
                         (os.path.join(shared, "data/fap"), lambda n: n.lower().endswith(".fap"))):
        for d, _, names in os.walk(folder):
            found += [os.path.join(d, n) for n in names if pick(n) and not n.startswith(".")]
    return sorted(found)


def test_arguments(doc):
    """FBAPLAYER SHARED_DIR WORK_DIR of a front-end test, as absolute paths (FBA_SHARED overrides SHARED_DIR, as
    tests/support/shared_data.h). Wrong arguments: prints the usage `doc`, exit 2; no shared data: SKIP, exit 77."""
    if len(sys.argv) != 4:
        print(doc)
        sys.exit(2)
    fbaplayer, shared, work = (os.path.abspath(a) for a in sys.argv[1:])
    shared = os.environ.get("FBA_SHARED", shared)
    if not os.path.isdir(os.path.join(shared, "conformance/fba/streams")):
        print("SKIP: no shared data at %s" % shared)
        sys.exit(77)
    return fbaplayer, shared, work


def fresh_work(work, shared):
    """Empties the work folder `work` and returns corpus(shared)."""
    inputs = corpus(shared)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    return inputs


def write_listing(path, inputs, comment=None):
    """The front ends' input listing: one path a line, after an optional `# comment` line."""
    with open(path, "w") as f:
        f.write(("# %s\n" % comment if comment else "") + "".join(p + "\n" for p in inputs))


def command_arguments():
    """`-c CMD` for each of COMMANDS, as both front ends take them."""
    return [a for cmd, _ in COMMANDS for a in ("-c", cmd)]


def body_only(path):
    """The one stream ../shared/conformance/fba/README.md lists as body only (no FAPs)."""
    return os.path.basename(path) == "perfumist_basicMotion.FBA"


def leftovers(root):
    """Temporaries (AtomicFile's .tmp-*, a frame folder's .tmp-/.old-) under an output root."""
    out = []
    for d, dirs, names in os.walk(root):
        if os.path.basename(d) == ".batch" or "/.batch/" in d + "/":
            continue
        out += [os.path.join(d, n) for n in names + dirs if ".tmp-" in n or ".old-" in n]
    return out


def check_frames(path, count):
    """Raises ValueError unless folder `path` holds exactly frame_00000.png .. frame_<count-1>.png, all whole."""
    names = sorted(os.listdir(path))
    want = ["frame_%05d.png" % i for i in range(count)]
    if names != want:
        extra, missing = sorted(set(names) - set(want)), sorted(set(want) - set(names))
        raise ValueError("%s: %d entries, expected %d frames (missing %s, extra %s)" % (
            path, len(names), count, missing[:3], extra[:3]))
    for i, n in enumerate(names):
        w, h, colours = check_png(os.path.join(path, n), decode=i in (0, count - 1))
        if (w, h) != (64, 64) or 0 <= colours < 8:
            raise ValueError("%s: %dx%d with %d colours" % (os.path.join(path, n), w, h, colours))


def check_output(path):
    """Raises ValueError unless `path` is a whole, plausible sheet or GLB."""
    if path.endswith(".png"):
        w, h, colours = check_png(path)
        if w < 64 or h < 64 or colours < 8:
            raise ValueError("%s: %dx%d with %d colours: not a rendered sheet" % (path, w, h, colours))
    else:
        gltf = check_glb(path)
        if not gltf.get("animations"):
            raise ValueError("%s: no animation" % path)


def check_manifest(manifest_path, inputs, shared, out_root, problems):
    """Appends to `problems` every way the manifest and the outputs differ from a complete batch.
    Returns the rows."""
    rows = read_manifest(manifest_path)
    expected = [(i, c, exts) for i in inputs for c, exts in COMMANDS]
    if len(rows) != len(expected):
        problems.append("manifest has %d rows, expected %d (inputs x commands)" % (len(rows), len(expected)))
    for k, (row, (inp, cmd, exts)) in enumerate(zip(rows, expected)):
        what = "row %d (%s, %s)" % (k, os.path.basename(inp), cmd.split()[0])
        rels = [os.path.splitext(os.path.relpath(inp, shared))[0] + ext for ext in exts]
        outs = [os.path.join(out_root, rel) for rel in rels]
        if row.get("index") != k or row.get("input") != inp:
            problems.append("%s: index/input %s/%s" % (what, row.get("index"), row.get("input")))
            continue
        if inp not in row.get("command", "") or cmd.split()[0] not in row.get("command", ""):
            problems.append("%s: command %r" % (what, row.get("command")))
        rejected_ok = body_only(inp) and cmd.startswith("render")
        if row.get("status") in ("done", "skipped") and row.get("exit") == 0:
            listed = row.get("outputs", [])
            if [o.get("path") for o in listed] != rels:
                problems.append("%s: outputs %r, expected %r" % (what, listed, rels))
            else:
                for o, out in zip(listed, outs):
                    size = output_size(out) if os.path.exists(out) else None
                    if o.get("bytes") != size:
                        problems.append("%s: %s: %s bytes in the manifest, %s on disk" % (what, o["path"], o.get("bytes"), size))
                    if os.path.isdir(out) and o.get("files") != len(os.listdir(out)):
                        problems.append("%s: %s: %s files in the manifest, %d on disk" % (
                            what, o["path"], o.get("files"), len(os.listdir(out))))
            if not isinstance(row.get("seconds"), (int, float)) or row["seconds"] <= 0:
                problems.append("%s: seconds %r" % (what, row.get("seconds")))
            if row.get("error") is not None:
                problems.append("%s: done with an error %r" % (what, row.get("error")))
            try:
                for out in outs:
                    if out.endswith(".frames"):
                        check_frames(out, output_frames(inp))
                    else:
                        check_output(out)
            except (ValueError, OSError, KeyError, IndexError, zlib.error) as e:
                problems.append("%s: %s" % (what, e))
        elif rejected_ok and row.get("status") == "rejected" and row.get("exit") == 1:
            err = row.get("error") or ""
            if not err.startswith("error: ") or inp not in err:
                problems.append("%s: first error line %r should name the input" % (what, err))
            if any(os.path.exists(out) for out in outs) or row.get("outputs"):
                problems.append("%s: rejected, yet an output exists" % what)
        else:
            problems.append("%s: status %s exit %s error %r" % (what, row.get("status"), row.get("exit"), row.get("error")))
    for p in leftovers(out_root):
        problems.append("temporary left behind: %s" % p)
    return rows
