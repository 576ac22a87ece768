"""One integration path: every Exudyn run goes through integration.solve, and any failure of it
raises SolverFailed naming the time reached, the step and the case."""
import ast
from pathlib import Path

import numpy as np
import pytest

from exudyn_models.analyses.harmonic import STEP_RETRIES, poincare_section, steady_state
from exudyn_models.analyses.shooting import stroboscopic_map
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.inputs import HarmonicRoad, IsolatedIrregularity
from exudyn_models.solver.exudyn_system import build_exudyn_system
from exudyn_models.solver.integration import NewtonTolerance, SolverFailed, case_context, solve

ROOT = Path(__file__).resolve().parents[1]


def _phase_zero_state(model):
    return np.concatenate([static_equilibrium(model).x, np.zeros(model.dofs)])


def _fail_with_false(monkeypatch, printed=""):
    """Make every SolveDynamic print ``printed`` and return False (older Exudyn's quiet failure);
    return the list of the step counts it was asked for."""
    import exudyn as exu

    asked = []

    def fail(mbs, settings, *args, **kwargs):
        asked.append(settings.timeIntegration.numberOfSteps)
        print(printed)
        return False

    monkeypatch.setattr(exu.MainSystem, "SolveDynamic", fail)
    return asked


def test_a_newton_failure_raises_solver_failed_with_the_time_the_step_and_the_case(coupled, capsys):
    """A relative tolerance no iteration can reach (1e-30, no absolute floor) on a fixed step:
    Exudyn gives up in the first steps; its banner does not reach stdout."""
    model, road = coupled, IsolatedIrregularity(0.1, 10.0)
    message = (r"failed \(DYNAMIC SOLVER FAILED\) at t = 0\.003 s of 0\.3 s for coupled \(nonlinear\) with "
               r".*isolated irregularity.* at step_s = 0\.003: Newton did not converge")
    with (build_exudyn_system(model, static_equilibrium(model).x, base_motion=road) as system,
          pytest.raises(SolverFailed, match=message) as failure):
        solve(system.mbs, 0.3, 100, newton=NewtonTolerance(1e-30, 0.0), context=case_context(model, road))
    assert isinstance(failure.value, RuntimeError)
    assert "DYNAMIC SOLVER FAILED" not in capsys.readouterr().out


def test_the_failure_message_carries_what_exudyn_printed_before_its_banner(coupled, monkeypatch):
    _fail_with_false(monkeypatch, "WARNING: singular Jacobian\n***\nDYNAMIC SOLVER FAILED:\n***")
    model = coupled
    with (build_exudyn_system(model, static_equilibrium(model).x) as system,
          pytest.raises(SolverFailed, match=r"at t = .* \(Exudyn: WARNING: singular Jacobian\)$")):
        solve(system.mbs, 1.0, 1000, context="a test")


def test_a_poincare_section_of_a_failing_run_raises_instead_of_returning_the_samples_so_far(coupled):
    """The pelvis started 1 m into the seat: Newton fails within 6 ms."""
    model = coupled
    state = _phase_zero_state(model)
    state[model.mass_index("pelvis")] -= 1.0
    with pytest.raises(SolverFailed, match=r"at t = 0\.005994\d* s of .*harmonic"):
        poincare_section(model, 0.02, 7.0, state, samples=5)


def test_a_quiet_false_return_is_a_failure_too(coupled, monkeypatch):
    """Exudyn versions that return False instead of raising left poincare_section silent."""
    _fail_with_false(monkeypatch)
    model = coupled
    with pytest.raises(SolverFailed, match="at t = an unknown time"):
        poincare_section(model, 0.02, 7.0, _phase_zero_state(model), samples=5)
    with pytest.raises(SolverFailed, match="harmonic"):
        stroboscopic_map(model, 0.02, 7.0, _phase_zero_state(model))


def test_the_steady_state_retries_a_failed_frequency_with_half_the_step(coupled, monkeypatch):
    asked = _fail_with_false(monkeypatch)
    with pytest.raises(SolverFailed, match=r"step_s = 0\.00025\b"):
        steady_state(coupled, HarmonicRoad(0.02, 5.0))
    assert len(asked) == STEP_RETRIES + 1 and asked[1] == 2 * asked[0] and asked[2] == 4 * asked[0]


def test_solve_dynamic_is_called_in_one_module_only():
    """The solver set-up lives in exudyn_models/solver/integration.py; no analysis keeps its own copy."""
    callers = set()
    for folder in ("exudyn_models", "ridebio", "postprocess"):
        for path in (ROOT / folder).rglob("*.py"):
            tree = ast.parse(path.read_text(), str(path))
            if any(isinstance(node, ast.Attribute) and node.attr == "SolveDynamic" for node in ast.walk(tree)):
                callers.add(path.relative_to(ROOT).as_posix())
    assert callers == {"exudyn_models/solver/integration.py"}
