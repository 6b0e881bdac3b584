# The Kubernetes manifests (docker/k8s): schema validation with npm kubernetes-models (from
# web/node_modules) and their containers' commands run here with the real binary.
add_test(NAME k8s_manifests
         COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/k8s_manifests.test.mjs $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(k8s_manifests PROPERTIES LABELS cluster TIMEOUT 120)
