# Sanitizer builds: FFRASTER_SANITIZE=ON compiles and links everything after this include
# with AddressSanitizer and UndefinedBehaviorSanitizer (plus float-cast-overflow), aborting on the first report
# (-fno-sanitize-recover=all). With FFRASTER_BUILD_FUZZERS=ON under clang, the libraries are
# also instrumented for libFuzzer's coverage (-fsanitize=fuzzer-no-link); the fuzz targets
# themselves add -fsanitize=fuzzer (fuzz/CMakeLists.txt). GCC and clang only.
option(FFRASTER_SANITIZE "Build with -fsanitize=address,undefined" OFF)

if(FFRASTER_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "FFRASTER_SANITIZE needs GCC or clang")
  endif()
  # float-cast-overflow (NaN or out-of-range float to int) is part of clang's "undefined"
  # but not of GCC's, so it is named explicitly.
  set(FFRASTER_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(${FFRASTER_SANITIZER_FLAGS})
  add_link_options(${FFRASTER_SANITIZER_FLAGS})
endif()

if(FFRASTER_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FFRASTER_BUILD_FUZZERS needs clang (libFuzzer); use -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
