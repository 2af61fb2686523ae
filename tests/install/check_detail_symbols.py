#!/usr/bin/env python3
"""The installed libraries export no symbol of a detail namespace that only the tests use.

A symbol counts when an installed static library defines it (nm types T, D, B, R: weak inline
copies do not), it lies in a `*detail` namespace, the tests' objects reference it, and no object
of the installed libraries does (no relocation names it: neither another object nor its own).
Such a function is a test hook inside the shipped library; it belongs in the tests or in an
inline header. Usage: check_detail_symbols.py NM OBJDUMP TEST_OBJECT_DIR LIBRARY...
Prints the offending symbols and exits 1 when there are any."""
import re
import subprocess
import sys
from pathlib import Path

DEFINED = re.compile(r"^[0-9a-fA-F]+ [TDBR] (.*)$")
UNDEFINED = re.compile(r"^\s+U (.*)$")
RELOCATION = re.compile(r"^[0-9a-fA-F]+ R_\S+\s+(.*?)(?:[+-]0x[0-9a-fA-F]+)?$")
DETAIL = re.compile(r"(^|::)[A-Za-z_]*detail::")


def run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()


def main():
    nm, objdump, test_dir, libraries = sys.argv[1], sys.argv[2], Path(sys.argv[3]), sys.argv[4:]
    test_objects = sorted(str(p) for p in test_dir.rglob("*.o"))
    if not libraries or not test_objects:
        print(f"check_detail_symbols: {len(libraries)} libraries, {len(test_objects)} test "
              f"objects under {test_dir}: nothing to check")
        return 1
    defined, used_by_library, used_by_tests = set(), set(), set()
    for library in libraries:
        for line in run(nm, "-C", library):
            m = DEFINED.match(line)
            if m and DETAIL.search(m.group(1)):
                defined.add(m.group(1))
        for line in run(objdump, "-r", "-C", library):
            m = RELOCATION.match(line)
            if m:
                used_by_library.add(m.group(1))
    for obj in test_objects:
        for line in run(nm, "-C", "-u", obj):
            m = UNDEFINED.match(line)
            if m:
                used_by_tests.add(m.group(1))
    test_only = sorted(s for s in defined if s in used_by_tests and s not in used_by_library)
    for s in test_only:
        print(f"detail symbol only the tests use: {s}")
    print(f"check_detail_symbols: {len(libraries)} libraries, {len(defined)} detail symbols, "
          f"{len(defined & used_by_tests)} of them used by the tests, {len(test_only)} by the "
          f"tests only")
    return 1 if test_only else 0


if __name__ == "__main__":
    sys.exit(main())
