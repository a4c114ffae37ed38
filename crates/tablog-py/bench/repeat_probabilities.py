"""The Python API's call overhead: `Model.probabilities()` N times on one model, against the
Rust API doing the same work (crates/tablog-core/examples/repeat_probabilities.rs).

    python crates/tablog-py/bench/repeat_probabilities.py examples/alarm.pl 1000

Install the package built in release first (`pip install ./crates/tablog-py`).
"""

import sys
import time

import tablog


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else "examples/alarm.pl"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    m = tablog.Model.load(path)
    first = m.probabilities()
    start = time.perf_counter()
    for _ in range(n):
        p = m.probabilities()
    kept = (time.perf_counter() - start) / n
    assert p == first
    start = time.perf_counter()
    for _ in range(n):
        m.forget()  # no kept circuit: ground, compile and evaluate again
        m.probabilities()
    whole = (time.perf_counter() - start) / n
    print(f"kept circuit: {kept * 1e6:.2f} us per call; whole run: {whole * 1e6:.2f} us per call ({len(first)} queries)")


if __name__ == "__main__":
    main()
