"""The C++ sources keep the layout of .clang-format (docs/code.md): clang-format changes nothing.
The check is first shown to see a badly laid-out file, then run on every C++ file git tracks."""
import os
import shutil
import subprocess

import pytest

from repo_support import SOURCE_DIR

CLANG_FORMAT = shutil.which("clang-format")
pytestmark = pytest.mark.skipif(CLANG_FORMAT is None, reason="clang-format not installed")


def misplaced(files, cwd):
    """The files clang-format would change, with the style file of `cwd`."""
    p = subprocess.run([CLANG_FORMAT, "--dry-run", "--Werror", "--style=file", *files], cwd=cwd,
                       capture_output=True, text=True)
    return sorted({line.split(":")[0] for line in p.stderr.splitlines() if ": error:" in line})


def test_a_badly_laid_out_file_is_seen(tmp_path):
    shutil.copy(os.path.join(SOURCE_DIR, ".clang-format"), tmp_path / ".clang-format")
    (tmp_path / "good.cpp").write_text("int F(int x) { return x + 1; }\n")
    (tmp_path / "bad.cpp").write_text("int F(int x){\nreturn x+1;}\n")
    assert misplaced(["good.cpp", "bad.cpp"], tmp_path) == ["bad.cpp"]


def test_every_cpp_file_keeps_the_layout():
    out = subprocess.run(["git", "-C", SOURCE_DIR, "ls-files", "*.cpp", "*.hpp", "*.h"],
                         capture_output=True, text=True, check=True)
    files = out.stdout.split()
    assert misplaced(files, SOURCE_DIR) == []
