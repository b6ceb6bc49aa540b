# tests/cluster: the MPI library's pure parts (byte layouts, partitions); no MPI process is started.
le_add_test_suite(cluster_tests LABEL fast SOURCES wire_test.cpp partition_test.cpp LIBS cluster::cluster)

# The Slurm commands of docs/MPI.md on a one-node Slurm the test starts itself (munged, slurmctld, slurmd on private
# ports, no cgroups): scripts/evolve.sbatch under sbatch, srun -n 2 --mpi=pmix, scancel and --resume, each
# against evolve --threads 1. About 20 s; exit 77 (skipped, with the reason) where Slurm cannot start.
add_test(NAME Slurm.DocumentedCommandsGiveTheOneThreadFiles
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:evolve> ${CMAKE_CURRENT_BINARY_DIR}/scratch/slurm)
set_tests_properties(Slurm.DocumentedCommandsGiveTheOneThreadFiles PROPERTIES LABELS slurm TIMEOUT 240 SKIP_RETURN_CODE 77)
# docs/MPI.md shows scripts/evolve.sbatch verbatim (no Slurm needed).
add_test(NAME Slurm.DocsShowTheSbatchScriptVerbatim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh --check-docs)
set_tests_properties(Slurm.DocsShowTheSbatchScriptVerbatim PROPERTIES LABELS fast)
