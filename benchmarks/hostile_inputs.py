"""Every class of broken, hostile and extreme input against the error contract, as a table.

Each case builds its input in a scratch folder and runs the ``vgnav`` command a user would, in a child
process with a 30 s limit; it records the exit status, the stderr's line count and first line, the wall
time and the child's peak memory (max RSS). The contract (README): a bad input exits 2 with one line on
stderr naming the file or argument and what is wrong, nothing on stdout, no output file; a valid input
is not refused.

    python benchmarks/hostile_inputs.py [--markdown] [--only NAME ...]

The inputs themselves are made by ``tests/hostile.py`` (the regression corpus the tests run too).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import hostile  # noqa: E402  (the corpus, shared with the tests)

LIMIT_S = 30.0  # the contract: a bad input is refused within this (each case carries its own limit_s)
SHARED = ROOT.parent / "shared" / "maps"


def shared_map_cases() -> list:
    """Every real map in ../shared/maps (when it is there): the valid ones must build, the broken ones
    (invalid/) be refused."""
    if not SHARED.is_dir():
        return []
    cases = []
    for path in sorted((SHARED / "houseexpo").glob("*.json")) + sorted((SHARED / "map_server").glob("*.yaml")):
        if path.name == "INDEX.json":
            continue
        cases.append(hostile.Case(f"real_{path.stem[:8]}", f"real map {path.parent.name}/{path.name[:12]}",
                                  lambda d, p=path: (["places", str(p), "-q"], []), expect=0))
    for path in sorted((SHARED / "invalid").glob("*.json")):
        cases.append(hostile.Case(f"invalid_{path.stem[:8]}", f"broken real map invalid/{path.name[:12]}",
                                  lambda d, p=path: (["places", str(p), "-q"], []), message="not a valid polygon"))
    return cases


def run_case(case, folder: Path) -> dict:
    argv, outputs = case.make(folder)
    t = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out_f, tempfile.TemporaryFile("w+") as err_f:
        proc = subprocess.Popen([sys.executable, "-m", "vgnav.cli", *argv], cwd=folder, stdout=out_f, stderr=err_f,
                                text=True, env={**os.environ, "PYTHONWARNINGS": "default"})
        code, usage = None, None
        while True:  # wait4: this child's own peak memory
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                code = os.waitstatus_to_exitcode(status)
                break
            if time.perf_counter() - t > case.limit_s:
                proc.kill()
                _, _, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.02)
        proc.returncode = code  # reaped here: Popen must not wait for it again
        wall = time.perf_counter() - t
        out_f.seek(0)
        err_f.seek(0)
        out, err = out_f.read(), err_f.read()
    if code is None:
        err = f"(killed after {case.limit_s:g} s)\n" + err
    peak_mb = usage.ru_maxrss / 1024  # KiB on Linux
    lines = [line for line in err.splitlines() if line.strip()]
    left = [str(p) for p in outputs if (folder / p).exists()]
    ok = (code == case.expect and (case.expect == 0 or (len(lines) == 1 and out == "" and not left))
          and wall <= case.limit_s)
    return dict(name=case.name, what=case.what, code=code, lines=len(lines), message=lines[0] if lines else "",
                wall_s=wall, peak_mb=peak_mb, left=left, ok=ok)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--markdown", action="store_true", help="print a markdown table")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these cases")
    args = ap.parse_args()
    cases = [c for c in hostile.CASES + shared_map_cases() if not args.only or c.name in args.only]
    rows = []
    for case in cases:
        with tempfile.TemporaryDirectory() as d:
            rows.append(run_case(case, Path(d)))
        r = rows[-1]
        if not args.markdown:
            print(f"{'ok ' if r['ok'] else 'BAD'} {r['name']:28s} exit {r['code']} lines {r['lines']} "
                  f"{r['wall_s']:5.1f} s {r['peak_mb']:6.0f} MB  {r['message'][:150]}", flush=True)
    if args.markdown:
        print("| input | exit | time (s) | peak memory (MB) | message |")
        print("|---|---|---|---|---|")
        for r in rows:
            msg = r["message"].replace("|", "\\|")
            msg = msg if len(msg) <= 160 else msg[:157] + "..."
            print(f"| {r['what']} | {r['code']} | {r['wall_s']:.1f} | {r['peak_mb']:.0f} | {msg} |")
    bad = [r["name"] for r in rows if not r["ok"]]
    print(f"{len(rows) - len(bad)}/{len(rows)} as the contract says" + (f"; not: {', '.join(bad)}" if bad else ""),
          file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
