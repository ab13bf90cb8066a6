#!/usr/bin/env python3
"""docs.readme_commands: runs the command lines of README.md's shell blocks, for real.

Every fenced shell block (```, ```sh, ```bash, ```shell, ```console) and every indented block of
README.md is read (readme_blocks.py); each command line in it (a line, or several joined by a
trailing backslash or an open quote; `# ...` comments dropped) is run in README order in one
scratch folder (--work, wiped first), so that a line can read what an earlier one wrote (the
scene of `skyplan plan --save scene.json`, planbench's city25.log). A line fails the test when it
exits non-zero, so an option a tool does not know fails it (the tools exit 2 on a usage error),
and when one of its --options is not spelled out in the tool's `--help` (the tools also take an
unambiguous abbreviation, which a README should not teach).

What a line becomes:
- Optional parts `[...]`: the line runs without any of them, then with all of them (the first
  alternative of each `a|b`), then once more for every other alternative; identical command
  lines run once.
- Placeholders (placeholder() below): N, S, DIR, R, X Y Z, FILE.cfg, FILE.map, a,b, ... become a
  value that makes sense for the option they follow; an upper-case word that looks like a
  placeholder but is not in the table fails the test.
- Paths: build/... is the build folder, apps/, scripts/, data/ the source folder's; bare
  `skyplan`, `planbench`, `planviz` (the installed names) are the build's and source's tools.
  Output paths (out/, figs, docs/images/...) stay relative to the scratch folder.
- Budgets (Runner.budget below): the lines that take minutes run short, and say so in the output:
  planbench on a config: --runs 1 --time-limit 1 (x --slow-factor); planbench --paper: --runs 1;
  skyplan_search_bench: --repeats 1 --no-city1k; skyplan_suite_bench: one seed, one query, one
  density. A value the README gives for such an option is replaced, a missing one appended.
- scripts/*.sh (run.sh, test.sh: they install Debian packages and take minutes to half an hour)
  are not run: they must exist, be executable and parse (`bash -n`).
- External tools (ompl_benchmark_statistics, sqlite3) run when they are installed; when one is
  absent its lines are skipped and the output says so, and so are the later external lines of
  the same block (sqlite3 reads the database ompl_benchmark_statistics writes).
- planviz runs under --python (a python3 with matplotlib; the README's direct call uses the
  first python3 on PATH).
A block of another language fails the test unless it is C++ (built and run by docs.readme_cpp)
or plain text (```text: not code).
"""

import argparse
import os
import re
import shlex
import shutil
import stat
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readme_blocks import CPP_LANGUAGES, SHELL_LANGUAGES, read_blocks  # noqa: E402

TEXT_LANGUAGES = {"text", "output"}
EXTERNAL_TOOLS = {"ompl_benchmark_statistics", "sqlite3"}
# A point of data/city25.cfg's map inside a building, 2 m from free space: `probe` shows a blocked
# cell and its nearest free point, `plan --start X Y Z --snap 2` moves it there.
POINT = ["12.5", "10.5", "1.5"]
PLACEHOLDER_WORD = re.compile(r"^[A-Z][A-Z0-9_]*(\.[A-Za-z0-9.]+)?(\.\.\.)?$")


def placeholder(tool, option, word):
    """The value(s) for a placeholder `word` following `option` in a line of `tool`, or None."""
    if word == "N":
        return {"--runs": ["1"], "--first": ["100"], "--seed": ["7"], "--repeats": ["1"]}.get(
            option, ["1"])
    if word == "S":  # a time limit: planbench's budget, a generous one for a single query
        return None if tool == "planbench" else ["10"]
    table = {
        "DIR": ["out"],
        "R": ["0.3"],
        "FILE.cfg": ["data/city25.cfg"],
        "FILE.cfg...": ["data/city05.cfg", "data/city25.cfg"],
        "FILE.map": ["test/docs/data/street.map"],  # a Moving AI 2D map with four problems
        "FILE.map.scen": ["test/docs/data/street.map.scen"],
        "a,b": ["improved_astar,astar"],
        "a,b,...": ["improved_astar,astar,rrtconnect"],
    }
    return table.get(word)


class Failure(Exception):
    pass


# ---- optional parts and alternatives -------------------------------------------------------

def quote_mask(text):
    """text with every character inside quotes replaced by 'x' (same length)."""
    out, quote = [], None
    for ch in text:
        if quote:
            out.append("x" if ch != quote else ch)
            if ch == quote:
                quote = None
        else:
            if ch in "'\"":
                quote = ch
            out.append(ch)
    return "".join(out)


