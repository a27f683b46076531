"""Rewrite the stored golden summaries: ``python -m tests.golden.regenerate [CASE ...]``.

Without arguments every case of :data:`tests.golden.cases.CASES` is rerun; with case names
(``two-dof/frc-qo``) only those are, the others are kept.  Review the diff of
``tests/golden/golden.json`` and say in the commit message why each changed value moved.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from tests.golden.cases import CASES, GOLDEN_FILE, dump, load_golden, run_case


def _write(golden: dict) -> None:
    ordered = {k: golden[k] for k in CASES if k in golden}
    text = dump(ordered)
    if json.loads(text) != ordered:
        raise AssertionError("golden.json would not read back as written")
    GOLDEN_FILE.write_text(text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="*", help=f"case names (default: all): {', '.join(CASES)}")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.cases) - set(CASES))
    if unknown:
        parser.error(f"unknown case(s) {unknown}; cases are {sorted(CASES)}")
    golden = {k: v for k, v in load_golden().items() if k in CASES}
    failed = []
    for case in args.cases or list(CASES):
        start = time.process_time()
        with tempfile.TemporaryDirectory() as folder:
            try:
                golden[case] = run_case(case, Path(folder) / "study")
            except Exception as exc:  # report and go on: one broken case must not hide the others
                print(f"{case}: FAILED {type(exc).__name__}: {exc}", file=sys.stderr)
                failed.append(case)
                continue
        print(f"{case}: {time.process_time() - start:.1f} s CPU", file=sys.stderr)
        _write(golden)  # after every case: an interrupted regeneration keeps what it computed
    print(f"wrote {GOLDEN_FILE}" + (f"; not regenerated (failed): {failed}" if failed else ""), file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
