"""The worked examples of docs/python.md run as written, from the checkout's root."""

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BLOCKS = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "python.md").read_text(), re.S)


def test_the_page_has_its_two_examples():
    assert len(BLOCKS) == 2


@pytest.mark.parametrize("k", range(len(BLOCKS)))
def test_example_runs(k, tmp_path, monkeypatch):
    pytest.importorskip("scipy") if "scipy" in BLOCKS[k] else None
    monkeypatch.chdir(ROOT)
    code = BLOCKS[k].replace('savefig("speed_sweep.png")', f'savefig({str(tmp_path / "s.png")!r})')
    exec(compile(code, f"docs/python.md example {k + 1}", "exec"), {})
