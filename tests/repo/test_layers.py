"""No include crosses a layer the wrong way (scripts/check_layers.py): the checker is first shown
to see crossings in a small made-up tree, then run on SWAN."""
from repo_support import SOURCE_DIR, load, make_repo

layers = load("check_layers")


def test_crossings_against_the_link_graph_and_the_vehicle_side_rule_are_seen(tmp_path):
    repo = make_repo(str(tmp_path), {
        "src/common/CMakeLists.txt": "swan_add_library(common\n  SOURCES a.cpp\n  PUBLIC_DEPS Eigen3::Eigen)\n",
        "src/plant/CMakeLists.txt": "swan_add_library(plant SOURCES p.cpp PUBLIC_DEPS swan::common)\n",
        "src/control/CMakeLists.txt": "swan_add_library(control SOURCES c.cpp PUBLIC_DEPS swan::plant)\n",
        "src/common/a.cpp": '#include "swan/plant/p.hpp"\n',
        "src/plant/p.cpp": '#include "swan/common/a.hpp"\n  #include "swan/plant/p.hpp"\n',
        "include/swan/control/c.hpp": '#include "swan/common/a.hpp"\n#include "swan/plant/p.hpp"\n',
    })
    problems = layers.check(repo)
    assert len(problems) == 2, problems
    assert problems[0].startswith("src/common/a.cpp:1: layer common includes swan/plant/")
    assert problems[1].startswith("include/swan/control/c.hpp:2: layer control includes swan/plant/")


def test_no_include_of_swan_crosses_a_layer_the_wrong_way():
    problems = layers.check(SOURCE_DIR)
    assert problems == [], "\n".join(problems)
