"""Stress check for issue 21 (not part of tests/run.sh): the eight-instances-in-eight-threads
test, 50 times in a row in one process, then 20 times as separate processes while two CPU hogs
run. Prints one line per phase and exits non-zero on the first failure or crash.

    .venv/bin/python tests/fmu/stress_threads.py [--in-process 50] [--processes 20] [--hogs 2]
"""

import argparse
import gc
import multiprocessing
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmu_helpers import MODELS, Unpacked, build_fmus  # noqa: E402
from test_fmu_state import test_eight_instances_in_eight_threads_match_one as eight_threads  # noqa: E402


def hog(stop):
    x = 0
    while not stop.is_set():
        x = (x * 1103515245 + 12345) % 2**31


def in_process(times):
    unpacked = {m: Unpacked(p) for m, p in build_fmus().items()}
    for _ in range(times):
        eight_threads(unpacked)
        gc.collect()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--in-process", type=int, default=50, help="runs in this process")
    parser.add_argument("--processes", type=int, default=20, help="runs, each in a process of its own")
    parser.add_argument("--hogs", type=int, default=2, help="busy processes while the separate runs go")
    parser.add_argument("--once", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.once:
        in_process(1)
        return 0

    start = time.monotonic()
    in_process(args.in_process)
    print(f"{args.in_process} runs in one process: passed ({time.monotonic() - start:.1f} s)", flush=True)

    stop = multiprocessing.Event()
    hogs = [multiprocessing.Process(target=hog, args=(stop,), daemon=True) for _ in range(args.hogs)]
    for h in hogs:
        h.start()
    start, failures = time.monotonic(), []
    try:
        for k in range(args.processes):
            run = subprocess.run([sys.executable, __file__, "--once"], capture_output=True, text=True)
            if run.returncode != 0:
                failures.append((k, run.returncode, run.stderr[-2000:]))
    finally:
        stop.set()
        for h in hogs:
            h.join()
    for k, code, stderr in failures:
        print(f"separate run {k}: exit status {code}\n{stderr}", file=sys.stderr)
    passed = args.processes - len(failures)
    print(f"{passed}/{args.processes} separate processes with {args.hogs} CPU hogs: "
          f"{'passed' if not failures else 'FAILED'} ({time.monotonic() - start:.1f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