def strip_comment(text):
    masked = quote_mask(text)
    m = re.search(r"(^|\s)#", masked)
    return text[:m.start()].rstrip() if m else text.rstrip()


def variants(text):
    """[(label, command text)]: without the optional parts, with all of them, and with each other
    alternative of an `a|b` word; duplicates dropped."""
    masked = quote_mask(text)
    groups, depth, start = [], 0, None
    for i, ch in enumerate(masked):
        if ch == "[":
            if depth:
                raise Failure("nested optional parts are not supported: %s" % text)
            depth, start = 1, i
        elif ch == "]":
            if not depth:
                raise Failure("unbalanced ']': %s" % text)
            depth = 0
            groups.append((start, i))
    if depth:
        raise Failure("unbalanced '[': %s" % text)
    if re.search(r"(^|\s)\|(\s|$)", masked):
        raise Failure("pipes are not supported (write one command a line): %s" % text)
    alts = [(m.start(), m.end(), text[m.start():m.end()].split("|"))
            for m in re.finditer(r"[^\s\[\]|]+(?:\|[^\s\[\]|]+)+", masked)]

    def build(included, choice):
        out, i = [], 0
        while i < len(text):
            g = next((g for g in groups if g[0] == i), None)
            if g is not None:
                if g not in included:
                    i = g[1] + 1
                else:
                    i += 1  # drop '['
                continue
            if any(g[1] == i for g in groups):
                i += 1  # drop ']'
                continue
            a = next((k for k, a in enumerate(alts) if a[0] == i), None)
            if a is not None:
                out.append(alts[a][2][choice.get(a, 0)])
                i = alts[a][1]
                continue
            out.append(text[i])
            i += 1
        return re.sub(r"[ \t]+", " ", "".join(out)).strip()

    result = [("as written" if not groups else "without the optional parts", build(set(), {}))]
    if groups:
        result.append(("with every optional part", build(set(groups), {})))
    for k, (_, _, choices) in enumerate(alts):
        for c in range(1, len(choices)):
            result.append(("with %s instead of %s" % (choices[c], choices[0]),
                           build(set(groups), {k: c})))
    seen, unique = set(), []
    for label, cmd in result:
        if cmd not in seen:
            seen.add(cmd)
            unique.append((label, cmd))
    return unique


def command_lines(block):
    """[(README line, text)] of a shell block: continuation lines joined, comments dropped."""
    out, pending, first = [], "", None
    for offset, line in enumerate(block.lines):
        if not pending and (not line.strip() or line.lstrip().startswith("#")):
            continue
        if not pending:
            first = block.first_line + offset
        pending = pending + "\n" + line if pending else line
        if pending.endswith("\\"):
            pending = pending[:-1]
            continue
        try:
            shlex.split(pending, comments=True)
        except ValueError:  # an open quote: the command goes on on the next line
            continue
        out.append((first, strip_comment(pending)))
        pending = ""
    if pending:
        raise Failure("README.md:%d: the command never ends (open quote or trailing '\\')" % first)
    return out


# ---- from a README line to a command -------------------------------------------------------

def set_option(tokens, option, value, notes):
    """Gives `option` the value (replacing the README's, or appended); a flag when value is None."""
    if option in tokens:
        if value is None:
            return
        i = tokens.index(option)
        if i + 1 < len(tokens) and tokens[i + 1] != value:
            notes.append("%s %s instead of %s" % (option, value, tokens[i + 1]))
            tokens[i + 1] = value
        return
    tokens.extend([option] if value is None else [option, value])
    notes.append(option if value is None else "%s %s" % (option, value))


