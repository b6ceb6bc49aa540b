# study: runs a study plan (conditions × grid, each a normal evolve job folder) side by side, resumable; thin over
# study:: (the plan reader and the job runner), which runs each job with the evolve binary.
add_executable(study_app main.cpp)
set_target_properties(study_app PROPERTIES OUTPUT_NAME study)
target_link_libraries(study_app PRIVATE study::study storage::storage cli::cli nlohmann_json::nlohmann_json)
le_set_warnings(study_app)
# Its jobs run evolve: built with it.
add_dependencies(study_app evolve)
