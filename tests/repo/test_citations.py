"""Citations of docs/ resolve and nothing points outside the repository (scripts/check_citations.py).

The checker is first shown to fail on a small repository made for the purpose, then run on SWAN.
"""
from repo_support import SOURCE_DIR, load, make_repo

citations = load("check_citations")


MATH = "# Doc\n## 1. Frames\n### 1.2 Body\n## 3. Wrist\n### 3.4 Command\nx = y   (D2)\n```\n## 7. in code\n```\n"


def test_citation_checker_finds_missing_sections_tags_documents_and_outside_pointers(tmp_path):
    repo = make_repo(str(tmp_path), {
        "docs/math.md": MATH,
        "README.md": "# top\n",
        "src/a.cpp": "// math.md §1.2 and math.md §3.4, D2 are fine; so is math.md §1–3.4\n"
                     "// math.md §3.5 is not\n"
                     "// math.md §3.4, D3 names a tag that is not there\n"
                     "// math.md §7 is a heading inside a code block only\n"
                     "// other.md §1 is not a document\n"
                     "// see ../shared/design/math.md\n"
                     "// README.md, docs/math.md and ../docs/math.md are files; DESIGN.md and docs/none.md are not\n",
    })
    found = sorted((p.split(":")[1], p.split(": ", 1)[1].split(",")[0]) for p in citations.check(repo))
    assert found == [
        ("2", "cites math.md §3.5"),
        ("3", "cites math.md equation (D3)"),
        ("4", "cites math.md §7"),
        ("5", "cites other.md"),
        ("5", "names other.md"),
        ("6", "names ../shared/design/math.md"),
        ("6", "points outside the repository: // see ../shared/design/math.md"),
        ("7", "names DESIGN.md"),
        ("7", "names docs/none.md"),
    ], found


def test_every_citation_in_swan_names_a_section_that_exists():
    problems = citations.check(SOURCE_DIR)
    assert problems == [], "\n".join(problems)
