"""make_bad_scene.py BASE OUT EDIT: writes BASE with one edit applied (a Python statement on `s`)."""
import json
import sys

base, out, edit = sys.argv[1:4]
s = json.load(open(base))
exec(edit)
json.dump(s, open(out, "w"), indent=1)
