# tests/cluster: the MPI library's pure parts (byte layouts, partitions); no MPI process is started.
le_add_test_suite(cluster_tests LABEL fast SOURCES wire_test.cpp partition_test.cpp LIBS cluster::cluster)
