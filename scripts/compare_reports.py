#!/usr/bin/env python3
"""Whether two results folders' study reports agree, times aside (docs/studies.md).

    python3 scripts/compare_reports.py results /tmp/fresh/results

Every table row of every <study>/report.md is compared, except what depends on timings: tables
under a Cost or equal-time heading, columns whose header names a time or efficiency, and the
expectations graded on time. Prints each differing row and a count; exits 1 if any differ. The
renderer is deterministic, so a rerun from a fresh clone must reproduce every other row exactly.
"""
import re
import sys
from pathlib import Path

TIME_COLUMN = re.compile(r"render s|cost s|efficiency|wall|seconds|paths/s|time", re.I)

def tables(path):
    """(heading, header cells, body rows) of every markdown table in the file."""
    heading, out, current = "", [], None
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            heading = line
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if current is None:
                current = (heading, cells, [])
                out.append(current)
            elif not set("".join(cells)) <= set("-: "):
                current[2].append(cells)
        else:
            current = None
    return out

def comparable(path):
    """The report's table rows that do not depend on timings, with their headings."""
    rows = []
    for heading, header, body in tables(path):
        if re.search(r"cost|equal time", heading, re.I):
            continue
        keep = [i for i, h in enumerate(header) if not TIME_COLUMN.search(h)]
        for row in body:
            text = " | ".join(row)
            if "Expectations" in heading and re.search(
                    r"equal time|equal-time|efficiency|render_s|common times", text, re.I):
                continue
            rows.append((heading, tuple(row[i] for i in keep if i < len(row))))
    return rows

a, b = Path(sys.argv[1]), Path(sys.argv[2])
differences = compared = 0
for report in sorted(a.glob("*/report.md")):
    other = b / report.parent.name / "report.md"
    if not other.is_file():
        print("missing", other)
        differences += 1
        continue
    ra, rb = comparable(report), comparable(other)
    compared += len(ra)
    if ra != rb:
        for x, y in zip(ra, rb, strict=False):   # a count mismatch is reported below
            if x != y:
                differences += 1
                print(report.parent.name, "\n  ", x, "\n  ", y)
        if len(ra) != len(rb):
            differences += 1
            print(report.parent.name, "row counts", len(ra), len(rb))
print(f"{compared} table rows compared, {differences} differ")
sys.exit(1 if differences else 0)
