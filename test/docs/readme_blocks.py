"""The code blocks of a Markdown file (the README's dialect of CommonMark), with their lines.

A block is either fenced (``` or ~~~, with an optional language word) or indented (four spaces
or a tab, after a blank line or a heading, outside a fence). Both README tests read the blocks
through this module, so they agree on what a block is; every block must be claimed by one of
them (test_readme_commands.py fails on a block of a kind neither test runs).
"""

import re

FENCE = re.compile(r"^( {0,3})(`{3,}|~{3,})\s*([^\s`]*)")
SHELL_LANGUAGES = {"", "sh", "bash", "shell", "console"}
CPP_LANGUAGES = {"cpp", "c++", "cxx"}


class Block:
    """One code block: `kind` is "fenced" or "indented", `language` the fence's word ("" for an
    indented block), `first_line` the 1-based README line of its first code line, `lines` the
    code lines without the indentation."""

    def __init__(self, kind, language, first_line, lines):
        self.kind, self.language, self.first_line, self.lines = kind, language, first_line, lines

    def text(self):
        return "\n".join(self.lines) + "\n"

    def where(self, path="README.md"):
        return "%s:%d" % (path, self.first_line)


def read_blocks(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks = []
    i = 0
    prev_blank = True  # the file's start counts as a blank line
    while i < len(lines):
        line = lines[i]
        m = FENCE.match(line)
        if m:
            indent, fence, language = len(m.group(1)), m.group(2), m.group(3).lower()
            body, j = [], i + 1
            while j < len(lines):
                close = FENCE.match(lines[j])
                if close and close.group(2)[0] == fence[0] and len(close.group(2)) >= len(fence) \
                        and lines[j].strip() == close.group(2):
                    break
                body.append(lines[j][indent:] if lines[j][:indent].strip() == "" else lines[j])
                j += 1
            else:
                raise ValueError("%s:%d: the fenced block never closes" % (path, i + 1))
            blocks.append(Block("fenced", language, i + 2, body))
            i, prev_blank = j + 1, False
            continue
        if prev_blank and (line.startswith("    ") or line.startswith("\t")):
            body, j = [], i
            while j < len(lines) and (lines[j].startswith("    ") or lines[j].startswith("\t")
                                      or lines[j].strip() == ""):
                body.append(lines[j][4:] if lines[j].startswith("    ") else lines[j][1:])
                j += 1
            while body and body[-1].strip() == "":  # trailing blank lines are not code
                body.pop()
            blocks.append(Block("indented", "", i + 1, body))
            i, prev_blank = j, True
            continue
        prev_blank = line.strip() == "" or line.lstrip().startswith("#")
        i += 1
    return blocks
