"""vipro's PEP 517 build backend: `pip install .` builds the Python extension with the project's
own CMake build and packs <build>/python/vipro into a wheel. Standard library only, so it builds
offline and with --no-build-isolation (Debian 12 packages no CMake-driving backend).

The build tree: `-C build-dir=PATH` (pip's --config-settings) or VIPRO_BUILD_DIR names an existing,
configured one to reuse (seconds, nothing recompiled when it is up to date; it is rebuilt when the
sources changed since), or a folder that does not exist yet or is empty, which becomes a tree of
the backend's own (the package test's: never the suite's shared build tree, whose _vipro.so the
Python tests beside it import); otherwise build/pip in the source tree. A tree of its own is
configured here for the interpreter pip runs under and built for the extension alone (the
libraries it links; no program, tests or benchmarks).
The version and summary are CMakeLists.txt's project(), the one source of both.
"""
from __future__ import annotations

import base64
import hashlib
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import time
import zipfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]
NAME = "vipro"
# the zip entries' time: fixed, so the same tree gives the same wheel (SOURCE_DATE_EPOCH wins)
ZIP_TIME = (1980, 1, 1, 0, 0, 0)


class BuildError(RuntimeError):
    """What went wrong, said as pip shows it."""


def _project() -> tuple[str, str]:
    """(version, summary) from CMakeLists.txt's project(vipro VERSION x.y.z DESCRIPTION "...")."""
    text = (SOURCE / "CMakeLists.txt").read_text()
    found = re.search(r'project\(\s*vipro\s+VERSION\s+([0-9][0-9.]*)\s+DESCRIPTION\s+"([^"]*)"', text)
    if not found:
        raise BuildError(f"{SOURCE / 'CMakeLists.txt'}: no project(vipro VERSION ... DESCRIPTION \"...\")")
    return found.group(1), found.group(2)


def _metadata() -> str:
    version, summary = _project()
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {version}\nSummary: {summary}\n"
            "License-File: LICENSE\nRequires-Python: >=3.9\nRequires-Dist: numpy\n")


def _wheel_tag() -> str:
    """cp311-cp311-linux_x86_64: the extension is built for this interpreter's ABI and platform."""
    if sys.implementation.name != "cpython":
        raise BuildError(f"vipro's extension is built for CPython, not {sys.implementation.name}")
    python = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{python}-{python}{sys.abiflags}-{platform}"


def _dist_info() -> str:
    return f"{NAME}-{_project()[0]}.dist-info"


def _run(command: list[str]) -> None:
    print("vipro_backend:", " ".join(command), flush=True)
    if subprocess.run(command, cwd=SOURCE).returncode != 0:
        raise BuildError(f"vipro_backend: failed: {' '.join(command)}")


def _cache_value(build: Path, key: str) -> str | None:
    cache = build / "CMakeCache.txt"
    for line in cache.read_text(errors="replace").splitlines():
        if line.startswith(key + ":"):
            return line.split("=", 1)[1]
    return None


def _named_tree(config_settings: dict | None) -> Path | None:
    """The build tree named by -C build-dir= or VIPRO_BUILD_DIR: a configured one checked to be this
    source's, or a new one configured there (a folder not there yet, or empty)."""
    named = (config_settings or {}).get("build-dir") or os.environ.get("VIPRO_BUILD_DIR")
    if not named:
        return None
    build = Path(named).resolve()
    if not build.exists() or (build.is_dir() and not any(build.iterdir())):
        return _own_tree(build)
    if not (build / "CMakeCache.txt").is_file():
        raise BuildError(f"vipro_backend: build-dir {build} is not a configured CMake build tree (no CMakeCache.txt) "
                         "nor an empty folder for one")
    configured_from = _cache_value(build, "vipro_SOURCE_DIR")
    if configured_from is None or Path(configured_from).resolve() != SOURCE:
        raise BuildError(f"vipro_backend: build-dir {build} was configured from {configured_from}, not from {SOURCE}")
    return build


def _own_tree(build: Path) -> Path:
    """A tree of the backend's own (build/pip unless named), configured for the interpreter
    running this backend (once; later builds are incremental). The libraries compile in batches of
    sources (VIPRO_UNITY_LIBRARIES, as the release preset does): fewer compilations a first build. A
    compiler cache in the environment (CMAKE_CXX_COMPILER_LAUNCHER=ccache) is CMake's to use."""
    generator = ["-G", "Ninja"] if shutil.which("ninja") and not (build / "CMakeCache.txt").exists() else []
    _run(["cmake", "-S", str(SOURCE), "-B", str(build), *generator, "-DCMAKE_BUILD_TYPE=Release",
          f"-DPython_EXECUTABLE={sys.executable}", "-DVIPRO_PYTHON=ON", "-DVIPRO_BUILD_TESTS=OFF",
          "-DVIPRO_BUILD_BENCH=OFF", "-DVIPRO_WARNINGS_AS_ERRORS=OFF", "-DVIPRO_UNITY_LIBRARIES=ON"])
    return build


