# Scene loading: glTF 2.0 files -> SceneData (scene_data.h), through Debian's shared tinygltf
# (its implementation is compiled into the library: never define TINYGLTF_IMPLEMENTATION here).
add_library(mcrt_scene float_range.cpp gltf_loader.cpp gltf_accessors.cpp gltf_materials.cpp scene_folder.cpp)
target_link_libraries(mcrt_scene PUBLIC mcrt_util glm::glm PRIVATE TinyGLTF::TinyGLTF)

mcrt_add_test(gltf_loader_test gltf_loader_test.cpp float_range_test.cpp)
target_link_libraries(gltf_loader_test PRIVATE mcrt_scene)
mcrt_add_test(scene_folder_test scene_folder_test.cpp)
target_link_libraries(scene_folder_test PRIVATE mcrt_scene TinyGLTF::TinyGLTF)

# The committed scenes must be what scripts/generate_scenes.py writes, byte for byte.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME generated_scenes_match_generator
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/generate_scenes.py --check)
endif()

# libFuzzer harness: configure with clang, -DMCRT_FUZZ=ON -DMCRT_SANITIZE=ON (scripts/sanitize-and-fuzz.sh).
if(MCRT_FUZZ)
  mcrt_add_fuzzer(fuzz_gltf_loader fuzz_gltf_loader.cpp mcrt_scene)
endif()
