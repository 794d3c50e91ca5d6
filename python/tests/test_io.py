"""pcdist.io: every written format reads back bit for bit, with its extras; bad files raise ValueError naming
the file."""
import numpy as np
import pytest

import pcdist
import pcdist.io
from conftest import cloud


@pytest.mark.parametrize("extension", ["ply", "pcd", "xyz", "bin"])
def test_every_format_round_trips_points_and_extras(tmp_path, rng, extension):
    points = (cloud(rng, 50) * 40.0).astype(np.float32)
    rings = np.arange(50, dtype=np.float32) % 7
    path = tmp_path / f"scan.{extension}"
    if extension == "bin":  # nuScenes layout: x y z intensity ring
        extras = {"intensity": np.linspace(0, 255, 50, dtype=np.float32), "ring": rings}
        pcdist.io.write(path, points, extras, fields=5)
        assert path.stat().st_size == 50 * 5 * 4
        back, back_extras = pcdist.io.read(path, fields=5)
    else:
        extras = {"ring": rings}
        pcdist.io.write(path, points, extras)
        back, back_extras = pcdist.io.read(path)
    np.testing.assert_array_equal(back, points)
    for name, column in extras.items():
        np.testing.assert_array_equal(back_extras[name], column)
    assert back.dtype == np.float32 and back.shape == (50, 3)


def test_a_kitti_bin_reads_its_reflectance(tmp_path, rng):
    records = np.concatenate([cloud(rng, 20), rng.uniform(0, 1, size=(20, 1))], axis=1).astype(np.float32)
    path = tmp_path / "000000.bin"
    records.tofile(path)
    points, extras = pcdist.io.read(path)
    np.testing.assert_array_equal(points, records[:, :3])
    np.testing.assert_array_equal(extras["reflectance"], records[:, 3])
    # the same file as distances see it
    assert pcdist.chamfer(points, points) == 0.0


def test_bad_files_raise_value_error_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match="missing.ply: cannot open"):
        pcdist.io.read(tmp_path / "missing.ply")
    truncated = tmp_path / "short.bin"
    truncated.write_bytes(b"\0" * 10)
    with pytest.raises(ValueError, match="short.bin"):
        pcdist.io.read(truncated)
    with pytest.raises(ValueError, match="unknown point-file extension"):
        pcdist.io.read(tmp_path / "scan.las")
    with pytest.raises(ValueError, match="extra 'ring' must have shape \\(3,\\)"):
        pcdist.io.write(tmp_path / "x.ply", np.zeros((3, 3)), {"ring": np.zeros(2)})
