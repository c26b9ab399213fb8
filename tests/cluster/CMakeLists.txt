# Cluster tests (CTest label `cluster`; scripts/test.sh runs them in a phase of
# their own): a real single-node Slurm cluster running a library build as a
# job array with a killed and requeued task; and the files no cluster here
# runs (Kubernetes manifests against the API schemas, the Dockerfile, the
# sbatch script). Both fail, naming the reason, when their tools are missing;
# they never skip.
add_test(NAME cluster.slurm_array
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/cluster/slurm_test.sh $<TARGET_FILE:btftile>)
add_test(NAME cluster.files
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/cluster/check_cluster_files.sh ${CMAKE_BINARY_DIR})
set_tests_properties(cluster.slurm_array cluster.files PROPERTIES LABELS cluster TIMEOUT 300)
set_tests_properties(cluster.slurm_array PROPERTIES RUN_SERIAL TRUE)
