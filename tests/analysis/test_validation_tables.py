#!/usr/bin/env python3
"""docs/VALIDATION.md's generated tables agree with their committed fit.json (issue 23 item 8),
and the check fails when either side is changed."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "docs", "validation", "tables.py")
DOC = os.path.join(ROOT, "docs", "VALIDATION.md")


def check(doc):
    return subprocess.run([sys.executable, SCRIPT, "--check", "--doc", doc], capture_output=True, text=True)


class ValidationTables(unittest.TestCase):
    def copy(self):
        d = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, d)
        shutil.copy(DOC, os.path.join(d, "VALIDATION.md"))
        shutil.copytree(os.path.join(ROOT, "docs", "validation"), os.path.join(d, "validation"))
        return d

    def test_committed_tables_match_their_fit_json(self):
        r = check(DOC)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_an_edited_table_fails(self):
        d = self.copy()
        p = os.path.join(d, "VALIDATION.md")
        text = open(p).read()
        self.assertIn("| phi_C | 0 | 0.843 | ", text)
        open(p, "w").write(text.replace("| phi_C | 0 | 0.843 | ", "| phi_C | 0 | 0.843 | 9", 1))
        self.assertEqual(check(p).returncode, 1)

    def test_a_changed_fit_json_fails(self):
        d = self.copy()
        f = os.path.join(d, "validation", "mini", "fit.json")
        j = json.load(open(f))
        j["lambda"]["value"] += 0.5
        json.dump(j, open(f, "w"))
        self.assertEqual(check(os.path.join(d, "VALIDATION.md")).returncode, 1)


if __name__ == "__main__":
    unittest.main()
