"""The public API: ``import ridebio`` names every entry point, loads nothing heavy, and the
README's Python example runs as written."""
import re
import subprocess
import sys
from pathlib import Path

import ridebio

README = Path(__file__).resolve().parent.parent / "README.md"


def test_every_exported_name_resolves():
    for name in ridebio.__all__:
        assert getattr(ridebio, name) is not None, name


def test_import_ridebio_and_the_command_line_load_no_heavy_dependency():
    code = ("import sys, ridebio, ridebio.cli\n"
            "for heavy in ('exudyn', 'xarray', 'matplotlib', 'distributed', 'dask'):\n"
            "    assert heavy not in sys.modules, heavy + ' imported at start'")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_readme_python_example_runs(tmp_path):
    """The first ```python block after '## Python API' in the README, run in a fresh process."""
    section = README.read_text().split("## Python API", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 16                # the short example the README promises
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "pelvis peak load" in p.stdout and (tmp_path / "bump.nc").stat().st_size > 0
