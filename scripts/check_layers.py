#!/usr/bin/env python3
"""Checks that the source folders depend on each other one way (README "Layout").

usage: scripts/check_layers.py [SOURCE_DIR]

Reads every #include "..." of fba/, codec/ and player/ and fails (exit 1, one
line per offence: `error: file:line: what`) when
  - a folder includes one it may not (the table LAYERS below: each folder may
    include itself and the folders listed for it, nothing else of the project),
  - the project's own headers include each other in a cycle,
  - a file of fba/ includes a file-I/O or printing header (<fstream>,
    <iostream>): fba/ never does file I/O or printing.
Exit 0 when all holds, 2 on a usage error.
"""
import os
import re
import sys

FBA = ["fba/standard", "fba/face", "fba/muscles", "fba/rig", "fba/mapping", "fba/eval"]
# folder -> the other project folders it may include.
LAYERS = {FBA[i]: FBA[:i] for i in range(len(FBA))}
LAYERS["fba/body"] = ["fba/standard", "fba/face", "fba/rig", "fba/mapping"]  # the face on the body runs build_rig
LAYERS["codec"] = ["fba/standard"]
_core = FBA + ["fba/body", "codec"]
LAYERS["player/render"] = _core
LAYERS["player/gltf"] = _core + ["player/render"]
LAYERS["player/io"] = _core + ["player/render", "player/gltf"]
LAYERS["player/playback"] = _core + ["player/render", "player/gltf", "player/io"]
LAYERS["player/live"] = _core + ["player/render", "player/gltf", "player/io", "player/playback"]
LAYERS["player/cli"] = _core + ["player/render", "player/gltf", "player/io", "player/playback", "player/live"]
BANNED_IN_FBA = ("fstream", "iostream")

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1].startswith("-")):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    root = os.path.abspath(argv[1] if len(argv) == 2 else os.path.join(os.path.dirname(__file__), ".."))
    errors = []
    graph = {}  # project header/source -> project headers it includes
    for top in ("fba", "codec", "player"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".h", ".cpp")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), root).replace(os.sep, "/")
                folder = os.path.dirname(rel)
                if folder not in LAYERS:
                    errors.append(f"error: {rel}:1: folder {folder} is not in the layer table of scripts/check_layers.py")
                    continue
                allowed = set(LAYERS[folder]) | {folder}
                graph[rel] = []
                with open(os.path.join(root, rel), encoding="utf-8") as f:
                    for lineno, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        kind, path = m.groups()
                        if kind == "<":
                            if folder.startswith("fba/") and path in BANNED_IN_FBA:
                                errors.append(f"error: {rel}:{lineno}: fba/ does no file I/O or printing, but includes <{path}>")
                            continue
                        target = os.path.dirname(path)
                        if not os.path.isfile(os.path.join(root, path)):
                            continue  # not a project file (e.g. a generated or third-party header)
                        graph[rel].append(path)
                        if target not in allowed:
                            errors.append(f"error: {rel}:{lineno}: {folder} may not include {path} ({target} is not below it)")
    # Include cycles among project files (iterative DFS, colours: 1 on the stack, 2 done).
    colour = {}
    for start in sorted(graph):
        if colour.get(start):
            continue
        stack = [(start, iter(graph.get(start, [])))]
        path = [start]
        colour[start] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                colour[node] = 2
                stack.pop()
                path.pop()
            elif colour.get(nxt) == 1:
                cycle = path[path.index(nxt):] + [nxt]
                errors.append(f"error: {nxt}:1: include cycle: {' -> '.join(cycle)}")
            elif not colour.get(nxt):
                colour[nxt] = 1
                stack.append((nxt, iter(graph.get(nxt, []))))
                path.append(nxt)
    for e in errors:
        print(e)
    if errors:
        return 1
    print(f"layers: {len(graph)} files of fba/, codec/, player/ include only the folders below them; no include cycles")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
