#!/usr/bin/env python3
"""docs.readme_cpp: builds and runs every C++ block of README.md as the README says a user does.

At test time (never a copy made at configure time, so an edited README is what gets compiled)
each ```cpp block is written to its own CMake project under --work, preceded by a #line
directive so that compiler errors name README.md's lines. skyplan is installed from --build into
a prefix there (`cmake --install`), and each project does what the README's text says:
`find_package(skyplan CONFIG REQUIRED)` and `target_link_libraries(app skyplan::skyplan)`,
compiled with -Wall -Wextra -Werror. The program then runs in the source folder (the README's
commands run from the repository root) with no arguments, and the test fails unless it exits 0
and prints a path: at least two lines of exactly three numbers (x y z waypoints).
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readme_blocks import CPP_LANGUAGES, read_blocks  # noqa: E402

PROJECT = """cmake_minimum_required(VERSION 3.16)
project(readme_example LANGUAGES CXX)
find_package(skyplan CONFIG REQUIRED)
add_executable(readme_example main.cpp)
target_link_libraries(readme_example PRIVATE skyplan::skyplan)
target_compile_options(readme_example PRIVATE -Wall -Wextra -Werror)
"""
NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
WAYPOINT = re.compile(r"^\s*%s\s+%s\s+%s\s*$" % (NUMBER, NUMBER, NUMBER))


def run(cmd, **kw):
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    return r, time.monotonic() - t0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--readme", required=True)
    p.add_argument("--source", required=True, help="the folder the program runs in")
    p.add_argument("--build", required=True, help="skyplan's build folder (installed from)")
    p.add_argument("--work", required=True, help="scratch folder, wiped first")
    p.add_argument("--cmake", default="cmake")
    p.add_argument("--generator", default="Ninja")
    p.add_argument("--cxx", default="", help="the C++ compiler of skyplan's build")
    p.add_argument("--launcher", default="", help="CMAKE_CXX_COMPILER_LAUNCHER (ccache)")
    p.add_argument("--link-flags", default="", help="extra linker flags (sanitizer runtimes)")
    a = p.parse_args()
    readme, work = os.path.abspath(a.readme), os.path.abspath(a.work)

    blocks = [b for b in read_blocks(readme) if b.language in CPP_LANGUAGES]
    if not blocks:
        print("FAILED: README.md has no ```cpp block")
        return 1
    shutil.rmtree(work, ignore_errors=True)
    prefix = os.path.join(work, "prefix")
    r, dt = run([a.cmake, "--install", a.build, "--prefix", prefix])
    if r.returncode != 0:
        print("FAILED: cmake --install %s (build every target first)\n%s%s" %
              (a.build, r.stdout, r.stderr))
        return 1
    print("installed skyplan into %s (%.1f s)" % (prefix, dt))

    failures = []
    for n, b in enumerate(blocks):
        where = b.where()
        proj = os.path.join(work, "block%d" % n)
        os.makedirs(proj)
        with open(os.path.join(proj, "CMakeLists.txt"), "w") as f:
            f.write(PROJECT)
        with open(os.path.join(proj, "main.cpp"), "w") as f:
            f.write('#line %d "%s"\n' % (b.first_line, readme) + b.text())
        bdir = os.path.join(proj, "build")
        configure = [a.cmake, "-S", proj, "-B", bdir, "-G", a.generator,
                     "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_PREFIX_PATH=" + prefix]
        if a.cxx:
            configure.append("-DCMAKE_CXX_COMPILER=" + a.cxx)
        if a.launcher:
            configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=" + a.launcher)
        if a.link_flags:
            configure.append("-DCMAKE_EXE_LINKER_FLAGS=" + a.link_flags)
        steps = [("configure", configure), ("compile", [a.cmake, "--build", bdir])]
        ok = True
        for name, cmd in steps:
            r, dt = run(cmd)
            if r.returncode != 0:
                failures.append("%s: the block does not %s:\n%s%s" % (where, name, r.stdout,
                                                                      r.stderr))
                ok = False
                break
            print("%s: %s ok (%.1f s)" % (where, name, dt))
        if not ok:
            continue
        exe = os.path.join(bdir, "readme_example")
        r, dt = run([exe], cwd=a.source, timeout=120)
        out = r.stdout.strip().split("\n") if r.stdout.strip() else []
        waypoints = [line for line in out if WAYPOINT.match(line)]
        print("%s: ran in %s: exit %d, %.1f s, %d waypoints" % (where, a.source, r.returncode, dt,
                                                               len(waypoints)))
        print("\n".join("    " + line for line in out))
        if r.returncode != 0:
            failures.append("%s: the program exits %d\n%s" % (where, r.returncode, r.stderr))
        elif len(waypoints) < 2:
            failures.append("%s: the program prints no path (no two 'x y z' lines)\n%s" %
                            (where, r.stdout + r.stderr))
    for f in failures:
        print("FAILED: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
