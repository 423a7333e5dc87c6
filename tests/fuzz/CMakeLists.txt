# libFuzzer target for the scene loader (configure with -DSIGHTLINE_FUZZ=ON and clang; see the
# Makefile's `fuzz`). The top level already compiles every target of ours with
# -fsanitize=fuzzer-no-link,address,undefined in this mode; the fuzz target adds libFuzzer's main.
add_executable(fuzz_scene_loader FuzzSceneLoader.cpp)
target_link_libraries(fuzz_scene_loader PRIVATE sightline::core sightline_warnings)
target_link_options(fuzz_scene_loader PRIVATE -fsanitize=fuzzer)
