"""The maps shipped inside the package: every file is recorded with its source, licence and sha256
in the ``SOURCES.md`` beside it, the bytes match, and every scenario kind runs from them alone."""

from __future__ import annotations

import hashlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

import aahp
from aahp.random_maps import KINDS, SHIPPED_DATA, data_dir

SHA_LINE = re.compile(r"^\s+([0-9a-f]{64})\s+(\S+)$", re.M)
FOLDERS = ("movingai", "rosmaps")


def recorded(folder: str) -> dict[str, str]:
    text = (SHIPPED_DATA / folder / "SOURCES.md").read_text(encoding="utf-8")
    return {name: sha for sha, name in SHA_LINE.findall(text)}


@pytest.mark.parametrize("folder", FOLDERS)
def test_every_shipped_file_is_recorded_with_its_sha256_and_licence(folder: str) -> None:
    d = SHIPPED_DATA / folder
    files = sorted(p.name for p in d.iterdir() if p.name not in ("SOURCES.md", ".gitattributes"))
    shas = recorded(folder)
    assert files and sorted(shas) == files
    for name in files:
        assert hashlib.sha256((d / name).read_bytes()).hexdigest() == shas[name], name
    text = (d / "SOURCES.md").read_text(encoding="utf-8")
    assert "Licence" in text or "licence" in text.lower()


def test_the_default_data_directory_is_the_shipped_one_inside_the_package() -> None:
    assert data_dir() == SHIPPED_DATA
    assert SHIPPED_DATA.is_relative_to(Path(aahp.__file__).parent)
    assert {p.name for p in (SHIPPED_DATA / "rosmaps").glob("*.yaml")} == {"TenByTen.yaml", "depot.yaml", "tb3_sandbox.yaml", "warehouse.yaml"}
    assert len(list((SHIPPED_DATA / "movingai").glob("*.map.scen"))) == 5


def test_every_kind_runs_from_an_empty_directory_with_no_data_variable(tmp_path: Path) -> None:
    # A user's session: no AAHP_DATA, a working directory with nothing in it or beside it.
    code = (
        "import aahp\nfrom aahp.random_maps import KINDS\n"
        "for k in sorted(KINDS):\n"
        "    s = aahp.random_scenarios(k, 2, 0)\n"
        "    assert len(s) == 2 and s[0].name == f'{k}-0000', s[0].name\n"
        "print(' '.join(sorted(KINDS)))\n"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "AAHP_DATA"}
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == sorted(KINDS)
    assert {"movingai", "rosmaps", "rosmap_walkers"} <= set(out.stdout.split())
