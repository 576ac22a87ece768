"""Which study an output folder holds: a study file run into a folder that holds another study's
results is refused, or with ``overwrite`` the other study's reports are moved aside first, so
that no old report stands beside the new ones looking current.

The folder's study is named in ``.ridebio-study.json`` ({"name", "analysis"}), written when a
study starts. The same study (the same name and analysis, its grid changed or not) resumes in
its folder: its records are content-addressed by case id, and the store verifies each one
(:mod:`exudyn_models.studies.engine`).
"""
from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

from exudyn_models.core.errors import InputError
from exudyn_models.core.files import write_json

MARKER = ".ridebio-study.json"
"""The file that names the study an output folder holds."""
KEPT = ("cases", "failures", "quarantine", MARKER)
"""What stays when another study's outputs are moved aside: the verified, content-addressed store."""


class OtherStudyError(InputError):
    """The output folder holds another study's results."""


def folder_study(out: Path) -> dict | None:
    """{"name", "analysis"} of the study whose results ``out`` holds, or None (none, or unreadable)."""
    try:
        found = json.loads((Path(out) / MARKER).read_text())
    except (OSError, ValueError):
        return None
    return found if isinstance(found, dict) else None


def claim(out: Path, name: str, analysis: str, overwrite: bool = False) -> list[Path]:
    """Make ``out`` the folder of study ``name`` (of ``analysis``). If it holds another study,
    raise OtherStudyError naming both, unless ``overwrite``: then move that study's outputs
    (everything but :data:`KEPT`) into ``out/replaced-<time>/`` and return where they went."""
    out = Path(out)
    mine = {"name": name, "analysis": analysis}
    held = folder_study(out)
    moved: list[Path] = []
    if held is not None and {k: held.get(k) for k in mine} != mine:
        if not overwrite:
            raise OtherStudyError(f"--out {out} holds the results of another study ({held.get('analysis')} study "
                                  f"{held.get('name')!r}, this is {analysis} study {name!r}): give another folder, "
                                  "or --overwrite to move its reports aside")
        aside = out / f"replaced-{time.strftime('%Y%m%dT%H%M%S')}"
        for item in sorted(out.iterdir()):
            if item.name not in KEPT and not item.name.startswith("replaced-"):
                aside.mkdir(exist_ok=True)
                moved.append(Path(shutil.move(str(item), str(aside / item.name))))
    write_json(out / MARKER, mine)
    return moved
