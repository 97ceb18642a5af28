ppfc_add_test(test_path
  SOURCES test_path_geometry.cpp test_path_tracker.cpp test_path_csv.cpp
  LIBS ppfc::problems ppfc::testing)
