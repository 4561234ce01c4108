# libFuzzer targets, one per mesh reader (SOFTCUT_BUILD_FUZZERS=ON with clang).
