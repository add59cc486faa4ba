# The navigation filter (docs/navigation.md): builds and runs without swan::plant and swan::sim.
swan_add_test(nav_test
  SOURCES nav_filter_test.cpp nav_consistency_test.cpp nav_params_test.cpp
  LIBS swan::nav)
# Update never allocates: its own executable, since the counter replaces the global operator new.
swan_add_test(nav_alloc_test SOURCES nav_alloc_test.cpp LIBS swan::nav)