def _built_package(config_settings: dict | None) -> Path:
    """<build>/python/vipro with the extension up to date and built for this interpreter."""
    build = _named_tree(config_settings) or _own_tree(SOURCE / "build" / "pip")
    _run(["cmake", "--build", str(build), "--target", "vipro_python"])
    package = build / "python" / NAME
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    if not (package / f"_vipro{suffix}").is_file():
        found = sorted(p.name for p in package.glob("_vipro*")) if package.is_dir() else []
        raise BuildError(f"vipro_backend: {package} has no _vipro{suffix} for {sys.executable} (found: "
                         f"{', '.join(found) or 'nothing'}; the build tree is for another Python, or "
                         "was configured without it: see CMake's message on pybind11 and python3-dev)")
    return package


def _record_line(arcname: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


def _zip_time() -> tuple:
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch and epoch.isdigit():
        return max(time.gmtime(int(epoch))[:6], ZIP_TIME)
    return ZIP_TIME


def _write_wheel(path: Path, files: list[tuple[str, bytes, bool]]) -> None:
    """The zip with its RECORD last: files are (name in the wheel, bytes, executable)."""
    record_name = f"{_dist_info()}/RECORD"
    record = [_record_line(name, data) for name, data, _ in files] + [f"{record_name},,"]
    files = files + [(record_name, ("\n".join(record) + "\n").encode(), False)]
    partial = path.with_name(path.name + ".part")  # a failed build leaves no half wheel
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as wheel:
        for name, data, executable in files:
            info = zipfile.ZipInfo(name, date_time=_zip_time())
            info.external_attr = (0o755 if executable else 0o644) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(info, data)
    partial.replace(path)


def _dist_info_files() -> list[tuple[str, bytes, bool]]:
    info = _dist_info()
    wheel = f"Wheel-Version: 1.0\nGenerator: vipro_backend\nRoot-Is-Purelib: false\nTag: {_wheel_tag()}\n"
    return [(f"{info}/METADATA", _metadata().encode(), False), (f"{info}/WHEEL", wheel.encode(), False),
            (f"{info}/LICENSE", (SOURCE / "LICENSE").read_bytes(), False)]


# ---- PEP 517 hooks ----

def get_requires_for_build_wheel(config_settings=None):
    return []  # CMake, a compiler, pybind11 and numpy come from the system (tools/install-deps.sh)


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    folder = Path(metadata_directory) / _dist_info()
    folder.mkdir(parents=True, exist_ok=True)
    for name, data, _ in _dist_info_files():
        (folder / Path(name).name).write_bytes(data)
    return folder.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    package = _built_package(config_settings)
    files = [(f"{NAME}/{p.name}", p.read_bytes(), p.suffix == ".so")
             for p in sorted(package.iterdir()) if p.is_file() and p.suffix in (".py", ".pyi", ".typed", ".so")]
    name = f"{NAME}-{_project()[0]}-{_wheel_tag()}.whl"
    _write_wheel(Path(wheel_directory) / name, files + _dist_info_files())
    return name


def _sdist_members() -> list[str]:
    """The files git tracks (a clone's), or the tree without build outputs when it is no clone."""
    listed = subprocess.run(["git", "-C", str(SOURCE), "ls-files", "-z"], capture_output=True)
    if listed.returncode == 0 and listed.stdout:
        return sorted(n for n in listed.stdout.decode().split("\0") if n and (SOURCE / n).is_file())
    skipped = {".git", "build", "renders", "__pycache__"}
    return sorted(str(p.relative_to(SOURCE)) for p in SOURCE.rglob("*")
                  if p.is_file() and not skipped.intersection(p.relative_to(SOURCE).parts))


def build_sdist(sdist_directory, config_settings=None):
    top = f"{NAME}-{_project()[0]}"
    path = Path(sdist_directory) / f"{top}.tar.gz"
    partial = path.with_name(path.name + ".part")
    with tarfile.open(partial, "w:gz") as sdist:
        for member in _sdist_members():
            sdist.add(SOURCE / member, arcname=f"{top}/{member}", recursive=False)
        info = tarfile.TarInfo(f"{top}/PKG-INFO")
        data = _metadata().encode()
        info.size, info.mode = len(data), 0o644
        sdist.addfile(info, io.BytesIO(data))
    partial.replace(path)
    return path.name
