#!/usr/bin/python3
"""A scan panel for the documentation: the bird's-eye view coloured by height and the range image coloured by
range, each with a labelled colour bar and axes in metres or degrees; a PNG and an SVG beside it.

    /usr/bin/python3 scripts/scan_figure.py SCAN --out plots/NAME.png [--title T] [--pcdist build/cli/pcdist]

SCAN: a KITTI .bin (float32 x y z reflectance) or a .ply written by pcdist (binary, float properties, with a
`ring` column as `pcdist simulate` writes it). The ring of each point of a .bin comes from the scan's firing
order, as `pcdist render` finds it (`pcdist decimate --keep even` and `--keep odd` write the ring column).
Top: bird's-eye view (x forward to the right, y left upwards, equal scale), each 1/400 of the extent a cell holding
its highest point's height z, the colour scale over the 2 %..98 % heights. Bottom: the range image, one row per
ring (ring 0, the top beam, on top), as many azimuth columns over the points' azimuth span (+y side on the left)
as a well-filled ring has returns,
each cell the nearest return's range. Drawn with gnuplot; cells without a point stay white.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

import gnuplot_figure  # scripts/, beside this file


def read_ply(path):
    """Points (N, 3) and the named float columns of a binary little-endian PLY with float properties only."""
    with open(path, "rb") as f:
        names, count = [], 0
        if f.readline().strip() != b"ply":
            sys.exit(f"scan_figure: {path} is not a PLY file")
        while True:
            line = f.readline().decode().strip()
            if line.startswith("format") and "binary_little_endian" not in line:
                sys.exit(f"scan_figure: {path}: only binary little-endian PLY files are read here")
            if line.startswith("element vertex"):
                count = int(line.split()[2])
            elif line.startswith("property"):
                kind, name = line.split()[1:3]
                if kind != "float":
                    sys.exit(f"scan_figure: {path}: property {name} is {kind}, not float")
                names.append(name)
            elif line == "end_header":
                break
        data = np.frombuffer(f.read(4 * len(names) * count), dtype="<f4").reshape(count, len(names))
    columns = dict(zip(names, data.T))
    return np.stack([columns["x"], columns["y"], columns["z"]], axis=1), columns


def scan_with_rings(path, pcdist):
    """(points (N, 3), ring (N,) int) of SCAN."""
    if path.endswith(".ply"):
        points, columns = read_ply(path)
        if "ring" not in columns:
            sys.exit(f"scan_figure: {path} has no ring column")
        return points.astype(np.float64), columns["ring"].astype(int)
    with tempfile.TemporaryDirectory() as tmp:
        parts = []
        for keep in ("even", "odd"):
            out = os.path.join(tmp, keep + ".ply")
            subprocess.run([pcdist, "decimate", path, out, "--keep", keep], check=True, capture_output=True)
            parts.append(read_ply(out))
    points = np.concatenate([p for p, _ in parts]).astype(np.float64)
    rings = np.concatenate([c["ring"] for _, c in parts]).astype(int)
    return points, rings


def bev_grid(points, cells=400):
    """The BEV raster (rows: x from lo to hi, columns: y from lo to hi), each occupied cell the highest z in
    it, NaN elsewhere; and the cell size, lo and hi (x, y) of the 0.5 %..99.5 % extent."""
    lo = np.percentile(points[:, :2], 0.5, axis=0)
    hi = np.percentile(points[:, :2], 99.5, axis=0)
    size = float(np.max(hi - lo)) / cells
    shape = np.ceil((hi - lo) / size).astype(int) + 1
    keep = np.all((points[:, :2] >= lo) & (points[:, :2] <= hi), axis=1)
    p = points[keep]
    ij = np.floor((p[:, :2] - lo) / size).astype(int)
    grid = np.full(shape, -np.inf)
    np.maximum.at(grid, (ij[:, 0], ij[:, 1]), p[:, 2])
    grid[np.isinf(grid)] = np.nan
    return grid, size, lo


def range_grid(points, rings, columns):
    """The range image (rows: rings from the lowest id, columns: azimuth from the smallest), each occupied
    cell the nearest return's range, NaN elsewhere; and the column width and smallest azimuth (degrees)."""
    azimuth = np.degrees(np.arctan2(points[:, 1], points[:, 0]))
    distance = np.linalg.norm(points, axis=1)
    a_lo = azimuth.min()
    width = (azimuth.max() - a_lo) / columns
    col = np.minimum(((azimuth - a_lo) / width).astype(int), columns - 1)
    row = rings - rings.min()
    grid = np.full((row.max() + 1, columns), np.inf)
    np.minimum.at(grid, (row, col), distance)
    grid[np.isinf(grid)] = np.nan
    return grid, width, a_lo


def write_matrix(path, grid):
    """grid as gnuplot's binary array (float32, first index fastest: one grid row per image row)."""
    np.ascontiguousarray(grid, dtype="<f4").tofile(path)


