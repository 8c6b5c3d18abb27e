#!/usr/bin/env python3
"""Tiles slice images of a `hard_clusters` run 2 × 2 into one smaller figure for the docs.

    python3 examples/hard/slab_montage.py OUT.png RUN/slab_10.png RUN/slab_30.png \
        RUN/slab_60.png RUN/slab_90.png

Each image is scaled to PANEL pixels wide and the result reduced to a 64-colour palette
(the viridis depth colours survive; the file stays small). Needs Pillow.
"""
import sys

from PIL import Image

PANEL = 760


def main(out, panels):
    images = [Image.open(p).convert("RGB") for p in panels]
    scaled = [im.resize((PANEL, round(PANEL * im.height / im.width)), Image.LANCZOS) for im in images]
    height = max(im.height for im in scaled)
    columns = 2
    rows = (len(scaled) + columns - 1) // columns
    sheet = Image.new("RGB", (columns * PANEL, rows * height), "white")
    for k, im in enumerate(scaled):
        sheet.paste(im, ((k % columns) * PANEL, (k // columns) * height))
    sheet.quantize(colors=64).save(out, optimize=True)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
