# Process variants (issue 8, docs/variants.md): the new cost terms and their
# derivatives, ocp.costs in scenario files, the contact-force controller, and the welding
# and polishing closed loops.
ppfc_add_test(ppfc_variant_tests
  SOURCES test_variant_terms.cpp test_variant_scenarios.cpp test_variant_runs.cpp
  LIBS ppfc::sim ppfc::control ppfc::problems ppfc::solvers ppfc::kinematics ppfc::testing)
