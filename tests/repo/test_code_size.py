"""Size limits of the code: files within 500 lines and functions within 80, outside tests
(scripts/check_code_size.py). Each check is first shown to fail on a small repository made for the
purpose, then run on SWAN. SWAN_BUILD_DIR (set by CTest) is the build tree whose compile commands
clang-tidy reads; without it the C++ function sizes are not checked.
"""
import os

import pytest

from repo_support import SOURCE_DIR, load, make_repo

code_size = load("check_code_size")


def test_size_checker_finds_long_files_and_long_python_functions(tmp_path):
    long_function = "def f():\n" + "    x = 1\n" * 80 + "\n\ndef g():\n" + "    x = 1\n" * 79
    repo = make_repo(str(tmp_path), {
        "python/m.py": long_function,
        "src/big.hpp": "int x;\n" * 501,
        "src/ok.hpp": "int x;\n" * 500,
        "tests/big_test.py": "x = 1\n" * 900,
    })
    files = code_size.sources(repo)
    problems = code_size.long_files(repo, files) + code_size.long_python_functions(repo, files)
    assert problems == ["src/big.hpp: 501 lines (limit 500)",
                        "python/m.py:1: function f has 81 lines (limit 80)"], problems


def test_swan_sources_are_within_the_file_and_python_function_limits():
    files = code_size.sources(SOURCE_DIR)
    problems = code_size.long_files(SOURCE_DIR, files) + code_size.long_python_functions(SOURCE_DIR, files)
    assert problems == [], "\n".join(problems)


@pytest.mark.skipif(not os.environ.get("SWAN_BUILD_DIR"), reason="SWAN_BUILD_DIR not set")
def test_swan_cpp_functions_are_within_the_limit():
    files = code_size.sources(SOURCE_DIR)
    problems = code_size.long_cpp_functions(SOURCE_DIR, files, os.environ["SWAN_BUILD_DIR"], os.cpu_count() or 1)
    assert problems == [], "\n".join(problems)


@pytest.mark.skipif(code_size.shutil.which("clang-tidy") is None, reason="clang-tidy not installed")
def test_size_checker_finds_long_cpp_functions(tmp_path):
    body = "  ++x;\n"
    repo = make_repo(str(tmp_path), {
        "src/f.cpp": "int Long(int x) {\n" + body * 79 + "  return x;\n}\n"
                     "int Short(int x) {\n" + body * 77 + "  return x;\n}\n",
    })
    unit = os.path.join(repo, "src", "f.cpp")
    with open(os.path.join(repo, "compile_commands.json"), "w") as f:
        f.write('[{"directory": "%s", "command": "c++ -std=c++20 -c %s", "file": "%s"}]' % (repo, unit, unit))
    problems = code_size.long_cpp_functions(repo, ["src/f.cpp"], repo, 1)
    assert problems == ["src/f.cpp:1: function Long has 81 lines (limit 80)"], problems


@pytest.mark.skipif(code_size.shutil.which("clang-tidy") is None, reason="clang-tidy not installed")
def test_a_long_visit_table_is_not_counted_but_a_long_function_beside_it_is(tmp_path):
    repo = make_repo(str(tmp_path), {
        "src/p.cpp": "struct P { int a; template <class V> void Visit(V& v) {\n" + "  v(a);\n" * 90 + "} };\n"
                     "int Long(int x) {\n" + "  ++x;\n" * 79 + "  return x;\n}\n"
                     "void Use() { struct V { void operator()(int) {} } v; P p; p.Visit(v); }\n",
    })
    unit = os.path.join(repo, "src", "p.cpp")
    with open(os.path.join(repo, "compile_commands.json"), "w") as f:
        f.write('[{"directory": "%s", "command": "c++ -std=c++20 -c %s", "file": "%s"}]' % (repo, unit, unit))
    problems = code_size.long_cpp_functions(repo, ["src/p.cpp"], repo, 1)
    assert problems == ["src/p.cpp:93: function Long has 81 lines (limit 80)"], problems
