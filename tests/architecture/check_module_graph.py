#!/usr/bin/env python3
"""Checks every #include "pgff/<module>/..." of pgff's module folders against cmake/module_graph.txt.

A module's folders: include/pgff/<module> and src/<module> for the core, data_loaders (module loaders),
render, viewer, src/cli (module cli). A file of module A may include pgff/B/... when B = A or B is reachable
from A in the graph. Prints one line per violation (file:line, the edge, the rule) and exits 1; exits 0 when
every include follows the graph. A module folder or an included module without a rule is a violation too,
so a new module cannot slip past the table.

  check_module_graph.py [--root DIR] [--graph FILE] [--edges]
"""

import argparse
import pathlib
import re
import sys

SOURCE_SUFFIXES = {".h", ".hh", ".hpp", ".inl", ".ipp", ".c", ".cc", ".cpp", ".cxx", ".in"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]pgff/([^/">]+)/')
RULE = re.compile(r"^([a-z0-9_]+):(.*)$")
# Folders whose module is not their name; every other folder of include/pgff and src is its own module.
ADAPTER_FOLDERS = {"data_loaders": "loaders", "render": "render", "viewer": "viewer", "src/cli": "cli"}


class GraphError(Exception):
    pass


def read_graph(path):
    """{module: [direct deps]} from the table; GraphError naming file:line on a malformed line."""
    graph = {}
    for number, raw in enumerate(path.read_text().splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        match = RULE.match(line)
        if not match:
            raise GraphError(f"{path}:{number}: expected '<module>: <modules...>', found '{raw.strip()}'")
        module = match.group(1)
        if module in graph:
            raise GraphError(f"{path}:{number}: a second rule for '{module}'")
        graph[module] = match.group(2).split()
    for module, deps in graph.items():
        for dep in deps:
            if dep not in graph:
                raise GraphError(f"{path}: rule '{module}' names '{dep}', which has no rule")
    return graph


def reachable(graph):
    """{module: set of modules it may use}; GraphError when the table has a cycle."""
    allowed = {}
    for module in graph:
        seen, pending = set(), list(graph[module])
        while pending:
            dep = pending.pop()
            if dep not in seen:
                seen.add(dep)
                pending.extend(graph[dep])
        if module in seen:
            raise GraphError(f"module graph: '{module}' depends on itself (a cycle)")
        allowed[module] = seen
    return allowed


def module_folders(root):
    """[(folder relative to root, module)] of every module folder present."""
    folders = []
    for parent in ("include/pgff", "src"):
        base = root / parent
        if base.is_dir():
            for child in sorted(base.iterdir()):
                relative = child.relative_to(root).as_posix()
                if child.is_dir() and relative not in ADAPTER_FOLDERS:
                    folders.append((relative, child.name))
    for relative, module in ADAPTER_FOLDERS.items():
        if (root / relative).is_dir():
            folders.append((relative, module))
    return folders


def includes(path):
    """(line number, included module) of each #include "pgff/<module>/..." of a file."""
    text = path.read_text(errors="replace")
    for number, line in enumerate(text.splitlines(), start=1):
        match = INCLUDE.match(line)
        if match:
            yield number, match.group(1)


def check(root, graph_path):
    """(violations, edges): messages, and {(module, included module): count} of the includes across modules."""
    graph = read_graph(graph_path)
    allowed = reachable(graph)
    table = graph_path.relative_to(root).as_posix() if graph_path.is_relative_to(root) else str(graph_path)
    violations, edges = [], {}
    for folder, module in module_folders(root):
        if module not in graph:
            violations.append(f"{folder}: module '{module}' has no rule in {table}; add one saying which "
                              f"modules it may use")
            continue
        rule = f"{module}: {' '.join(graph[module])}".rstrip()
        for path in sorted((root / folder).rglob("*")):
            if not path.is_file() or path.suffix not in SOURCE_SUFFIXES:
                continue
            for number, used in includes(path):
                if used == module:
                    continue
                edges[(module, used)] = edges.get((module, used), 0) + 1
                where = f"{path.relative_to(root).as_posix()}:{number}"
                if used not in graph:
                    violations.append(f"{where}: {module} -> {used}: module '{used}' has no rule in {table}")
                elif used not in allowed[module]:
                    may = " ".join(sorted(allowed[module])) or "nothing"
                    violations.append(f"{where}: {module} -> {used} is not allowed by {table} (rule '{rule}'; "
                                      f"{module} may use: {may})")
    return violations, edges


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = pathlib.Path(__file__).resolve()
    parser.add_argument("--root", type=pathlib.Path, default=here.parents[2], help="the repository")
    parser.add_argument("--graph", type=pathlib.Path, help="the table (default ROOT/cmake/module_graph.txt)")
    parser.add_argument("--edges", action="store_true", help="print the edges in use, with include counts")
    args = parser.parse_args(argv)
    root = args.root.resolve()
    graph_path = (args.graph or root / "cmake" / "module_graph.txt").resolve()
    try:
        violations, edges = check(root, graph_path)
    except (GraphError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    if args.edges:
        for (module, used), count in sorted(edges.items()):
            print(f"{module} -> {used} ({count})")
    for message in violations:
        print(message, file=sys.stderr)
    if violations:
        print(f"module graph: {len(violations)} include(s) against {graph_path}", file=sys.stderr)
        return 1
    print(f"module graph: {len(edges)} edges between modules, all allowed by {graph_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