VIRIDIS = ("0 '#440154', 1 '#482878', 2 '#3E4A89', 3 '#31688E', 4 '#26828E', 5 '#1F9E89', 6 '#35B779', "
           "7 '#6DCD59', 8 '#B4DE2C', 9 '#FDE725'")
INFERNO = ("0 '#000004', 1 '#1B0C41', 2 '#4A0C6B', 3 '#781C6D', 4 '#A52C60', 5 '#CF4446', 6 '#ED6925', "
           "7 '#FB9B06', 8 '#F7D13D', 9 '#FCFFA4'")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scan")
    ap.add_argument("--out", required=True, help="the PNG; the SVG goes beside it")
    ap.add_argument("--title", default=None)
    ap.add_argument("--pcdist", default=os.environ.get("PCDIST_BUILD_DIR", "build") + "/cli/pcdist")
    args = ap.parse_args()
    points, rings = scan_with_rings(args.scan, args.pcdist)
    title = args.title or f"{os.path.basename(args.scan)} ({len(points)} points)"
    bev, cell, lo = bev_grid(points)
    # about one column per return of a well-filled ring: no empty stripes between a ring's returns
    columns = int(np.percentile(np.bincount(rings - rings.min()), 75))
    ranges, column, a_lo = range_grid(points, rings, max(columns, 16))
    hi = lo + cell * (np.array(bev.shape) - 1)
    a_hi = a_lo + column * (ranges.shape[1] - 1)
    z_lo, z_hi = np.percentile(points[:, 2], [2, 98])
    ring_lo, ring_hi = rings.min(), rings.max()
    # the BEV panel keeps equal scale: its height in the figure follows the extent's aspect ratio
    width_px = 1100
    bev_aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])  # height / width of the x-right, y-up view
    bev_px = int(np.clip(bev_aspect, 0.3, 1.0) * 750)
    range_px = 300
    head_px, gap_px = 70, 95
    height_px = bev_px + range_px + head_px + gap_px + 60
    with tempfile.TemporaryDirectory() as tmp:
        bev_file = os.path.join(tmp, "bev.f32")
        range_file = os.path.join(tmp, "range.f32")
        # gnuplot's horizontal axis is the scan's x (the fast index), its vertical axis the scan's y
        write_matrix(bev_file, bev.T)
        write_matrix(range_file, ranges)
        top = 1 - head_px / height_px
        split = 1 - (head_px + bev_px) / height_px
        body = [
            f"set multiplot title '{title}'",
            "set lmargin at screen 0.09", "set rmargin at screen 0.84",
            # bird's-eye view: x forward to the right, y left upwards
            f"set tmargin at screen {top:.4f}", f"set bmargin at screen {split:.4f}",
            "set size ratio -1", f"set palette defined ({VIRIDIS})",
            f"set xrange [{lo[0] - cell:.2f}:{hi[0] + cell:.2f}]", f"set yrange [{lo[1] - cell:.2f}:{hi[1] + cell:.2f}]",
            f"set cbrange [{z_lo:.2f}:{z_hi:.2f}]",
            "set xlabel 'x, forward [m]' offset 0,0.5", "set ylabel 'y, to the left [m]'",
            "set cblabel 'height z [m] (highest point per cell)'",
            f'set title "bird\'s-eye view, {cell:.2f} m cells"',
            "set colorbox vertical user origin screen 0.87, screen %.4f size screen 0.025, screen %.4f"
            % (split, top - split),
            "set grid front lc rgb '#bbbbbb' lw 0.5",
            f"plot '{bev_file}' binary array=({bev.shape[0]},{bev.shape[1]}) format='%float' "
            f"dx={cell} dy={cell} origin=({lo[0]},{lo[1]}) with image notitle",
            # range image: rows = rings (top ring on top), columns = azimuth (+y side on the left)
            "set size noratio", f"set tmargin at screen {split - gap_px / height_px:.4f}",
            f"set bmargin at screen {60 / height_px:.4f}",
            f"set palette defined ({INFERNO})",
            f"set xrange [{a_hi + column:.2f}:{a_lo - column:.2f}]", f"set yrange [{ring_hi + 0.5}:{ring_lo - 0.5}]",
            f"set cbrange [0:{np.nanpercentile(ranges, 99.5):.1f}]",
            "set xlabel 'azimuth [deg] (0 = forward, positive to the left)' offset 0,0.5",
            "set ylabel 'ring (0 = top beam)'", "set cblabel 'range [m] (nearest return per cell)'",
            "set title 'range image'",
            "set colorbox vertical user origin screen 0.87, screen %.4f size screen 0.025, screen %.4f"
            % (60 / height_px, split - (gap_px + 60) / height_px),
            f"plot '{range_file}' binary array=({ranges.shape[1]},{ranges.shape[0]}) format='%float' "
            f"dx={column} dy=1 origin=({a_lo},{ring_lo}) with image notitle",
            "unset multiplot",
        ]
        gnuplot_figure.write_png_and_svg(args.out, width_px, height_px, body, font_size=11)
    print(f"scan_figure: {args.scan} ({len(points)} points) -> {args.out} and its .svg")


if __name__ == "__main__":
    main()
