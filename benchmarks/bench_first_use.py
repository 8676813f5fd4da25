"""First use after installing: how long numba compiles for ``oilwhirl paper``.

Run: python benchmarks/bench_first_use.py

A fresh process with an empty numba cache runs the quick paper (every kernel the full
paper needs, on shorter transients) while a listener on numba's ``numba:compile`` events
adds up the time spent compiling, each function's own time without the functions it
compiles in turn; then a second process on the same cache runs it again, loading the
kernels. Printed: wall times of both, compiling in all (goal: at most 15 s, issue 20), and the
functions that take longest. The machine's load moves these by 30 % or more: compare
runs made one after the other.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import collections, json, shutil, sys, tempfile, time
from numba.core import event
own = collections.defaultdict(float)
stack = []
class Timer(event.Listener):
    def on_start(self, ev):
        stack.append([time.perf_counter(), 0.0])
    def on_end(self, ev):
        t0, inner = stack.pop()
        d = time.perf_counter() - t0
        name = str(ev.data.get("dispatcher", "?")).split(" at ")[0]
        own[name.replace("CPUDispatcher(<function ", "")] += d - inner
        if stack:
            stack[-1][1] += d
event.register("numba:compile", Timer())
start = time.perf_counter()
from oilwhirl.report.paper import reproduce_paper
out = tempfile.mkdtemp()
reproduce_paper(out + "/paper", quick=True)
shutil.rmtree(out)
print(json.dumps({"wall": time.perf_counter() - start, "compile": sum(own.values()),
                  "top": sorted(own.items(), key=lambda kv: -kv[1])[:8]}))
"""


def run(cache: str) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    out = subprocess.check_output([sys.executable, "-c", CHILD], env=env, text=True)
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    with tempfile.TemporaryDirectory() as cache:
        cold = run(cache)
        warm = run(cache)
    print("oilwhirl paper --quick in a fresh process")
    print(f"   empty numba cache: {cold['wall']:6.1f} s, of which compiling "
          f"{cold['compile']:.1f} s (goal: at most 15 s)")
    print(f"   cache filled:      {warm['wall']:6.1f} s, compiling {warm['compile']:.1f} s")
    print("   longest compilations (own time):")
    for name, seconds in cold["top"]:
        print(f"      {seconds:5.2f} s  {name}")


if __name__ == "__main__":
    main()
