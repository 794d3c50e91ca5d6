"""pcdist.io: point files, every format the pcdist CLI reads and writes (pcdist::lidar).

    points, extras = pcdist.io.read("000006.bin")            # KITTI: extras {"reflectance": (N,)}
    points, extras = pcdist.io.read("sweep.bin", fields=5)   # nuScenes: {"intensity", "ring"}
    pcdist.io.write("out.ply", points, {"ring": rings})       # ring ids travel as a PLY property

Formats by extension: .bin (float32 records, `fields` per point, x y z first), .ply (ascii, binary little
endian), .pcd (ascii, binary), .xyz / .txt, .npy (read only). Points are (N, 3) float32 and every file
written reads back bit for bit. A missing, truncated or malformed file raises ValueError naming the file
and the position.
"""
from . import _pcdist

__all__ = ["read", "write"]


def read(path, *, fields=4, format="auto"):
    """The points (N, 3) float32 and the per-point extras {name: (N,) float32} of a point file."""
    return _pcdist.read_points(str(path), fields, format)


def write(path, points, extras=None, *, fields=4, format="auto"):
    """Writes points (N, 3) and extras {name: (N,)} (ring ids as "ring") to `path`; the format from its
    extension. A .bin file holds `fields` floats per point: x y z and the extras pcdist.io.read names for
    that count (4: reflectance, 5: intensity and ring)."""
    _pcdist.write_points(str(path), points, dict(extras or {}), fields, format)
