#!/usr/bin/env python3
"""scripts/check-structure on small trees made for each rule: it fails, naming what broke the
rule, on a folder cycle, a file over 400 lines and a function body over 60 lines, and passes at
the limits; the brace scan is not fooled by braces in comments, literals or directives, by
initialiser lists or by tables; the allowlist exempts exactly what it names.

usage: test_check_structure.py PATH/TO/check-structure
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SCRIPT = None


def body(lines):
    """A function body whose closing brace is `lines` lines below its opening one."""
    return "{\n" + "".join(f"  x += {k};\n" for k in range(lines - 1)) + "}\n"


class Tree:
    """A repository holding only rt/cell, in a unique temporary directory."""

    def __init__(self, files):
        self.root = tempfile.mkdtemp(prefix="rac-check-structure-")
        for rel, text in files.items():
            path = os.path.join(self.root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)

    def check(self, *extra):
        run = subprocess.run([sys.executable, SCRIPT, "--root", self.root, *extra],
                             capture_output=True, text=True, timeout=60)
        return run.returncode, run.stdout + run.stderr

    def path(self, rel):
        return os.path.join(self.root, rel)

    def remove(self):
        shutil.rmtree(self.root)


class CheckStructure(unittest.TestCase):
    def run_tree(self, files, *extra):
        tree = Tree(files)
        self.addCleanup(tree.remove)
        return tree.check(*extra)

    def assert_passes(self, files, *extra):
        rc, out = self.run_tree(files, *extra)
        self.assertEqual(rc, 0, out)
        self.assertIn("0 broken", out)
        return out

    def assert_fails(self, files, *expected, extra=()):
        rc, out = self.run_tree(files, *extra)
        self.assertEqual(rc, 1, out)
        for text in expected:
            self.assertIn(text, out)
        return out

    # (d) tests mirror the folders of rt/cell

    def test_tests_in_the_folders_of_rt_cell_pass(self):
        self.assert_passes({
            "rt/cell/safety/safety.hpp": "#pragma once\n",
            "tests/cell/CMakeLists.txt": "\n",
            "tests/cell/safety/test_safety.cpp": "\n",
        })

    def test_a_test_beside_the_folders_fails_naming_it(self):
        self.assert_fails({
            "rt/cell/safety/safety.hpp": "#pragma once\n",
            "tests/cell/test_safety.cpp": "\n",
        }, "BROKEN mirror rule: tests/cell/test_safety.cpp: not in a folder of rt/cell")

    def test_a_test_folder_rt_cell_does_not_have_fails_naming_it(self):
        self.assert_fails({
            "rt/cell/safety/safety.hpp": "#pragma once\n",
            "tests/cell/safty/test_safety.cpp": "\n",
        }, "BROKEN mirror rule: tests/cell/safty/test_safety.cpp: tests/cell/safty/ has no "
           "rt/cell/safty/ to mirror")

    # (a) folder cycles

    def test_an_acyclic_tree_passes(self):
        out = self.assert_passes({
            "rt/cell/low/a.hpp": "#pragma once\n",
            "rt/cell/mid/b.hpp": '#include "rt/cell/low/a.hpp"\n',
            "rt/cell/top/c.cpp": '#include "rt/cell/mid/b.hpp"\n#include "rt/cell/low/a.hpp"\n',
        })
        self.assertIn("3 folder edges", out)

    def test_a_two_folder_cycle_fails_naming_a_file_for_each_edge(self):
        self.assert_fails({
            "rt/cell/campaign/report.hpp": '#pragma once\n#include "rt/cell/controller/cell.hpp"\n',
            "rt/cell/controller/cell.hpp": '#pragma once\n\n#include "rt/cell/campaign/report.hpp"\n',
        }, "folder cycle campaign -> controller -> campaign",
           "campaign -> controller: rt/cell/campaign/report.hpp:2",
           "controller -> campaign: rt/cell/controller/cell.hpp:3")

    def test_a_three_folder_cycle_fails_naming_each_edge(self):
        self.assert_fails({
            "rt/cell/config/c.hpp": '#include "rt/cell/safety/s.hpp"\n',
            "rt/cell/safety/s.hpp": '#include "rt/cell/insertion/i.hpp"\n',
            "rt/cell/insertion/i.cpp": '#include "rt/cell/config/c.hpp"\n',
        }, "folder cycle config -> safety -> insertion -> config",
           "config -> safety: rt/cell/config/c.hpp:1",
           "safety -> insertion: rt/cell/safety/s.hpp:1",
           "insertion -> config: rt/cell/insertion/i.cpp:1")

    def test_the_files_directly_in_rt_cell_are_a_folder_of_the_graph(self):
        self.assert_fails({
            "rt/cell/doctor.cpp": '#include "rt/cell/app/x.hpp"\n',
            "rt/cell/app/x.hpp": '#include "rt/cell/doctor.hpp"\n',
        }, "folder cycle app -> rt/cell -> app")

    def test_includes_within_a_folder_and_outside_rt_cell_make_no_edge(self):
        out = self.assert_passes({
            "rt/cell/a/x.hpp": '#include "rt/cell/a/y.hpp"\n#include "rt/core/clock.hpp"\n'
                               '#include <rt/cell/b/z.hpp>\n',
            "rt/cell/b/z.hpp": '#include "rt/cell/b/w.hpp"\n',
        })
        self.assertIn("0 folder edges", out)

    # (b) file sizes

    def test_a_file_over_400_lines_fails_naming_it(self):
        self.assert_fails({"rt/cell/desk/www/desk.js": "x\n" * 401},
                          "rt/cell/desk/www/desk.js: 401 lines (limit 400)")

    def test_a_file_of_400_lines_passes(self):
        self.assert_passes({"rt/cell/desk/desk_server.cpp": "\n" * 400})

    # (c) function sizes

    def test_a_function_over_60_lines_fails_naming_file_line_and_function(self):
        self.assert_fails({"rt/cell/app/console.cpp": "namespace rac {\n\nvoid add_motion(int x) " + body(61) + "}\n"},
                          "rt/cell/app/console.cpp:3:add_motion: body of 61 lines (limit 60)")

    def test_a_function_of_60_lines_passes(self):
        self.assert_passes({"rt/cell/app/console.cpp": "void add_motion(int x) " + body(60)})

    def test_member_functions_are_named_with_their_class(self):
        source = ("namespace rac::cell {\nstd::optional<Pose> AlterMotionPort::move(const Pose& p) noexcept "
                  + body(70) + "RunCommand::~RunCommand() " + body(62) + "}\n")
        self.assert_fails({"rt/cell/controller/port.cpp": source},
                          "port.cpp:2:AlterMotionPort::move: body of 70 lines",
                          "port.cpp:73:RunCommand::~RunCommand: body of 62 lines")

    def test_braces_in_comments_literals_and_directives_do_not_count(self):
        source = (
            "#define OPEN {\n"
            "// a comment } {\n"
            "/* a block { comment\n } */\n"
            "void f(int x) {\n"
            '  const char* s = "}}}";\n'
            "  char c = '}';\n"
            '  auto r = R"json({"a": }})json";\n'
            "  int big = 1'000'000;\n"
            + "".join(f"  x += {k};\n" for k in range(62)) +
            "}\n")
        self.assert_fails({"rt/cell/a/f.cpp": source}, "f.cpp:5:f: body of 67 lines")

    def test_an_initialiser_list_with_braces_belongs_to_the_constructor(self):
        source = ("Desk::Desk(int port) : port_{port}, name_(\"x\"), feed_{Feed{1}, 2} "
                  + body(61))
        self.assert_fails({"rt/cell/desk/desk.cpp": source}, "desk.cpp:1:Desk::Desk: body of 61 lines")

    def test_functions_inside_classes_and_lambdas_at_namespace_scope_are_measured(self):
        source = ("namespace {\nclass Console {\n public:\n  int operator()(int x) const " + body(61)
                  + " private:\n  int x_{0};\n};\nconst auto kHandler = [](int x) " + body(64)
                  + ";\n}  // namespace\n")
        self.assert_fails({"rt/cell/app/c.cpp": source},
                          "c.cpp:4:operator(): body of 61 lines",
                          "c.cpp:69:kHandler (lambda): body of 64 lines")

    def test_tables_enums_and_class_bodies_are_no_functions(self):
        rows = "".join(f"    {{{k}, \"row {k}\"}},\n" for k in range(80))
        source = ("#include <array>\nnamespace rac {\nenum class Cause : int {\n"
                  + "".join(f"  k{k},\n" for k in range(70)) + "};\n"
                  "constexpr Row kRows[] = {\n" + rows + "};\n"
                  "struct Row {\n" + "".join(f"  int f{k} = 0;\n" for k in range(70)) + "};\n"
                  "template <class T> struct Box : Base<decltype(T())> {\n  T t{};\n};\n}\n")
        self.assert_passes({"rt/cell/safety/table.cpp": source})

    def test_a_big_function_in_a_header_fails_too(self):
        self.assert_fails({"rt/cell/a/x.hpp": "#pragma once\ninline int f(int x) noexcept " + body(65)},
                          "x.hpp:2:f: body of 65 lines")

    # the allowlist

    def allowlist(self, text):
        path = tempfile.mkstemp(prefix="rac-structure-allowlist-", suffix=".txt")[1]
        self.addCleanup(os.remove, path)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def broken_tree(self):
        return {
            "rt/cell/controller/cell.cpp": "x\n" * 401,
            "rt/cell/controller/big.cpp": "void f(int x) " + body(61),
            "rt/cell/campaign/r.hpp": '#include "rt/cell/controller/c.hpp"\n',
            "rt/cell/controller/c.hpp": '#include "rt/cell/campaign/r.hpp"\n',
        }

    def test_the_allowlist_exempts_what_it_names(self):
        allow = self.allowlist("# must be empty when #15 closes\nrt/cell/controller/*  # cell\n"
                               "cycle controller campaign\n")
        out = self.assert_passes(self.broken_tree(), "--allowlist", allow)
        self.assertIn("rt/cell/controller/cell.cpp: 401 lines", out)
        self.assertIn("allowed by", out)
        self.assertIn("3 allowed", out)

    def test_the_allowlist_exempts_nothing_else(self):
        tree = self.broken_tree()
        tree["rt/cell/app/big.cpp"] = "void g(int x) " + body(61)
        tree["rt/cell/app/a.hpp"] = '#include "rt/cell/campaign/r.hpp"\n'
        tree["rt/cell/campaign/s.hpp"] = '#include "rt/cell/app/a.hpp"\n'
        allow = self.allowlist("rt/cell/controller/*\ncycle controller campaign\n")
        out = self.assert_fails(tree, "BROKEN function rule: rt/cell/app/big.cpp:1:g",
                                "BROKEN cycle rule: folder cycle app -> campaign -> app",
                                extra=("--allowlist", allow))
        self.assertIn("2 broken", out)

    def test_an_entry_that_matches_nothing_is_reported(self):
        allow = self.allowlist("rt/cell/gone/*\n")
        out = self.assert_passes({"rt/cell/a/x.hpp": "\n"}, "--allowlist", allow)
        self.assertIn("matches nothing: remove it", out)

    def test_a_malformed_allowlist_is_refused_naming_the_line(self):
        allow = self.allowlist("cycle campaign\n")
        rc, out = self.run_tree({"rt/cell/a/x.hpp": "\n"}, "--allowlist", allow)
        self.assertEqual(rc, 2, out)
        self.assertIn(":1: `cycle` needs two folders or more", out)

    def test_a_root_without_rt_cell_is_refused(self):
        rc, out = self.run_tree({"README.md": "\n"})
        self.assertEqual(rc, 2, out)
        self.assertIn("no rt/cell under", out)


if __name__ == "__main__":
    SCRIPT = sys.argv.pop(1)
    unittest.main(verbosity=2)
