"""The ProbLog compatibility layer: three scripts in the style of ProbLog's documentation
(library use, DTProbLog, LFI), with `from problog...` changed to `from tablog.problog...`,
must print ProbLog 2.3's numbers. `scripts/NAME.problog.out` is what `problog`'s own Python
package printed for the same script with the original imports (recorded outside the tests)."""

import pathlib
import re
import subprocess
import sys

import pytest

SCRIPTS = pathlib.Path(__file__).parent / "scripts"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?$")


def same_output(expected: str, got: str) -> bool:
    """Equal line by line, except that a number ending a line may differ by 1e-9."""
    e, g = expected.splitlines(), got.splitlines()
    if len(e) != len(g):
        return False
    for a, b in zip(e, g):
        if a == b:
            continue
        ma, mb = NUMBER.search(a), NUMBER.search(b)
        if not (ma and mb and a[: ma.start()] == b[: mb.start()]):
            return False
        if abs(float(ma.group()) - float(mb.group())) > 1e-9:
            return False
    return True


@pytest.mark.parametrize("name", sorted(p.stem for p in SCRIPTS.glob("*.py")))
def test_script_prints_problogs_numbers(name):
    script = SCRIPTS / f"{name}.py"
    text = script.read_text()
    assert "from problog" not in text and "from tablog.problog" in text
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    expected = (SCRIPTS / f"{name}.problog.out").read_text()
    assert same_output(expected, out.stdout), f"expected:\n{expected}\ngot:\n{out.stdout}"


def test_same_output_catches_a_difference():
    assert same_output("a 0.5\n", "a 0.5000000000001\n")
    assert not same_output("a 0.5\n", "a 0.51\n")
    assert not same_output("a 0.5\n", "b 0.5\n")
