#!/usr/bin/env python3
"""Checks that every citation of a project document names a place that exists, and that nothing in
the repository points outside it.

    scripts/check_citations.py [REPO]

A citation is `NAME.md §N`, optionally followed by more sections (`§3.5, §3.6`, `§6.2–6.4`) and
equation tags (`§3.4, D2`), anywhere in a file git tracks. `NAME.md` must be a file under docs/,
every section number N must be the number of one of its headings (`### 3.4 ...`), and every tag
must stand in it as `(D2)`. Any other document named (`NAME.md`, or a path to one) must be a file of
the repository: under docs/, at the top (README.md), or at the path given. A reference to the material the project was built from (outside the
repository) is reported too. Exit code 1 with one line per problem: file, line, what is wrong.
"""
import os
import re
import subprocess
import sys

# `§N`, then any run of `, §N`, `, N`, `–N` (range) or `, TAG` (equation tag such as D2).
CITATION = re.compile(r"([A-Za-z0-9_-]+)\.md\s*§\s*([0-9]+(?:\.[0-9]+)*)"
                      r"((?:\s*(?:[,–-]|and)\s*§?\s*(?:[0-9]+(?:\.[0-9]+)*|[A-Z][0-9]+)\b)*)")
FOLLOWER = re.compile(r"§?\s*([0-9]+(?:\.[0-9]+)*|[A-Z][0-9]+)\b")
HEADING = re.compile(r"^#+\s+([0-9]+(?:\.[0-9]+)*)\.?\s")
MENTION = re.compile(r"(?<![A-Za-z0-9_./-])((?:[A-Za-z0-9_.-]+/)*[A-Za-z0-9_-]+)\.md\b")
OUTSIDE = re.compile(r"\.\./shared|shared/(?:design|research|paper)|swan-paper\.txt")


def tracked_files(repo):
    out = subprocess.run(["git", "-C", repo, "ls-files"], capture_output=True, text=True, check=True)
    return [f for f in out.stdout.splitlines() if f]


def document_places(path):
    """Section numbers and equation tags of one document."""
    sections, text = set(), ""
    with open(path, encoding="utf-8") as f:
        in_code = False
        for line in f:
            text += line
            if line.startswith("```"):
                in_code = not in_code
            m = None if in_code else HEADING.match(line)
            if m:
                sections.add(m.group(1))
    tags = set(re.findall(r"\(([A-Z][0-9]+)\)", text))
    return sections, tags


def cited_places(first, rest):
    places = [first]
    for m in FOLLOWER.finditer(rest):
        places.append(m.group(1))
    return places


def check(repo):
    docs = os.path.join(repo, "docs")
    known = {}
    problems = []
    # The checker and its own tests hold wrong citations on purpose.
    own = (os.path.relpath(os.path.abspath(__file__), os.path.abspath(repo)), "tests/repo/")
    for rel in tracked_files(repo):
        path = os.path.join(repo, rel)
        if rel.startswith(own) or not os.path.isfile(path):
            continue
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.readlines()
        except (UnicodeDecodeError, OSError):
            continue
        for number, line in enumerate(lines, 1):
            if OUTSIDE.search(line):
                problems.append(f"{rel}:{number}: points outside the repository: {line.strip()}")
            for m in MENTION.finditer(line):
                name = m.group(1) + ".md"
                here = os.path.dirname(path)
                places = [os.path.join(repo, name), os.path.join(here, name)]
                if "/" not in name:
                    places.append(os.path.join(docs, name))
                if not any(os.path.isfile(p) for p in places):
                    problems.append(f"{rel}:{number}: names {name}, which is not a file of the repository")
            for m in CITATION.finditer(line):
                name = m.group(1) + ".md"
                target = os.path.join(docs, name)
                if not os.path.isfile(target):
                    problems.append(f"{rel}:{number}: cites {name}, which is not a file under docs/")
                    continue
                if name not in known:
                    known[name] = document_places(target)
                sections, tags = known[name]
                for place in cited_places(m.group(2), m.group(3)):
                    if place[0].isalpha():
                        if place not in tags:
                            problems.append(f"{rel}:{number}: cites {name} equation ({place}), "
                                            "which it does not have")
                    elif place not in sections:
                        problems.append(f"{rel}:{number}: cites {name} §{place}, which has no such section")
    return problems


def report(problems, fine, count_noun):
    """Prints the problems (or `fine`), returns the exit code of a repository check."""
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} {count_noun}")
        return 1
    print(fine)
    return 0


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    return report(check(repo), "every citation names a section that exists", "citation problem(s)")


if __name__ == "__main__":
    sys.exit(main())
