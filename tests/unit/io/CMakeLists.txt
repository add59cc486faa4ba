# swan::io unit tests. They include the internal headers of src/io (the generic visitors), so they
# link yaml-cpp themselves (it is a PRIVATE dependency of swan::io).
swan_add_test(io_test
  SOURCES yaml_load_test.cpp yaml_write_test.cpp output_test.cpp
  LIBS swan::io yaml-cpp)
