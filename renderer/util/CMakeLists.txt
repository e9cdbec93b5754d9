# Header-only helpers: InputError (bad input named by key path or file), JsonReader (typed,
# range-checked job reading), FNV-1a and SplitMix hashing, PCG32 (the film test's random
# numbers; samplers derive theirs from hashing). Every library links it for the shared include
# paths: renderer/ and the generated mcrt_version.h.
add_library(mcrt_util INTERFACE)
target_include_directories(mcrt_util INTERFACE ${PROJECT_SOURCE_DIR}/renderer ${PROJECT_BINARY_DIR}/renderer/generated)
target_link_libraries(mcrt_util INTERFACE glm::glm nlohmann_json::nlohmann_json)

mcrt_add_test(util_test printable_test.cpp json_depth_test.cpp)
target_link_libraries(util_test PRIVATE mcrt_util)
