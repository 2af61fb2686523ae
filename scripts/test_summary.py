#!/usr/bin/env python3
"""Summarises ctest's JUnit file: totals, and how many tests ran on OpenCL vs the fallback.

A test runs on OpenCL when its suite name says so (e.g. BoxFilterOpenCL.*): those use a strict
OpenCL runtime that cannot fall back. Every other test runs on the CPU fallback (or needs no
backend). With --profile NAME (the kernel configuration the run used, UAV_OPENCL_PROFILE) it
also prints "opencl tests, NAME profile: N passed, F failed". Exits non-zero when a test failed
or no test ran.
"""
import sys
import xml.etree.ElementTree as ET


def main(path, profile=None):
    root = ET.parse(path).getroot()
    cases = root.iter("testcase")
    passed = failed = skipped = 0
    on_opencl = on_fallback = opencl_failed = 0
    for c in cases:
        name = c.get("name", "")
        status = c.get("status", "")
        if c.find("failure") is not None or status == "fail":
            failed += 1
            opencl_failed += "OpenCL" in name.split(".")[0]
            continue
        if c.find("skipped") is not None or status in ("notrun", "disabled", "skipped"):
            skipped += 1
            continue
        passed += 1
        if "OpenCL" in name.split(".")[0]:
            on_opencl += 1
        else:
            on_fallback += 1
    print(f"backends: {on_opencl} passed tests ran on OpenCL, {on_fallback} on the CPU fallback")
    print(f"{passed} passed, {failed} failed, {skipped} skipped")
    if profile:
        print(f"opencl tests, {profile} profile: {on_opencl} passed, {opencl_failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    args = sys.argv[1:]
    profile = None
    if len(args) >= 2 and args[0] == "--profile":
        profile, args = args[1], args[2:]
    sys.exit(main(args[0] if args else "build/ctest-results.xml", profile))
