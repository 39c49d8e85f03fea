#!/usr/bin/env python3
"""The docs stand on their own (ctest `docs_standalone`).

1. No file of the repository refers to a document outside it (the model and the
   interface are docs/protocol.md and docs/formats.md).
2. Every link between the docs resolves: markdown links `[text](target)` in any
   .md file, and every `docs/NAME.md` named in any text file.
3. Every repository path that a doc names (`core/deposition.cpp`,
   `geometry/cell_area.{h,cpp}`, ...) exists, so the docs follow renames.
4. docs/ARCHITECTURE.md reads in one breath: at least 8 headings, no paragraph,
   list item or table row over 250 words, no sentence over 60 words.

Usage: check_docs.py [SOURCE_DIR]. Prints one line per problem and exits 1 if any.
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
SKIP_DIRS = {".git", "out", "__pycache__", ".cache"}
TEXT_EXT = {".md", ".h", ".cpp", ".hpp", ".c", ".py", ".pyi", ".js", ".css", ".html", ".toml", ".txt", ".sh",
            ".cmake", ".in", ".ipynb", ".json", ".csv", ".yml", ".yaml", ".cfg", ".dict", ""}
# Built from pieces so that this file does not trip its own check.
OUTSIDE = [re.compile(p) for p in (r"\b" + "SPEC" + r"\b", r"\b" + "CONTRACT" + r"\b", r"\.\./" + "shared")]
TOP_DIRS = ("geometry", "core", "analysis", "plot", "viewer", "study", "apps", "python", "tests", "bench", "fuzz",
            "scripts", "data", "docs", "examples", "cmake")
PATH_RE = re.compile(r"(?<![\w./-])((?:%s)/[\w./{},+-]*[\w}])(?![<\w])" % "|".join(TOP_DIRS))
DOC_RE = re.compile(r"(?<![\w/.-])docs/[\w./-]+\.md")
LINK_RE = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")

problems = []


def files():
    for base, dirs, names in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("build"))
        for n in sorted(names):
            path = os.path.join(base, n)
            if os.path.splitext(n)[1] in TEXT_EXT:
                yield os.path.relpath(path, ROOT)


def read(rel):
    try:
        with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
            return f.read()
    except (UnicodeDecodeError, OSError):
        return None


def expand(path):
    """geometry/cell_area.{h,cpp} -> both names."""
    m = re.search(r"\{([^{}]*)\}", path)
    if not m:
        return [path]
    return [p for alt in m.group(1).split(",") for p in expand(path[: m.start()] + alt + path[m.end():])]


def exists(path):
    return os.path.exists(os.path.join(ROOT, path.rstrip("/")))


def check_outside(rel, text):
    for no, line in enumerate(text.splitlines(), 1):
        for p in OUTSIDE:
            if p.search(line):
                problems.append(f"{rel}:{no}: refers outside the repository: {line.strip()[:100]}")


def check_links(rel, text):
    here = os.path.dirname(rel)
    if rel.endswith(".md"):
        for no, line in enumerate(text.splitlines(), 1):
            for target in LINK_RE.findall(line):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue
                t = target.split("#")[0]
                if t and not exists(os.path.normpath(os.path.join(here, t))):
                    problems.append(f"{rel}:{no}: link to {target} does not resolve")
    for no, line in enumerate(text.splitlines(), 1):
        for d in DOC_RE.findall(line):
            if not exists(d):
                problems.append(f"{rel}:{no}: names {d}, which does not exist")


def check_paths(rel, text):
    fence = False
    for no, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            fence = not fence
            continue
        if fence:
            continue
        for p in PATH_RE.findall(line):
            p = p.rstrip(".,;:")
            # Only source files: `analysis/viewer.html` in a run folder is an output, not a path here.
            if "*" in p or not re.search(r"\.(h|cpp|py|pyi|sh|md|toml|js|cmake|ipynb|txt)}?$", p):
                continue
            for q in expand(p):
                if not exists(q):
                    problems.append(f"{rel}:{no}: names {q}, which does not exist")


def blocks(text):
    """Paragraphs, list items and table rows of markdown prose (code fences left out)."""
    out, cur, fence = [], [], False
    for no, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if s.startswith("```"):
            fence = not fence
            if cur:
                out.append(cur)
            cur = []
            continue
        if fence:
            continue
        starts_item = bool(re.match(r"([-*+]|\d+\.)\s", s)) or s.startswith("|") or s.startswith("#")
        if not s or starts_item:
            if cur:
                out.append(cur)
            cur = []
        if s:
            cur.append((no, s))
        if s.startswith("|") or s.startswith("#"):
            out.append(cur)
            cur = []
    if cur:
        out.append(cur)
    return [b for b in out if b]


def check_architecture():
    rel = "docs/ARCHITECTURE.md"
    text = read(rel)
    if text is None:
        problems.append(f"{rel}: missing")
        return
    headings = [l for l in text.splitlines() if re.match(r"#{1,6} ", l)]
    if len(headings) < 9:  # the title and at least 8 sections
        problems.append(f"{rel}: {len(headings) - 1} section headings, at least 8 wanted")
    for b in blocks(text):
        words = " ".join(s for _, s in b)
        if words.startswith("#") or re.fullmatch(r"\|[-| :]*\|", words):
            continue
        n = len(words.split())
        if n > 250:
            problems.append(f"{rel}:{b[0][0]}: a paragraph of {n} words (at most 250)")
        prose = re.sub(r"`[^`]*`", "X", words)
        for sentence in re.split(r"(?<=[.!?:;])\s+(?=[A-Z`(*])", prose):
            if len(sentence.split()) > 60:
                problems.append(f"{rel}:{b[0][0]}: a sentence of {len(sentence.split())} words (at most 60): "
                                f"{sentence[:60]}...")


for rel in files():
    if os.path.abspath(os.path.join(ROOT, rel)) == os.path.abspath(__file__):
        continue
    text = read(rel)
    if text is None:
        continue
    check_outside(rel, text)
    if rel.startswith("fuzz/"):
        continue
    check_links(rel, text)
    if rel.endswith(".md"):
        check_paths(rel, text)
check_architecture()

problems = list(dict.fromkeys(problems))
for p in problems:
    print(p)
print(f"check_docs: {len(problems)} problem(s)", file=sys.stderr)
sys.exit(1 if problems else 0)
