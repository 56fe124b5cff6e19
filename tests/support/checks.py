"""Pass/fail bookkeeping shared by the Python test scripts: check() counts and prints each failure,
report() prints 'N passed, N failed' and exits non-zero on any failure."""
import sys

counts = {"passed": 0, "failed": 0}


def check(name, cond, detail=""):
    if not isinstance(name, str):  # check(cond, name) would pass whatever cond is
        raise TypeError(f"check(name, cond, detail): the name comes first, not {name!r}")
    if cond:
        counts["passed"] += 1
    else:
        counts["failed"] += 1
        print(f"FAIL {name} {detail}")


def report():
    print(f"{counts['passed']} passed, {counts['failed']} failed")
    sys.exit(1 if counts["failed"] else 0)
