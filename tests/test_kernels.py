"""The kernels run as Python (oilwhirl.kernels.interpret) give what the compiled kernels
give, on every rotor of the corpus that the command line runs that way; such a process
never loads numba, and one that needs numba says so at once (issue 20: a cached
``equilibrium`` took 0.85-1.2 s, most of it loading numba)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from oilwhirl import Controller, find_equilibrium, kernels, linearize, paper_case
from oilwhirl.films import CLOSED_FORM_MODELS

TESTS = Path(__file__).resolve().parent
LAWS = {"none": Controller.none(), "p": Controller.p(2.0), "pd": Controller.pd(4.0, 2e-4)}
SPEEDS = (150.0, 733.0, 2500.0)

INTERPRETED = """
import json, sys
from oilwhirl import kernels
assert kernels.interpret()
sys.path.insert(0, {tests!r})
from conftest import OTHER_ROTORS
from test_kernels import LAWS, SPEEDS, closed_form_rotors
from oilwhirl import find_equilibrium, linearize
out = {{}}
for name, case in closed_form_rotors(OTHER_ROTORS).items():
    for law, control in LAWS.items():
        for w in SPEEDS:
            lm = linearize(case.with_control(control), w)
            out[f"{{name}} {{law}} {{w}}"] = [lm.equilibrium.as_dict(), lm.as_dict()]
print(json.dumps({{"numba": "numba" in sys.modules, "results": out}}))
"""


def closed_form_rotors(others: dict) -> dict:  # type: ignore[type-arg]
    """The corpus's rotors that the command line computes interpreted: the paper's rigid
    rotor model on a closed-form film (light and heavy, short and long, small and
    large clearance)."""
    return {name: case for name, case in {**others, "paper": paper_case()}.items()
            if case.symmetric_rigid and case.bearing.model in CLOSED_FORM_MODELS}


def test_interpreted_statics_are_the_compiled_ones(corpus: dict) -> None:  # type: ignore[type-arg]
    """Equilibrium and linearisation (eqs. 14-21) under every law at three speeds: the
    interpreted kernels run the same source as the compiled ones, so the numbers agree
    to the last bit (observed: identical; the bound allows 4 ulp for a libm that
    rounds a last digit differently)."""
    done = subprocess.run([sys.executable, "-c", INTERPRETED.format(tests=str(TESTS))],
                          capture_output=True, text=True, timeout=300, check=True)
    child = json.loads(done.stdout)
    assert child["numba"] is False
    rotors = closed_form_rotors({k: v for k, v in corpus.items() if k != "paper"})
    assert len(rotors) >= 5
    assert {c.bearing.model for c in rotors.values()} == {"short", "long"}
    assert len(child["results"]) == len(rotors) * len(LAWS) * len(SPEEDS)
    for name, case in rotors.items():
        for law, control in LAWS.items():
            for w in SPEEDS:
                lm = linearize(case.with_control(control), w)
                eq_child, lm_child = child["results"][f"{name} {law} {w}"]
                assert eq_child.keys() == lm.equilibrium.as_dict().keys()
                for mine, theirs in ((lm.equilibrium.as_dict(), eq_child),
                                     (lm.as_dict(), lm_child)):
                    _assert_same(mine, theirs, f"{name} {law} {w}")


def _numbers(tree: object) -> list[float]:
    if isinstance(tree, dict):
        return [x for k in sorted(tree) for x in _numbers(tree[k])]
    if isinstance(tree, list | tuple):
        return [x for v in tree for x in _numbers(v)]
    return [float(tree)] if isinstance(tree, int | float) and not isinstance(tree, bool) \
        else []


def _assert_same(mine: dict, theirs: dict, where: str) -> None:  # type: ignore[type-arg]
    a, b = np.array(_numbers(json.loads(json.dumps(mine)))), np.array(_numbers(theirs))
    assert a.size == b.size > 0, where
    np.testing.assert_array_max_ulp(a, b, maxulp=4)


@pytest.mark.parametrize("argv", [["equilibrium", "--speed", "314", "--json"],
                                  ["linearize", "--speed", "733", "--json"],
                                  ["linearize", "--speed", "900", "--control", "pd",
                                   "--kp", "4", "--kd", "2e-4", "--json"]],
                         ids=lambda a: " ".join(a[:2]))
def test_the_command_line_computes_one_point_without_numba(argv: list[str],
                                                           importtime_run) -> None:  # type: ignore[no-untyped-def]
    """A real ``oilwhirl`` process: its imports (``-X importtime``) hold no numba and
    its JSON is the compiled API's."""
    done, imported = importtime_run(argv, timeout=120)
    assert "oilwhirl.films.short" in imported
    assert "numpy" in imported
    assert not {m for m in imported if m.split(".")[0] in ("numba", "scipy", "llvmlite")}
    speed = float(argv[2])
    case = paper_case()
    if "--control" in argv:
        case = case.with_control(Controller.pd(4.0, 2e-4))
    result = (find_equilibrium(case, speed) if argv[0] == "equilibrium"
              else linearize(case, speed))
    _assert_same(result.as_dict(), json.loads(done.stdout), " ".join(argv))


@pytest.mark.parametrize("argv", [
    ["equilibrium", "--speed", "314", "--json", "--case", "{jeffcott}"],
    ["linearize", "--speed", "733", "--json", "--bearing-model", "finite"],
], ids=["jeffcott", "finite"])
def test_other_rotors_and_films_run_compiled(argv: list[str], tmp_path: Path) -> None:
    """A rotor other than the paper's, or a tabulated film, needs the compiled kernels:
    the same command loads numba and answers."""
    from oilwhirl.model.case import jeffcott_case  # noqa: PLC0415
    from oilwhirl.model.casefile import case_to_toml  # noqa: PLC0415

    (tmp_path / "j.toml").write_text(case_to_toml(jeffcott_case()))
    argv = [a.format(jeffcott=tmp_path / "j.toml") for a in argv]
    done = subprocess.run([sys.executable, "-X", "importtime", "-m", "oilwhirl", *argv],
                          capture_output=True, text=True, cwd=tmp_path, timeout=600,
                          check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "| numba" in done.stderr
    assert "journal_position" in done.stdout


def test_interpret_after_a_compiled_kernel_keeps_the_process_compiled() -> None:
    """In a process whose kernels are compiled (this one: oilwhirl was imported and
    used above), interpret() changes nothing and says so."""
    import oilwhirl.films.short  # noqa: F401, PLC0415 - a kernel module is loaded

    assert kernels.interpret() is False
    assert not kernels.interpreted()
    assert find_equilibrium(paper_case(), 314.0).iterations == 0


def test_numba_in_an_interpreted_process_is_refused_with_the_reason() -> None:
    """What needs numba (the integrators) fails at its import, naming the cause, not
    with a typing error deep inside a compilation."""
    script = ("from oilwhirl import kernels; kernels.interpret(); "
              "import oilwhirl.solvers.integrators")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 1
    assert "runs its kernels as Python (oilwhirl.kernels.interpret)" in done.stderr
