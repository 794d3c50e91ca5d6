"""One version: the file VERSION is what the extension, the installed package's metadata and the CLI say."""
import importlib.metadata
import pathlib

import pcdist

VERSION = (pathlib.Path(__file__).resolve().parents[2] / "VERSION").read_text().strip()


def test_the_package_reports_the_version_file():
    assert pcdist.__version__ == VERSION
    assert importlib.metadata.version("pcdist") == VERSION
