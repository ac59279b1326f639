#!/usr/bin/env python3
"""check_reports.py SCHEMA PATH...: validates every report.json found under PATH (a file or a
folder, searched recursively) against the JSON Schema SCHEMA (python3-jsonschema, Draft 2020-12),
and loads every trace CSV (traces/insertion-NNN.csv) with Python's csv module in strict mode:
the header and every row must have the same number of fields, and the contact column must be
filled on every row of a simulated campaign's trace on the lock-step clock. The C++ tests run
it on every report they write (tests/support/report_check.hpp). Prints one line per file; exits 1 on the
first kind of failure with the file, the row and what is wrong; 2 when nothing was found."""
import csv
import json
import pathlib
import sys

try:
    import jsonschema
except ImportError:
    print("check_reports: python3-jsonschema is missing (scripts/setup installs it)", file=sys.stderr)
    sys.exit(1)

TRACE_COLUMNS = 26


def check_report(validator, path):
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    errors = sorted(validator.iter_errors(report), key=lambda e: list(e.absolute_path))
    for e in errors[:5]:
        where = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        print(f"FAIL {path}: {where}: {e.message}")
    if not errors:
        print(f"ok   {path}: schema {report['schema_version']}, {len(report['insertions'])} insertions")
    return report if not errors else None


def check_trace(path, simulated):
    problems = []
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f, strict=True))
    if not rows:
        return [f"{path}: empty"]
    header = rows[0]
    if len(header) != TRACE_COLUMNS or header[-1] != "contact":
        problems.append(f"{path}:1: header has {len(header)} fields, expected {TRACE_COLUMNS} ending in contact")
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            problems.append(f"{path}:{n}: {len(row)} fields, the header has {len(header)}")
        elif simulated and not row[-1]:
            problems.append(f"{path}:{n}: the contact column is empty")
    if not problems:
        print(f"ok   {path}: {len(rows) - 1} rows x {len(header)} fields")
    return problems


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    schema = json.loads(pathlib.Path(sys.argv[1]).read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    reports = []
    for arg in sys.argv[2:]:
        p = pathlib.Path(arg)
        reports += [p] if p.is_file() else sorted(p.rglob("report.json"))
    if not reports:
        print("check_reports: no report.json under " + " ".join(sys.argv[2:]), file=sys.stderr)
        return 2
    failed = False
    for path in reports:
        report = check_report(validator, path)
        failed |= report is None
        # cellsim answers the contact state only on the lock-step clock (a simulated sensor on
        # the real clock leaves the column empty).
        simulated = (report is not None and report.get("clock") == "sim" and
                     (report.get("config") or {}).get("sensor", {}).get("source") == "sim")
        for trace in sorted((path.parent / "traces").glob("insertion-*.csv")):
            problems = check_trace(trace, simulated)
            for p in problems[:5]:
                print("FAIL " + p)
            failed |= bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
