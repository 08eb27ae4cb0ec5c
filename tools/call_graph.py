#!/usr/bin/env python3
"""The cross-file call graph of C sources, and its circles.

    call_graph.py [--edges] DIR|FILE.c ...

Each non-static function (and each global `const T name = {...}` object,
such as a search method's descriptor) is defined in one file; its name in
another file (a call, a function pointer in a table, `&name`) is an edge. Files in a circle (a strongly
connected component of more than one file) call each other, directly or
round about: the layers do not point one way. Prints the circles (and with
--edges every edge); exit 1 when there is one. Text only: comments and
strings are stripped, macros are not expanded.
"""
import os
import re
import sys

DEFINITION = re.compile(r"^(?!static)[A-Za-z_][\w \*]*?\b([A-Za-z_]\w*)\s*\([^;{]*\)\s*\{", re.M)
OBJECT = re.compile(r"^const \w+ (\w+) = \{", re.M)
NAME = re.compile(r"\b([A-Za-z_]\w*)\b")


def read_sources(paths):
    files = []
    for p in paths:
        if os.path.isdir(p):
            files += sorted(os.path.join(p, f) for f in os.listdir(p) if f.endswith(".c"))
        else:
            files.append(p)
    text = {}
    for f in files:
        s = open(f, encoding="utf-8").read()
        s = re.sub(r"/\*.*?\*/", " ", s, flags=re.S)
        s = re.sub(r"//[^\n]*", " ", s)
        text[f] = re.sub(r'"(\\.|[^"\\])*"', '""', s)
    return text


def edges_of(text):
    defined = {}
    for f, s in text.items():
        for pattern in (DEFINITION, OBJECT):
            for m in pattern.finditer(s):
                defined[m.group(1)] = f
    edges = {}
    for f, s in text.items():
        for name in set(NAME.findall(s)):
            g = defined.get(name)
            if g and g != f:
                edges.setdefault((f, g), set()).add(name)
    return edges


def circles(nodes, edges):
    """Tarjan's strongly connected components with more than one node."""
    succ = {n: sorted(b for (a, b) in edges if a == n) for n in nodes}
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            visit(v)
    return out


def main(argv):
    show_edges = "--edges" in argv
    paths = [a for a in argv if a != "--edges"]
    if not paths:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    text = read_sources(paths)
    edges = edges_of(text)
    found = circles(sorted(text), edges)
    if show_edges:
        for (a, b), names in sorted(edges.items()):
            print("%s -> %s: %s" % (a, b, ", ".join(sorted(names))))
    print("%d circle(s) in %d files" % (len(found), len(text)))
    for comp in found:
        print("  circle: " + ", ".join(comp))
        for a in comp:
            for b in comp:
                if (a, b) in edges:
                    print("    %s -> %s: %s" % (a, b, ", ".join(sorted(edges[(a, b)]))))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
