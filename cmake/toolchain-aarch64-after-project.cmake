# Run after project() for the aarch64 cross-build (see toolchain-aarch64-linux-gnu.cmake).
foreach(lang C CXX)
  list(APPEND CMAKE_${lang}_IMPLICIT_INCLUDE_DIRECTORIES
       "${CMAKE_SYSROOT}/usr/include/aarch64-linux-gnu" "${CMAKE_SYSROOT}/usr/include")
endforeach()
