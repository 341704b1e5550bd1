# Cross-build for the quadrotor's aarch64 board with Debian 12's cross toolchain
# (g++-aarch64-linux-gnu) against an arm64 Debian root used as the sysroot.
#
#   cmake -S . -B build-flight-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64-linux-gnu.cmake \
#         -DFSW_ARM64_SYSROOT=$PWD/build-arm64-sysroot -DFSW_FLIGHT=ON
#
# The sysroot is made by `make deps ARCH=arm64` (mmdebstrap, packages extracted only): the
# arm64 OpenCV development packages cannot be installed beside the amd64 ones through
# multiarch (libopencv-imgcodecs-dev:arm64 needs libgdal32:arm64, which is not Multi-Arch:
# same), so every arm64 library and header the build needs comes from that root, and the host's
# amd64 packages are never touched. See docs/operations.md, "The board build".
#
# Test executables run under qemu-user with the sysroot as its library root (-L), so ctest and
# every `add_test` on a target work on an x86-64 machine without binfmt_misc.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# try_compile projects re-read this file: hand the sysroot on to them, falling back to the
# environment (the Makefile exports FSW_ARM64_SYSROOT).
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES FSW_ARM64_SYSROOT)
if(NOT FSW_ARM64_SYSROOT AND DEFINED ENV{FSW_ARM64_SYSROOT})
  set(FSW_ARM64_SYSROOT "$ENV{FSW_ARM64_SYSROOT}")
endif()
if(NOT FSW_ARM64_SYSROOT OR NOT EXISTS "${FSW_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu")
  message(FATAL_ERROR "FSW_ARM64_SYSROOT='${FSW_ARM64_SYSROOT}' is not an arm64 Debian root "
                      "(make deps ARCH=arm64 creates build-arm64-sysroot)")
endif()
set(CMAKE_SYSROOT "${FSW_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${FSW_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (libgpiod, libsodium, toml++, CppUTest) reads the sysroot's .pc files only.
set(ENV{PKG_CONFIG_DIR} "")
set(ENV{PKG_CONFIG_LIBDIR}
    "${FSW_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${FSW_ARM64_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${FSW_ARM64_SYSROOT}")

find_program(FSW_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(FSW_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${FSW_QEMU_AARCH64};-L;${FSW_ARM64_SYSROOT}")
endif()

# CMake learns the compiler's own include directories by parsing `g++ -v`; under ccache with
# CCACHE_BASEDIR (source /work/ccache.env) those paths come back relative and are resolved
# wrongly, so the sysroot's /usr/include is not recognised as built in and gets added again as
# -isystem, ahead of the cross compiler's libc headers, which breaks <mutex>. Naming them after
# project() (CMAKE_PROJECT_INCLUDE) keeps them out of the command lines.
set(CMAKE_PROJECT_INCLUDE "${CMAKE_CURRENT_LIST_DIR}/toolchain-aarch64-after-project.cmake")
