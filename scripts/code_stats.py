#!/usr/bin/env python3
"""Lines per module and the longest functions of a pgff tree (a brace-counting heuristic, not a parser).

Usage: scripts/code_stats.py [ROOT] [--top N]   (the figures of issue 17's note: before/after line counts)
A module is a folder under src/ (with its include/pgff/<module> headers), plus data_loaders, render, viewer,
benchmarks and tests. A function is a definition that starts at column 0 of a .cc file (after namespaces) and
ends at its matching closing brace; lambdas and class-body methods count toward their enclosing function.
"""
import os
import re
import sys


def module_of(rel):
    parts = rel.split(os.sep)
    if parts[0] == "src" and len(parts) > 2:
        return parts[1]
    if parts[0] == "include" and len(parts) > 3:
        return parts[2]
    if parts[0] in ("data_loaders", "render", "viewer", "benchmarks", "tests", "examples"):
        return parts[0]
    return None


SIGNATURE = re.compile(r"^[A-Za-z_~][\w:<>,\s\*&~\[\]]*\b([\w:~]+)\s*\(")


def functions(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        line = lines[i]
        m = SIGNATURE.match(line)
        if m and not line.startswith(("namespace", "struct", "class", "enum", "using", "typedef", "#", "static_assert")) \
                and not line.rstrip().endswith(";"):
            # find the opening brace (the signature may span lines)
            j = i
            while j < len(lines) and "{" not in lines[j] and not lines[j].rstrip().endswith(";"):
                j += 1
            if j < len(lines) and "{" in lines[j]:
                depth = 0
                k = j
                while k < len(lines):
                    code = re.sub(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'|//.*', "", lines[k])
                    depth += code.count("{") - code.count("}")
                    if depth <= 0 and k >= j:
                        break
                    k += 1
                out.append((k - i + 1, m.group(1), i + 1))
                i = k + 1
                continue
        i += 1
    return out


def main():
    args = sys.argv[1:]
    top = 10
    if "--top" in args:
        top = int(args[args.index("--top") + 1])
        del args[args.index("--top"):args.index("--top") + 2]
    root = args[0] if args else "."
    counts, files, funcs = {}, {}, []
    for base in ("src", "include", "data_loaders", "render", "viewer", "benchmarks", "tests", "examples"):
        for dirpath, _, names in os.walk(os.path.join(root, base)):
            for name in names:
                if not name.endswith((".cc", ".h", ".cpp", ".hpp")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                mod = module_of(rel)
                if mod is None:
                    continue
                with open(path, encoding="utf-8", errors="replace") as f:
                    n = sum(1 for _ in f)
                counts[mod] = counts.get(mod, 0) + n
                files[mod] = files.get(mod, 0) + 1
                if name.endswith((".cc", ".cpp")) and not rel.startswith("tests"):
                    funcs += [(length, f"{rel}:{line} {fn}") for length, fn, line in functions(path)]
    print("module            files  lines")
    for mod in sorted(counts):
        print(f"{mod:<16} {files[mod]:>6} {counts[mod]:>6}")
    print(f"{'total':<16} {sum(files.values()):>6} {sum(counts.values()):>6}")
    funcs.sort(reverse=True)
    print(f"\nlongest functions (lines, outside tests):")
    for length, where in funcs[:top]:
        print(f"{length:>5}  {where}")
    print(f"functions over 80 lines: {sum(1 for l, _ in funcs if l > 80)} of {len(funcs)}")


if __name__ == "__main__":
    main()
