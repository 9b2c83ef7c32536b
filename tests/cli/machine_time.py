"""The outputs that measure the machine, not the run: the summary.json keys ending in
`wall_time_s` (wall_time_s, contact_wall_time_s, contact_filter_wall_time_s). Comparisons of two
runs (repeatability, thread counts, numberings) leave them out; everything else must agree."""
import re

_LINE = re.compile(rb'^\s*"[a-z0-9_]*wall_time_s":')


def is_machine_key(key):
    return key.endswith("wall_time_s")


def without_machine_lines(text):
    """summary.json bytes without the lines of the machine's measurements."""
    return b"\n".join(l for l in text.splitlines() if not _LINE.match(l))
