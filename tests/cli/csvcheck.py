"""Read csv outputs of ftanalyze back with Python's csv module and compare
each with the text output of the same run: csvcheck.py DIR LIST, LIST a file
of lines 'NAME [COLUMN ...]' for DIR/NAME.txt and DIR/NAME.csv; prints
'ok NAME' or 'not ok NAME: WHY' for each.

The csv must be a pure table (the header row first, no '#' lines, no blank
lines, every row as many fields as the header); its column names, without the
csv-only COLUMNs, must be the text output's column-name comment line, and its
rows, without those columns, the text output's rows field by field: numbers
equal as numbers (nan equal to nan), other fields as text.  With pandas
installed, pandas.read_csv must read the same shape and names."""
import csv
import math
import sys


def number(s):
    try:
        return float(s)
    except ValueError:
        return None


def same(a, b):
    x, y = number(a), number(b)
    if x is None or y is None:
        return a == b
    return x == y or (math.isnan(x) and math.isnan(y))


def main(text_path, csv_path, extra):
    with open(csv_path, newline="") as f:
        raw = f.read()
    lines = raw.split("\n")
    if not raw.endswith("\n"):
        return "the csv does not end in a newline"
    for i, line in enumerate(lines[:-1]):
        if line.startswith("#") or not line.strip():
            return "csv line %d is %s" % (i + 1, "a comment" if line else "blank")
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    if any(number(h) is not None for h in header):
        return "the first csv row is not column names: %r" % header
    for i, row in enumerate(rows):
        if len(row) != len(header):
            return "csv row %d has %d fields, the header %d" % (i + 1, len(row), len(header))
    keep = [i for i, h in enumerate(header) if h not in extra]
    if len(keep) != len(header) - len(extra):
        return "the csv lacks a column of %r" % extra
    names = [header[i] for i in keep]
    with open(text_path) as f:
        text = f.read().split("\n")
    if not any(line.startswith("#") and line[1:].split() == names for line in text):
        return "the text output has no column-name line %r" % " ".join(names)
    data = [line.split() for line in text if line.strip() and not line.startswith("#")]
    if len(data) != len(rows) - 1:
        return "%d text rows, %d csv rows" % (len(data), len(rows) - 1)
    if not data:
        return "no rows"
    for n, (t, c) in enumerate(zip(data, rows[1:])):
        c = [c[i] for i in keep]
        if len(t) != len(c) or not all(same(a, b) for a, b in zip(t, c)):
            return "row %d: text %r, csv %r" % (n + 1, t, c)
    try:
        import pandas
    except ImportError:
        return None
    frame = pandas.read_csv(csv_path)
    if frame.shape != (len(rows) - 1, len(header)) or list(frame.columns) != header:
        return "pandas.read_csv reads %r, columns %r" % (frame.shape, list(frame.columns))
    return None


if __name__ == "__main__":
    with open(sys.argv[2]) as f:
        jobs = [line.split() for line in f if line.strip()]
    for name, *extra in jobs:
        base = sys.argv[1] + "/" + name
        try:
            why = main(base + ".txt", base + ".csv", extra)
        except Exception as e:      # a csv that breaks the reader is a failure too
            why = repr(e)
        print("ok " + name if not why else "not ok %s: %s" % (name, why))
