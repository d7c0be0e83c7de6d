# Install rules (headers, module archives, CLI, Python module, docs), the CMake package
# (find_package(eaae) gives eaae::eaae and eaae::<module>), eaae.pc, and CPack's Debian package.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(EAAE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/eaae
    CACHE STRING "Where the CMake package goes, relative to the prefix")
# Debian's python3 reads /usr/lib/python3/dist-packages; other prefixes need PYTHONPATH.
set(EAAE_INSTALL_PYTHONDIR lib/python3/dist-packages
    CACHE STRING "Where the Python module goes, relative to the prefix")

get_property(eaae_modules GLOBAL PROPERTY EAAE_MODULES)
set(eaae_module_targets "")
foreach(m ${eaae_modules})
  list(APPEND eaae_module_targets eaae_${m})
endforeach()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/eaae DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${eaae_module_targets} eaae_all EXPORT eaaeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS eaae RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET eaae_python)
  install(TARGETS eaae_python LIBRARY DESTINATION ${EAAE_INSTALL_PYTHONDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
              ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT eaaeTargets NAMESPACE eaae:: DESTINATION ${EAAE_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/eaaeConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/eaaeConfig.cmake
                              INSTALL_DESTINATION ${EAAE_INSTALL_CMAKEDIR})
# Before 1.0 a minor version may break the API: 0.3 accepts 0.3.x only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/eaaeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/eaaeConfig.cmake ${PROJECT_BINARY_DIR}/eaaeConfigVersion.cmake
        DESTINATION ${EAAE_INSTALL_CMAKEDIR})

# pkg-config: the archives are static, so Libs lists the modules in link order (each before those
# it uses), then the private dependencies' libraries; the prefix is found from the file's own
# place, so any --prefix works.
set(EAAE_PC_LIBS "")
set(eaae_link_order ${eaae_modules})
list(REVERSE eaae_link_order)
foreach(m ${eaae_link_order})
  string(APPEND EAAE_PC_LIBS " -leaae_${m}")
endforeach()
file(RELATIVE_PATH eaae_pc_up /x/${CMAKE_INSTALL_LIBDIR}/pkgconfig /x)
string(REGEX REPLACE "/$" "" eaae_pc_up "${eaae_pc_up}")
set(EAAE_PC_PREFIX "\${pcfiledir}/${eaae_pc_up}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/eaae.pc.in ${PROJECT_BINARY_DIR}/eaae.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/eaae.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# `make package`: eaae_<version>_amd64.deb, its Depends from dpkg-shlibdeps on the CLI and the
# Python module, the -dev packages a build against the headers and archives needs recommended.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME eaae)
set(CPACK_PACKAGE_VENDOR "the eaae authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Energy-aware autonomous exploration for quadrotors: library, CLI and Python module")
set(CPACK_PACKAGE_HOMEPAGE_URL "https://arxiv.org/abs/2603.15604")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "the eaae authors")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "libeigen3-dev, liboctomap-dev, libyaml-cpp-dev, nlohmann-json3-dev, libfmt-dev, liblbfgs-dev, libassimp-dev, libsdformat-dev, libembree-dev, libzstd-dev, zlib1g-dev")
if(TARGET eaae_python)
  # The module is built for one python3 minor version and imports numpy.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  math(EXPR eaae_py_next "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${eaae_py_next}), python3-numpy")
endif()
# cpack (and the package test) packs what is built, never rebuilding `all` first: `make package`
# and `make install` build through `make build` before.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)
