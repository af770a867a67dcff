#!/usr/bin/env python3
"""Writes the synthetic benchmark scenes of bench/compare_llvmpipe.sh as OBJ files (stdlib only).

Both scenes are in clip space (x y z w per `v` line), so they need no camera: render them with
`softgpu render FILE --clip-space` and `lpref mesh --obj FILE --clip-space`.

  tiny.obj    a grid of about a million tiny triangles (2 px^2 each at 1920x1080) over
              x, y in [-0.95, 0.95], z 0.5, w 1: per-triangle setup and binning cost, with
              barely a fragment per triangle (the small-triangle path of the rasterizer).
  layers.obj  20 full-screen quads (40 triangles) from far (z 0.95) to near (z 0.05) in draw
              order: with the depth test LESS every layer passes, so overdraw is 20 (pure
              fill rate: fragment shading, depth test and color writes).

usage: make_scenes.py OUTDIR [--width 1920] [--height 1080] [--cell 2] [--layers 20]
"""
import argparse
import os
import sys

EXTENT = 0.95  # tiny.obj covers [-EXTENT, EXTENT]^2 of clip space: no triangle touches the border


def write_atomic(path, lines):
    """Writes the file under a temporary name and renames it, so a failed run leaves no half file."""
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(tmp, "w", encoding="ascii", newline="\n") as f:
            f.writelines(lines)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def tiny_lines(width, height, cell_px):
    """A grid of (cols x rows) cells of about cell_px x cell_px pixels, two triangles per cell."""
    span_x = EXTENT * width   # the grid's size in pixels: 2 * EXTENT of the 2-unit clip range
    span_y = EXTENT * height
    cols = max(1, round(span_x / cell_px))
    rows = max(1, round(span_y / cell_px))
    yield f"# tiny.obj: {cols}x{rows} cells, {2 * cols * rows} triangles in clip space, " \
          f"{span_x * span_y / (2 * cols * rows):.2f} px^2 each at {width}x{height}\n"
    xs = [f"{-EXTENT + 2 * EXTENT * i / cols:.7f}" for i in range(cols + 1)]
    for j in range(rows + 1):
        y = f"{-EXTENT + 2 * EXTENT * j / rows:.7f}"
        for x in xs:
            yield f"v {x} {y} 0.5 1\n"
    stride = cols + 1
    for j in range(rows):
        for i in range(cols):
            a = j * stride + i + 1  # OBJ indices start at 1; a b on row j, d c above them
            b, c, d = a + 1, a + 1 + stride, a + stride
            yield f"f {a} {b} {c}\nf {a} {c} {d}\n"  # counter-clockwise in clip space (y up)


def layers_lines(count):
    """count full-screen quads at depths from 0.95 (drawn first) to 0.05 (drawn last)."""
    yield f"# layers.obj: {count} full-screen quads ({2 * count} triangles) in clip space, far to near\n"
    for k in range(count):
        z = 0.95 - (0.9 * k / (count - 1) if count > 1 else 0.0)
        for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            yield f"v {x} {y} {z:.6f} 1\n"
    for k in range(count):
        a = 4 * k + 1
        yield f"f {a} {a + 1} {a + 2}\nf {a} {a + 2} {a + 3}\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("outdir", help="directory to write tiny.obj and layers.obj into (created if missing)")
    parser.add_argument("--width", type=int, default=1920, help="image width tiny.obj is sized for")
    parser.add_argument("--height", type=int, default=1080, help="image height tiny.obj is sized for")
    parser.add_argument("--cell", type=float, default=2.0, help="grid cell side in pixels (2 triangles per cell)")
    parser.add_argument("--layers", type=int, default=20, help="number of quads in layers.obj")
    args = parser.parse_args()
    if args.width < 1 or args.height < 1 or not args.cell > 0 or args.layers < 1:
        parser.error("--width, --height, --cell and --layers must be positive")
    os.makedirs(args.outdir, exist_ok=True)
    write_atomic(os.path.join(args.outdir, "tiny.obj"), tiny_lines(args.width, args.height, args.cell))
    write_atomic(os.path.join(args.outdir, "layers.obj"), layers_lines(args.layers))
    print(f"wrote {args.outdir}/tiny.obj and {args.outdir}/layers.obj", file=sys.stderr)


if __name__ == "__main__":
    main()
