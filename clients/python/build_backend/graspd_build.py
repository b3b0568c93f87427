"""graspd_build — the client package's own PEP 517 build backend (standard library only).

Why not setuptools: `pip install clients/python` must work on a fresh Debian bookworm machine,
offline as CI is and online. With setuptools as the backend pip either downloads it into an
isolated build environment (which fails offline) or, with --no-build-isolation, uses Debian's
setuptools 66, which cannot build a wheel without the separate `wheel` package ("invalid
command 'bdist_wheel'"). This backend needs nothing to build (pyproject.toml's `requires` is
empty), so pip's isolated build has nothing to fetch.

What it builds: a pure-Python wheel of the `graspd` package (PEP 427), an editable wheel
(PEP 660: a .pth file naming this folder) and an sdist. The metadata (name, version, extras)
are stated below and in graspd/__init__.py; tests/python_install.sh checks the version against
the project's. Archive entries carry a fixed date, so a build is byte-identical to the last.
"""

import base64
import gzip
import hashlib
import io
import os
import re
import tarfile
import zipfile

NAME = "graspd-client"
DIST = "graspd_client"  # the name as a file name (PEP 427)
SUMMARY = "Python client for the graspd grasp-experiment server (JSON-RPC over TCP or Unix sockets)"
PACKAGE = "graspd"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIXED_DATE = (2020, 1, 1, 0, 0, 0)  # zip's epoch is 1980; any fixed date keeps builds equal
WHEEL_TAG = "py3-none-any"


def _version():
    with open(os.path.join(ROOT, PACKAGE, "__init__.py"), encoding="utf-8") as f:
        match = re.search(r'^__version__ = "([^"]+)"$', f.read(), re.M)
    if not match:
        raise RuntimeError(PACKAGE + "/__init__.py states no __version__")
    return match.group(1)


def _metadata():
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    lines = [
        "Metadata-Version: 2.1",
        "Name: " + NAME,
        "Version: " + _version(),
        "Summary: " + SUMMARY,
        "License: BSD-3-Clause",
        "Requires-Python: >=3.9",
        "Classifier: Programming Language :: Python :: 3",
        "Classifier: License :: OSI Approved :: BSD License",
        "Classifier: Topic :: Scientific/Engineering",
        "Provides-Extra: numpy",
        'Requires-Dist: numpy ; extra == "numpy"',
        "Description-Content-Type: text/markdown",
    ]
    return "\n".join(lines) + "\n\n" + readme


def _package_files():
    folder = os.path.join(ROOT, PACKAGE)
    return sorted(
        PACKAGE + "/" + name for name in os.listdir(folder) if name.endswith(".py")
    )


def _dist_info(extra_files):
    """The .dist-info entries for a wheel whose other entries are extra_files {path: bytes}."""
    info = "%s-%s.dist-info" % (DIST, _version())
    entries = dict(extra_files)
    entries[info + "/METADATA"] = _metadata().encode("utf-8")
    entries[info + "/WHEEL"] = (
        "Wheel-Version: 1.0\nGenerator: graspd_build\nRoot-Is-Purelib: true\nTag: %s\n" % WHEEL_TAG
    ).encode("utf-8")
    entries[info + "/top_level.txt"] = (PACKAGE + "\n").encode("utf-8")
    record = []
    for path, data in entries.items():
        digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
        record.append("%s,sha256=%s,%d" % (path, digest, len(data)))
    record.append(info + "/RECORD,,")
    entries[info + "/RECORD"] = ("\n".join(record) + "\n").encode("utf-8")
    return info, entries


def _write_wheel(wheel_directory, files):
    _, entries = _dist_info(files)
    name = "%s-%s-%s.whl" % (DIST, _version(), WHEEL_TAG)
    path = os.path.join(wheel_directory, name)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as wheel:
        for entry, data in entries.items():  # RECORD last, as PEP 427 recommends
            info = zipfile.ZipInfo(entry, FIXED_DATE)
            info.external_attr = 0o644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(info, data)
    return name


def _read(relative):
    with open(os.path.join(ROOT, relative), "rb") as f:
        return f.read()


# PEP 517 hooks.
def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def get_requires_for_build_editable(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    info, entries = _dist_info({})
    os.makedirs(os.path.join(metadata_directory, info), exist_ok=True)
    for entry, data in entries.items():
        if entry != info + "/RECORD":
            with open(os.path.join(metadata_directory, entry), "wb") as f:
                f.write(data)
    return info


prepare_metadata_for_build_editable = prepare_metadata_for_build_wheel


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    return _write_wheel(wheel_directory, {path: _read(path) for path in _package_files()})


# The editable install's finder: `graspd` from this folder's graspd/, and nothing else of it
# (a .pth naming the folder itself would make tests/, examples/ and build_backend/ importable).
_EDITABLE_FINDER = '''"""graspd-client installed editable: imports graspd from %(package)r."""
import importlib.machinery
import sys


class _GraspdFinder:
    @classmethod
    def find_spec(cls, name, path=None, target=None):
        if name != "graspd":
            return None
        return importlib.machinery.PathFinder.find_spec(name, [%(root)r])


sys.meta_path.append(_GraspdFinder)
'''


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    # The package is imported from this folder: edits to graspd/*.py apply without reinstalling.
    finder = _EDITABLE_FINDER % {"package": os.path.join(ROOT, PACKAGE), "root": ROOT}
    files = {
        "_graspd_client_editable.py": finder.encode("utf-8"),
        DIST + "_editable.pth": b"import _graspd_client_editable\n",
    }
    return _write_wheel(wheel_directory, files)


def build_sdist(sdist_directory, config_settings=None):
    base = "%s-%s" % (DIST, _version())
    members = ["pyproject.toml", "README.md", "build_backend/graspd_build.py"] + _package_files()
    members += sorted("examples/" + n for n in os.listdir(os.path.join(ROOT, "examples"))
                      if n.endswith(".py"))
    name = base + ".tar.gz"
    # gzip's header carries a time too: fixed, so that the archive is the same bytes every time.
    with open(os.path.join(sdist_directory, name), "wb") as raw, \
            gzip.GzipFile(fileobj=raw, mode="wb", mtime=1577836800) as packed, \
            tarfile.open(fileobj=packed, mode="w", format=tarfile.PAX_FORMAT) as tar:
        files = [("PKG-INFO", _metadata().encode("utf-8"))]
        files += [(m, _read(m)) for m in members]
        for member, data in files:
            info = tarfile.TarInfo(base + "/" + member)
            info.size = len(data)
            info.mode = 0o644
            info.mtime = 1577836800  # FIXED_DATE
            tar.addfile(info, io.BytesIO(data))
    return name
