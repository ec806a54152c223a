# `cmake --install build --prefix P`: the module libraries (P/lib), their headers
# (P/include/drogue/MODULE/*.h), the `drogue` tool (P/bin), the committed data (P/share/drogue)
# and P/lib/cmake/drogue/drogueConfig.cmake, whose targets are drogue::drogue (every module)
# and drogue::drogue_MODULE. A consumer: find_package(drogue REQUIRED) and
# target_link_libraries(app PRIVATE drogue::drogue) (tests/install/ is one).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(drogue_modules GLOBAL PROPERTY DROGUE_MODULES)
add_library(drogue_library INTERFACE)
target_link_libraries(drogue_library INTERFACE ${drogue_modules})
set_target_properties(drogue_library PROPERTIES EXPORT_NAME drogue)

install(TARGETS ${drogue_modules} drogue_library EXPORT drogueTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS drogue RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/drogue DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h"
  PATTERN "exe" EXCLUDE
  PATTERN "testdata" EXCLUDE
  PATTERN "test_*.h" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/drogue)

set(drogue_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/drogue)
install(EXPORT drogueTargets NAMESPACE drogue:: DESTINATION ${drogue_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/drogueConfig.cmake.in
  ${PROJECT_BINARY_DIR}/drogueConfig.cmake INSTALL_DESTINATION ${drogue_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/drogueConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/drogueConfig.cmake ${PROJECT_BINARY_DIR}/drogueConfigVersion.cmake
  DESTINATION ${drogue_cmake_dir})
