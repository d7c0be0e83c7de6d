# Both install the build tree (one at a time: each writes its install manifest there).
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/examples/consumer
                 ${CMAKE_CXX_COMPILER} ${PROJECT_VERSION})
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 900
                     RESOURCE_LOCK eaae_install)
add_test(NAME debian_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/debian_package.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/examples/figure8.csv ${PROJECT_VERSION})
set_tests_properties(debian_package PROPERTIES LABELS install TIMEOUT 900
                     RESOURCE_LOCK eaae_install)
