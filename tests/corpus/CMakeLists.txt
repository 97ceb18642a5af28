# The bad-input corpus (docs/fuzzing.md): every case of manifest.json runs the ppfc
# program on a malformed or hostile file or command line and checks the refusal (exit
# status, message, nothing written). Big inputs are generated into work/ at test time.
if(TARGET ppfc_cli)
  ppfc_add_test(ppfc_corpus_tests SOURCES test_corpus.cpp LIBS nlohmann_json::nlohmann_json)
  add_dependencies(ppfc_corpus_tests ppfc_cli)
  target_compile_definitions(ppfc_corpus_tests PRIVATE
    PPFC_CLI="$<TARGET_FILE:ppfc_cli>"
    PPFC_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    PPFC_CORPUS_WORK="${CMAKE_CURRENT_BINARY_DIR}/work")
endif()
