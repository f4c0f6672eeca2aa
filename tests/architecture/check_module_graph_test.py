#!/usr/bin/env python3
"""The module-graph checker on tiny trees: it passes a clean one and names the line of each wrong include."""

import pathlib
import subprocess
import sys
import tempfile
import unittest

CHECKER = pathlib.Path(__file__).resolve().parent / "check_module_graph.py"

GRAPH = """\
# a tiny core: common <- map <- odometry, and an adapter over it
common:
map: common   # the local map
odometry: map
loaders: odometry
"""

CLEAN = {
    "include/pgff/common/time.h": "#pragma once\n",
    "include/pgff/map/local_map.h": '#pragma once\n#include <vector>\n#include "pgff/common/time.h"\n',
    "src/map/local_map.cc": '#include "pgff/map/local_map.h"\n#include "voxel.h"\n',
    "src/map/voxel.h": "#pragma once\n",
    "include/pgff/odometry/lio.h": '#pragma once\n#include "pgff/map/local_map.h"\n',
    # transitive: odometry may use common through map
    "src/odometry/lio.cc": '#include "pgff/odometry/lio.h"\n#include "pgff/common/time.h"\n',
    "data_loaders/src/source.cc": '#include "pgff/odometry/lio.h"\n#include "pgff/loaders/source.h"\n',
    "data_loaders/include/pgff/loaders/source.h": "#pragma once\n",
    "src/CMakeLists.txt": "# not a module folder\n",
}


class CheckModuleGraphTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)
        self.write("cmake/module_graph.txt", GRAPH)
        for name, text in CLEAN.items():
            self.write(name, text)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        path = self.root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)

    def run_checker(self, *extra):
        result = subprocess.run([sys.executable, str(CHECKER), "--root", str(self.root), *extra],
                                capture_output=True, text=True, check=False)
        return result.returncode, result.stdout + result.stderr

    def test_clean_tree_passes(self):
        code, output = self.run_checker("--edges")
        self.assertEqual(code, 0, output)
        self.assertIn("odometry -> common (1)", output)
        self.assertIn("loaders -> odometry (1)", output)
        self.assertIn("4 edges between modules", output)

    def test_upward_include_fails_naming_file_line_edge_and_rule(self):
        self.write("include/pgff/map/local_map.h",
                   '#pragma once\n#include "pgff/common/time.h"\n#include "pgff/odometry/lio.h"\n')
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("include/pgff/map/local_map.h:3: map -> odometry is not allowed by "
                      "cmake/module_graph.txt (rule 'map: common'; map may use: common)", output)
        self.assertNotIn("local_map.h:2", output)  # the allowed include on line 2 is not reported
        self.assertIn("1 include(s) against", output)

    def test_core_including_an_adapter_fails(self):
        self.write("src/odometry/lio.cc", '#include "pgff/odometry/lio.h"\n#include <pgff/loaders/source.h>\n')
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("src/odometry/lio.cc:2: odometry -> loaders is not allowed", output)

    def test_module_folder_without_rule_fails(self):
        self.write("include/pgff/viewer3d/window.h", "#pragma once\n")
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("include/pgff/viewer3d: module 'viewer3d' has no rule in cmake/module_graph.txt", output)

    def test_include_of_module_without_rule_fails(self):
        self.write("src/map/extra.cc", '// x\n#include "pgff/results/layout.h"\n')
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("src/map/extra.cc:2: map -> results: module 'results' has no rule", output)

    def test_cycle_in_the_table_fails(self):
        self.write("cmake/module_graph.txt", GRAPH + "common: odometry\n")
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("a second rule for 'common'", output)
        self.write("cmake/module_graph.txt", GRAPH.replace("common:\n", "common: loaders\n"))
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("depends on itself (a cycle)", output)

    def test_malformed_rule_names_file_and_line(self):
        self.write("cmake/module_graph.txt", GRAPH + "viewer render\n")
        code, output = self.run_checker()
        self.assertEqual(code, 1, output)
        self.assertIn("module_graph.txt:6: expected '<module>: <modules...>', found 'viewer render'", output)


if __name__ == "__main__":
    unittest.main()
