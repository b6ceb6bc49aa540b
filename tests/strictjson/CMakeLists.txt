# tests/strictjson: the one strict JSON reader (the parse with its limits and duplicate keys, objects, typed values).
le_add_test_suite(strictjson_tests LABEL fast
  SOURCES parse_test.cpp reader_test.cpp
  LIBS strictjson::strictjson)
