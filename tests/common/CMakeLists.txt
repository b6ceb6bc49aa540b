# common tests: the header-only pieces every library shares.
le_add_test_suite(common_tests LABEL fast SOURCES number_text_test.cpp LIBS common::common)
