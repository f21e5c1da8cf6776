# Toolchain file: cross-compiling for 64-bit ARM Linux on a Debian x86-64 machine, with
# Debian's crossbuild-essential-arm64 (aarch64-linux-gnu-g++) and the arm64 library
# packages installed beside the amd64 ones through multiarch (dpkg --add-architecture
# arm64; libtbb-dev:arm64 ...), whose libraries and CMake packages live under
# /usr/lib/aarch64-linux-gnu. Header-only dependencies (GLM, nlohmann-json) are
# architecture-independent and found where they are. Test programs built with it run
# under qemu-user (CMAKE_CROSSCOMPILING_EMULATOR), so ctest works too.
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DFFRASTER_CORE_ONLY=ON
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Multiarch: search lib/aarch64-linux-gnu (and its cmake/ packages), never the amd64 ones.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
find_program(FFRASTER_QEMU_AARCH64 qemu-aarch64-static)
if(FFRASTER_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${FFRASTER_QEMU_AARCH64})
endif()
