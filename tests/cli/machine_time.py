"""The outputs that measure the machine, not the run: the summary.json keys ending in
`wall_time_s` (wall_time_s, contact_wall_time_s, contact_filter_wall_time_s,
checkpoint_wall_time_s). Comparisons of two runs (repeatability, thread counts, numberings,
resume) leave them out; everything else must agree: same_outputs is the one comparer."""
import os
import re

_LINE = re.compile(rb'^\s*"[a-z0-9_]*wall_time_s":')


def is_machine_key(key):
    return key.endswith("wall_time_s")


def without_machine_lines(text):
    """summary.json bytes without the lines of the machine's measurements."""
    return b"\n".join(l for l in text.splitlines() if not _LINE.match(l))


def output_files(d, skip=()):
    """The files below run folder d, relative to it, sorted (without the names in skip)."""
    out = []
    for root, _, names in os.walk(d):
        out += [os.path.relpath(os.path.join(root, n), d) for n in names]
    return sorted(n for n in out if n not in skip)


def same_outputs(da, db, what, skip=()):
    """Asserts that run folders da and db hold the same files, byte for byte, summary.json without
    the lines of the machine's measurements; returns the file names."""
    a, b = output_files(da, skip), output_files(db, skip)
    assert a == b, f"different files ({what}): {sorted(set(a) ^ set(b))}"
    for name in a:
        x = open(os.path.join(da, name), "rb").read()
        y = open(os.path.join(db, name), "rb").read()
        if name == "summary.json":
            x, y = without_machine_lines(x), without_machine_lines(y)
        assert x == y, f"{name} differs between {what} ({da}, {db})"
    return a
