# libFuzzer targets (clang only; enabled with -DFFRASTER_BUILD_FUZZERS=ON, usually together
# with -DFFRASTER_SANITIZE=ON so the libraries are built with ASan and UBSan too):
#   scene_parser_fuzzer  parseScene on arbitrary bytes, plus the canonical round trip
#   render_fuzzer        the whole render of a parsed scene, clamped to 64 x 64
#   mesh_file_fuzzer     readMeshFile on a file of any format the tool reads (first byte: which)
#   texture_file_fuzzer  decodeTextureBytes (PNG, JPEG) on arbitrary bytes
# The seed corpus is fuzz/corpus/scene/ for the scene targets (plus reference/*.json and tests/conformance/*.json,
# which .ci/steps/30-fuzz.sh passes as extra seed directories); for mesh_file_fuzzer the step
# makes seeds of assimp-testmodels' files, for texture_file_fuzzer of their PNG and JPEG images. See docs/bad-input.md.
set(FFRASTER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
function(ffraster_add_fuzzer fuzzer library)
  add_executable(${fuzzer} ${fuzzer}.cpp)
  target_link_libraries(${fuzzer} PRIVATE ${library})
  target_compile_options(${fuzzer} PRIVATE ${FFRASTER_FUZZ_FLAGS})
  target_link_options(${fuzzer} PRIVATE ${FFRASTER_FUZZ_FLAGS})
  set_target_properties(${fuzzer} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()
ffraster_add_fuzzer(scene_parser_fuzzer ffraster_scene)
ffraster_add_fuzzer(render_fuzzer ffraster_scene)
ffraster_add_fuzzer(mesh_file_fuzzer ffraster_io)
ffraster_add_fuzzer(texture_file_fuzzer ffraster_io)
