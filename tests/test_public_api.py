"""The public API: ``import ridebio`` names every entry point, loads nothing heavy, is the only
package the user-facing code imports, and the README's Python example runs as written."""
import ast
import importlib
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import ridebio

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
IMPLEMENTATION = ("exudyn_models", "postprocess")
PYTHON_BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def user_facing_code() -> list[tuple[str, str]]:
    """(where, source) of every piece of code a user reads: the python blocks of the docs' pages
    (those marked ``# not run`` too) and the README, the gallery examples and the scenario scripts."""
    code = []
    for page in [*sorted((ROOT / "docs").glob("*.md")), README]:
        code += [(f"{page.relative_to(ROOT)}, python block {k + 1}", block)
                 for k, block in enumerate(PYTHON_BLOCK.findall(page.read_text()))]
    for script in [*sorted((ROOT / "examples").glob("*.py")), *sorted((ROOT / "scripts").glob("*.py"))]:
        code.append((str(script.relative_to(ROOT)), script.read_text()))
    return code


def imported_modules(source: str) -> list[tuple[int, str, list[str]]]:
    """(line, module, names) of every import statement, at any depth; names is empty for ``import m``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name, []) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            found.append((node.lineno, "." * node.level + (node.module or ""), [a.name for a in node.names]))
    return found


def test_every_exported_name_resolves_to_the_object_its_module_defines():
    assert len(ridebio.__all__) == len(set(ridebio.__all__))
    for name in ridebio.__all__:
        value = getattr(ridebio, name)
        assert value is not None, name
        assert value is getattr(importlib.import_module(ridebio._EXPORTS[name]), name), \
            f"ridebio.{name} is not {ridebio._EXPORTS[name]}.{name}"
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        ridebio.no_such_name


def test_the_user_facing_code_imports_ridebio_only():
    """The guard: docs, README, gallery and scripts import ``ridebio`` (``import ridebio as rb`` or
    ``from ridebio import X``, X a name of ``ridebio.__all__``), never the implementation layers
    ``exudyn_models`` and ``postprocess`` nor a subpackage of ridebio."""
    code = user_facing_code()
    assert len(code) >= 20 and any(where.startswith("docs/") for where, _ in code)
    wrong = []
    for where, source in code:
        assert not re.search(r"import_module\(\s*['\"](exudyn_models|postprocess)", source), where
        for line, module, names in imported_modules(source):
            top = module.split(".")[0]
            if top in IMPLEMENTATION or (top == "ridebio" and module != "ridebio"):
                wrong.append(f"{where}, line {line}: imports {module}")
            elif module == "ridebio":
                wrong += [f"{where}, line {line}: ridebio has no {n}" for n in names if n not in ridebio.__all__]
    assert not wrong, "\n".join(wrong)


def test_the_guard_sees_the_imports_it_forbids():
    source = ("import postprocess\nfrom exudyn_models.roads.inputs import HarmonicRoad\n"
              "def f():\n    from ridebio.paper import report\n")
    assert [(line, module) for line, module, _ in imported_modules(source)] == \
        [(1, "postprocess"), (2, "exudyn_models.roads.inputs"), (4, "ridebio.paper")]


def test_import_ridebio_and_the_command_line_load_no_heavy_dependency():
    code = ("import sys, ridebio, ridebio.cli\n"
            "for heavy in ('exudyn', 'xarray', 'matplotlib', 'distributed', 'dask'):\n"
            "    assert heavy not in sys.modules, heavy + ' imported at start'")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_the_package_docstring_example_runs(tmp_path):
    """The literal block of ``ridebio.__doc__`` (after its ``::``), in a fresh process."""
    code = textwrap.dedent(ridebio.__doc__.split("::\n", 1)[1].split("\nNames are", 1)[0])
    assert "import ridebio as rb" in code and "full_car_model" in code
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert len(p.stdout.split()) == 2 and all(float(v) > 0 for v in p.stdout.split())


def test_readme_python_example_runs(tmp_path):
    """The first ```python block after '## Python API' in the README, run in a fresh process."""
    section = README.read_text().split("## Python API", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 16                # the short example the README promises
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "pelvis peak load" in p.stdout and (tmp_path / "bump.nc").stat().st_size > 0
