"""One progress mechanism: the library reports to a factory it is given and never draws itself."""
from __future__ import annotations

import copy

from exudyn_models.core.progress import no_progress, progress_bar, progress_factory
from exudyn_models.studies.analysis_types.transient import transient_case
from exudyn_models.studies.cases import DEFAULT_SPEC, run_case
from exudyn_models.studies.engine import run_study


class Recorder:
    """A factory that records what each progress it makes is told."""

    def __init__(self):
        self.made = []

    def __call__(self, total, initial=0, unit="case", desc=""):
        recorder = self

        class _Progress:
            def __init__(self):
                self.n = initial
                recorder.made.append({"total": total, "initial": initial, "unit": unit, "desc": desc, "updates": []})

            def update(self, k=1):
                self.n += k
                recorder.made[-1]["updates"].append(k)

            def close(self):
                recorder.made[-1]["closed"] = self.n

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                self.close()
                return False

        return _Progress()


def _cases(n):
    out = []
    for k3 in (1e5, 5e5, 2e6)[:n]:
        spec = copy.deepcopy(DEFAULT_SPEC)
        spec["parameters"]["k3"] = k3
        spec["run"]["duration_s"] = 0.2
        out.append(transient_case(spec, {"k3": k3}))
    return out


def test_a_study_reports_every_case_to_the_factory_it_is_given_and_a_rerun_starts_where_it_stood(tmp_path):
    cases = _cases(3)
    first = Recorder()
    run_study(cases[:2], tmp_path, run_case, workers=1, progress=first, name="two")
    assert first.made == [{"total": 2, "initial": 0, "unit": "case", "desc": "two", "updates": [1, 1], "closed": 2}]
    again = Recorder()
    run_study(cases, tmp_path, run_case, workers=1, progress=again, name="three")
    assert again.made[0]["total"] == 3 and again.made[0]["initial"] == 2 and again.made[0]["closed"] == 3


def test_true_and_false_stand_for_the_bar_and_silence():
    assert progress_factory(True) is progress_bar and progress_factory(False) is no_progress
    assert progress_factory(None) is no_progress
    recorder = Recorder()
    assert progress_factory(recorder) is recorder
    with no_progress(5, 1) as silent:
        silent.update(3)
    assert silent.n == 4
