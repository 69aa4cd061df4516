#!/usr/bin/env python3
"""Fails (exit 1) when a source file includes a header of a layer that its own layer does not
link: an include that goes up the layers, or across to a sibling. The layers and their links
come from src/CMakeLists.txt (`stirdem_layers`, `stirdem_layer_links`), so the build's targets
and this check are one list. Files in src/cli/ (the top) may include any layer.

  python3 scripts/check_layers.py --src src --layers "core:core|model:particles,..." \
      --links "model:core|..."
"""
import argparse
import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s+"stirdem/([a-z_]+)/', re.M)


def parse(spec):
    out = {}
    for item in filter(None, spec.replace("|", ";").split(";")):
        name, _, values = item.partition(":")
        out[name] = [v for v in values.split(",") if v]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--src", required=True)
    ap.add_argument("--layers", required=True)
    ap.add_argument("--links", required=True)
    args = ap.parse_args()
    layers = parse(args.layers)
    links = parse(args.links)
    layer_of = {folder: layer for layer, folders in layers.items() for folder in folders}
    src = Path(args.src)
    problems = []
    for path in sorted((src / "stirdem").rglob("*.[ch]pp")):
        folder = path.relative_to(src / "stirdem").parts[0]
        own = layer_of.get(folder)
        if own is None:
            problems.append(f"{path}: folder stirdem/{folder} is in no layer of src/CMakeLists.txt")
            continue
        allowed = {own, *links.get(own, [])}
        text = path.read_text()
        for m in INCLUDE.finditer(text):
            target = layer_of.get(m.group(1))
            if target is None:
                problems.append(f"{path}: includes stirdem/{m.group(1)}/, which is in no layer")
            elif target not in allowed:
                line = text.count("\n", 0, m.start()) + 1
                problems.append(f"{path}:{line}: layer '{own}' includes stirdem/{m.group(1)}/ "
                                f"of layer '{target}' (it may include: {', '.join(sorted(allowed))})")
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
