#!/usr/bin/env python3
"""Compares the decoded pixels of the PNG figures of two report folders.

    python3 benches/wide/same_pixels.py BEFORE_DIR AFTER_DIR

Every `*.png` under BEFORE_DIR is decoded (Pillow) with its namesake under
AFTER_DIR; the script prints each file whose size, mode or pixels differ
(with the number of differing pixels and their bounding box) and exits
non-zero if any differ or either folder lacks a file of the other. File
bytes may differ (another PNG filter or compression level) while the
pixels are the same.
"""
import sys
from pathlib import Path

from PIL import Image, ImageChops


def pngs(root):
    return {p.relative_to(root).as_posix() for p in Path(root).rglob("*.png")}


def main(before, after):
    a, b = pngs(before), pngs(after)
    bad = 0
    for name in sorted(a ^ b):
        print(f"only in {'before' if name in a else 'after'}: {name}")
        bad += 1
    same = 0
    for name in sorted(a & b):
        x = Image.open(Path(before) / name)
        y = Image.open(Path(after) / name)
        if x.size != y.size or x.mode != y.mode:
            print(f"{name}: {x.size} {x.mode} against {y.size} {y.mode}")
            bad += 1
            continue
        diff = ImageChops.difference(x.convert("RGB"), y.convert("RGB"))
        box = diff.getbbox()
        if box is None:
            same += 1
            continue
        changed = sum(1 for px in diff.crop(box).getdata() if px != (0, 0, 0))
        print(f"{name}: {changed} pixels differ inside {box}")
        bad += 1
    print(f"{same} of {len(a | b)} figures have the same pixels")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
