# Install and export: the header, the library, ngrid.pc, and the CMake package
# (find_package(ngrid) -> ngrid::ngrid, with a version file). Included from the
# top-level CMakeLists.txt after the `ngrid` target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(NGRID_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ngrid)

install(TARGETS ngrid EXPORT ngridTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ngrid DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ngridTargets NAMESPACE ngrid:: FILE ngridTargets.cmake
        DESTINATION ${NGRID_CMAKE_DIR})

# A static libngrid needs OpenCL (and libm) at the consumer's link.
if(BUILD_SHARED_LIBS)
  set(NGRID_CONFIG_DEPENDENCIES "")
  set(NGRID_PC_CFLAGS "")
else()
  set(NGRID_CONFIG_DEPENDENCIES "find_dependency(OpenCL)")
  set(NGRID_PC_CFLAGS " -DNGRID_STATIC_DEFINE")
endif()

set(NGRID_CONFIG_IN ${CMAKE_CURRENT_BINARY_DIR}/ngridConfig.cmake.in)
file(WRITE ${NGRID_CONFIG_IN} [=[
# ngrid's CMake package: find_package(ngrid) gives the target ngrid::ngrid.
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
@NGRID_CONFIG_DEPENDENCIES@
include("${CMAKE_CURRENT_LIST_DIR}/ngridTargets.cmake")
check_required_components(ngrid)
]=])
configure_package_config_file(${NGRID_CONFIG_IN} ${CMAKE_CURRENT_BINARY_DIR}/ngridConfig.cmake
                              INSTALL_DESTINATION ${NGRID_CMAKE_DIR})
# The SONAME is libngrid.so.0 across 0.x: any 0.y satisfies a request for 0.x
# with y >= x.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ngridConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ngridConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ngridConfigVersion.cmake
        DESTINATION ${NGRID_CMAKE_DIR})

# ngrid.pc, relocatable: paths are relative to where the file lands, so
# `cmake --install build --prefix DIR` gives a working DIR/.../ngrid.pc.
set(NGRID_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(NGRID_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH NGRID_PC_UP /ngrid_root/${NGRID_PC_DIR} /ngrid_root)
  string(REGEX REPLACE "/$" "" NGRID_PC_UP "${NGRID_PC_UP}")
  set(NGRID_PC_PREFIX "\${pcfiledir}/${NGRID_PC_UP}")
endif()
set(NGRID_PC_LIBS_PRIVATE "-lOpenCL")
if(MATH_LIBRARY)
  string(APPEND NGRID_PC_LIBS_PRIVATE " -lm")
endif()
set(NGRID_PC_IN ${CMAKE_CURRENT_BINARY_DIR}/ngrid.pc.in)
file(WRITE ${NGRID_PC_IN} [=[
prefix=@NGRID_PC_PREFIX@
libdir=${prefix}/@CMAKE_INSTALL_LIBDIR@
includedir=${prefix}/@CMAKE_INSTALL_INCLUDEDIR@

Name: ngrid
Description: Real-time particle simulation on the neighborhood grid (C99 + OpenCL)
Version: @PROJECT_VERSION@
Libs: -L${libdir} -lngrid
Libs.private: @NGRID_PC_LIBS_PRIVATE@
Cflags: -I${includedir}@NGRID_PC_CFLAGS@
]=])
configure_file(${NGRID_PC_IN} ${CMAKE_CURRENT_BINARY_DIR}/ngrid.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ngrid.pc DESTINATION ${NGRID_PC_DIR})

# pip install . (scikit-build-core, pyproject.toml, which installs only the
# component "python"): the package tools/python/ngrid with libngrid beside its
# modules, where ngrid/_loader.py looks first. A wheel holds no symlinks, so
# the library there is one file, libngrid.so, without the SONAME version (no
# one links it; ctypes opens it by path). The plain build and `cmake --install`
# are unchanged: SKBUILD is set only by scikit-build-core.
if(SKBUILD)
  set_property(TARGET ngrid PROPERTY VERSION)
  set_property(TARGET ngrid PROPERTY SOVERSION)
  install(TARGETS ngrid LIBRARY DESTINATION ngrid COMPONENT python
                        RUNTIME DESTINATION ngrid COMPONENT python)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/python/ngrid/ DESTINATION ngrid COMPONENT python
          PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
endif()
