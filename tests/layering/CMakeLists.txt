add_test(NAME layering_core_is_standalone COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layering.sh)
