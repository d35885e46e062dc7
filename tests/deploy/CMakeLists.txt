# The services in containers (podman, one pod). Release builds only: the images are made from
# build/bin, and a sanitizer build's executables would test nothing the other tests do not.
if(NOT DESIGNATE_SANITIZE)
  add_test(NAME containers_test
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/containers_test.sh" "${CMAKE_BINARY_DIR}/bin"
            "${PROJECT_SOURCE_DIR}/deploy")
  set_tests_properties(containers_test PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
  # deploy/compose.yaml with podman-compose, in a loopback-only pod.
  add_test(NAME compose_test
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh" "${CMAKE_BINARY_DIR}/bin"
            "${PROJECT_SOURCE_DIR}/deploy")
  set_tests_properties(compose_test PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
  # deploy/k8s's fleet overlays: kustomize, podman kube play, one fleet file over both robots.
  add_test(NAME kube_test
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/kube_test.sh" "${CMAKE_BINARY_DIR}/bin"
            "${PROJECT_SOURCE_DIR}/deploy")
  set_tests_properties(kube_test PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
