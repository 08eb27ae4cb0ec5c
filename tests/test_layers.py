#!/usr/bin/env python3
"""Layers that only point down: no circle of cross-file calls in the library
(src/), the bench or the viewer (tools/call_graph.py), and the graph finds a
circle where there is one.

    test_layers.py SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

root = sys.argv[1]
tool = os.path.join(root, "tools", "call_graph.py")
failures = 0


def run(*paths):
    return subprocess.run([sys.executable, tool, *paths], capture_output=True, text=True)


# The graph sees a circle through a call and one through a descriptor.
with tempfile.TemporaryDirectory() as tmp:
    files = {
        "upper.c": "int lower(void);\nint upper(void) { return lower(); }\n",
        "lower.c": "int middle(void);\nint lower(void) { return middle(); }\n",
        "middle.c": "struct m { int (*f)(void); };\n"
        "const struct m table = {upper};\nint middle(void) { return 0; }\n",
        "user.c": "struct m;\nextern const struct m table;\n"
        "const void *use(void) { return &table; }\n",
    }
    for name, text in files.items():
        with open(os.path.join(tmp, name), "w") as f:
            f.write(text)
    got = run(tmp)
    if got.returncode != 1 or "upper.c" not in got.stdout or "middle.c" not in got.stdout:
        print("FAIL: the call-through-a-pointer circle upper -> lower -> middle -> upper "
              "was not found:\n" + got.stdout + got.stderr)
        failures += 1
    if "user.c" in got.stdout.split("circle:", 1)[-1]:
        print("FAIL: user.c only points down, yet it is in a circle:\n" + got.stdout)
        failures += 1

for group in (["src"], ["tools/bench", "tools/common"], ["tools/view", "tools/common"]):
    got = run(*(os.path.join(root, p) for p in group))
    if got.returncode != 0:
        print("FAIL: %s call each other in a circle:\n%s%s" % (" ".join(group), got.stdout,
                                                                got.stderr))
        failures += 1
    else:
        print("%s: %s" % (" ".join(group), got.stdout.strip()))

sys.exit(1 if failures else 0)
