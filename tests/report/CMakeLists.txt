# tests/report: the report page's data and HTML (fast), and the page in headless Chromium (label "browser").
le_add_test_suite(report_tests LABEL fast
  SOURCES page_test.cpp comparison_test.cpp
  LIBS report::report
)
add_dependencies(report_tests report_app)
target_compile_definitions(report_tests PRIVATE
  REPORT_BIN="$<TARGET_FILE:report_app>"
  ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)

# Chromium from file://, about 20-30 s in all; not "fast" (it runs evolve jobs and a browser, nothing the
# sanitizers would look at). A missing chromium fails (scripts/install-deps.sh installs it).
add_executable(report_browser_tests browser_test.cpp)
target_link_libraries(report_browser_tests PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO GTest::gtest GTest::gtest_main)
target_include_directories(report_browser_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
le_set_warnings(report_browser_tests)
add_dependencies(report_browser_tests report_app evolve)
target_compile_definitions(report_browser_tests PRIVATE
  EVOLVE_BIN="$<TARGET_FILE:evolve>"
  REPORT_BIN="$<TARGET_FILE:report_app>"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)
gtest_discover_tests(report_browser_tests PROPERTIES LABELS browser TIMEOUT 120 DISCOVERY_TIMEOUT 60)