class Runner:
    def __init__(self, args):
        self.a = args
        self.failures = []
        self.ran = self.skipped = self.parsed = 0
        self.block_skipped = False  # an external line of the current block was skipped
        self.done = {}  # command line -> README line where it first ran
        self.help = {}  # (tool, subcommand) -> the options its --help lists

    def tool(self, word):
        """(kind, argv prefix) of a command's first word, or raises Failure."""
        src, bld = self.a.source, self.a.build
        m = re.match(r"^(?:\./)?build/(apps/.+)$", word)
        if m:
            path = os.path.join(bld, m.group(1))
            name = os.path.basename(path)
            kind = "planbench" if name == "planbench" else \
                "skyplan" if name == "skyplan" else "bench:" + name
            return kind, [path]
        if word in ("skyplan", "planbench"):
            sub = "skyplan/skyplan" if word == "skyplan" else "planbench/planbench"
            return word, [os.path.join(bld, "apps", sub)]
        if word in ("planviz", "apps/planviz/planviz", "./apps/planviz/planviz"):
            return "planviz", [self.a.python, os.path.join(src, "apps/planviz/planviz")]
        if re.match(r"^(?:\./)?scripts/[\w.-]+$", word):
            return "script", [os.path.join(src, re.sub(r"^\./", "", word))]
        if word in EXTERNAL_TOOLS:
            return "external", [word]
        raise Failure("'%s' is not a tool this test knows (a skyplan tool under build/, "
                      "apps/planviz/planviz, scripts/, or one of %s)" % (word, sorted(EXTERNAL_TOOLS)))

    def substitute(self, kind, tokens):
        out = []
        i = 0
        while i < len(tokens):
            t = tokens[i]
            option = out[-1] if out and out[-1].startswith("-") else None
            if t == "X" and tokens[i + 1:i + 3] == ["Y", "Z"]:
                out.extend(POINT)
                i += 3
                continue
            if PLACEHOLDER_WORD.match(t) or t in ("a,b", "a,b,..."):
                value = placeholder(kind, option, t)
                if value is None and t == "S" and kind == "planbench":
                    value = [self.time_limit()]  # the budget below
                if value is None:
                    raise Failure("'%s' looks like a placeholder and has no value in "
                                  "placeholder() (test/docs/test_readme_commands.py)" % t)
                out.extend(value)
            else:
                out.append(t)
            i += 1
        # Input paths of the source tree; outputs stay in the scratch folder.
        for k, t in enumerate(out):
            if re.match(r"^(data|test/docs/data)/", t) and \
                    os.path.exists(os.path.join(self.a.source, t)):
                out[k] = os.path.join(self.a.source, t)
        return out

    def check_options(self, kind, prefix, args):
        """Every --option of the line must be spelled as the tool's help spells it (the tools
        would also take an unambiguous abbreviation, which a README should not teach)."""
        sub = []
        if kind in ("skyplan", "planviz"):
            sub = [t for t in args if not t.startswith("-")][:1]
        key = tuple(prefix + sub)
        if key not in self.help:
            r = subprocess.run(prefix + sub + ["--help"], cwd=self.a.work, capture_output=True,
                               text=True, timeout=60,
                               env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
            text = r.stdout + r.stderr
            self.help[key] = set(re.findall(r"(?<![\w-])--[A-Za-z0-9][\w-]*", text))
            if not self.help[key]:
                raise Failure("%s --help lists no options" % shlex.join(prefix + sub))
        for t in args:
            if t.startswith("--") and t.split("=", 1)[0] not in self.help[key]:
                raise Failure("%s is not an option of %s (its --help lists %s)" % (
                    t.split("=", 1)[0], shlex.join([os.path.basename(prefix[-1])] + sub),
                    " ".join(sorted(self.help[key]))))

    def time_limit(self):
        return "%g" % (1.0 * self.a.slow_factor)

    def budget(self, kind, args):
        """Short runs of the lines that take minutes; returns the notes to print."""
        notes = []
        if kind == "planbench" and "--list-planners" not in args and "--help" not in args:
            set_option(args, "--runs", "1", notes)
            if "--paper" not in args:
                set_option(args, "--time-limit", self.time_limit(), notes)
        elif kind == "bench:skyplan_search_bench":
            set_option(args, "--repeats", "1", notes)
            set_option(args, "--no-city1k", None, notes)
        elif kind == "bench:skyplan_suite_bench":
            set_option(args, "--seeds", "1", notes)
            set_option(args, "--queries", "1", notes)
            set_option(args, "--densities", "0.25", notes)
        return notes

    def run_line(self, where, label, text):
        tokens = shlex.split(text, comments=True)
        env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
        while tokens and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", tokens[0]):
            k, v = tokens.pop(0).split("=", 1)
            env[k] = v
        if tokens and tokens[0] == "time":
            tokens.pop(0)
        if not tokens:
            return
        kind, prefix = self.tool(tokens[0])
        if kind == "script":
            path = prefix[0]
            if not os.path.isfile(path) or not os.stat(path).st_mode & stat.S_IXUSR:
                raise Failure("%s is not an executable file" % path)
            r = subprocess.run(["bash", "-n", path], capture_output=True, text=True)
            if r.returncode != 0:
                raise Failure("bash -n %s: %s" % (path, r.stderr.strip()))
            print("  parsed  %s (bash -n; not run: it installs packages and takes minutes)" %
                  tokens[0])
            self.parsed += 1
            return
        if kind == "external" and (shutil.which(tokens[0]) is None or
                                   tokens[0] in self.a.absent):
            print("  SKIP    '%s' is not installed" % tokens[0])
            self.skipped += 1
            self.block_skipped = True
            return
        if kind == "external" and self.block_skipped:
            print("  SKIP    an earlier line of this block was skipped (it reads what that wrote)")
            self.skipped += 1
            return
        if kind != "external" and not os.path.exists(prefix[-1]):
            raise Failure("%s does not exist (build every target first)" % prefix[-1])
        args = self.substitute(kind, tokens[1:])
        if kind != "external":
            self.check_options(kind, prefix, args)
        notes = self.budget(kind, args)
        cmd = prefix + args
        key = "\0".join(cmd)
        if key in self.done:
            print("  same    as %s: %s" % (self.done[key], shlex.join(cmd)))
            return
        self.done[key] = where
        t0 = time.monotonic()
        try:
            r = subprocess.run(cmd, cwd=self.a.work, env=env, capture_output=True, text=True,
                               timeout=self.a.timeout)
        except subprocess.TimeoutExpired:
            raise Failure("timed out after %g s: %s" % (self.a.timeout, shlex.join(cmd)))
        dt = time.monotonic() - t0
        budget = " (budget: %s)" % ", ".join(notes) if notes else ""
        if r.returncode != 0:
            tail = "\n".join((r.stdout + r.stderr).strip().split("\n")[-25:])
            raise Failure("exit %d after %.1f s%s: %s\n%s" % (r.returncode, dt, budget,
                                                              shlex.join(cmd), tail))
        print("  ok      %5.1f s  %s%s" % (dt, shlex.join(cmd), budget))
        self.ran += 1

    def check(self):
        blocks = read_blocks(self.a.readme)
        for b in blocks:
            where = b.where()
            if b.language in CPP_LANGUAGES:
                print("%s: C++ block (built and run by docs.readme_cpp)" % where)
                continue
            if b.language in TEXT_LANGUAGES:
                print("%s: %s block, not code" % (where, b.language))
                continue
            if b.language not in SHELL_LANGUAGES:
                self.failures.append("%s: a ```%s block, which no README test runs" %
                                     (where, b.language))
                continue
            print("%s: %s shell block" % (where, b.kind))
            self.block_skipped = False
            try:
                lines = command_lines(b)
            except Failure as e:
                self.failures.append(str(e))
                continue
            for line, text in lines:
                try:
                    vs = variants(text)
                except Failure as e:
                    self.failures.append("README.md:%d: %s" % (line, e))
                    continue
                for label, cmd in vs:
                    print(" README.md:%d, %s: %s" % (line, label, cmd))
                    try:
                        self.run_line("README.md:%d" % line, label, cmd)
                    except Failure as e:
                        print("  FAILED  %s" % e)
                        self.failures.append("README.md:%d (%s): %s" % (line, label, e))
        print("\n%d command lines run, %d scripts parsed, %d skipped (tool absent), %d failed" %
              (self.ran, self.parsed, self.skipped, len(self.failures)))
        for f in self.failures:
            print("FAILED: " + f)
        return 1 if self.failures else 0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--readme", required=True)
    p.add_argument("--source", required=True, help="the source folder (data/, apps/, scripts/)")
    p.add_argument("--build", required=True, help="the build folder (apps/...)")
    p.add_argument("--work", required=True, help="scratch folder, wiped first")
    p.add_argument("--python", default=sys.executable, help="python3 for planviz")
    p.add_argument("--slow-factor", type=float, default=1.0,
                   help="scales planbench's time budget (sanitizer builds)")
    p.add_argument("--timeout", type=float, default=300.0, help="seconds per command")
    p.add_argument("--absent", action="append", default=[],
                   help="treat this external tool as not installed (to check the skip path)")
    a = p.parse_args()
    a.source, a.build, a.work = (os.path.abspath(x) for x in (a.source, a.build, a.work))
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    return Runner(a).check()


if __name__ == "__main__":
    sys.exit(main())
