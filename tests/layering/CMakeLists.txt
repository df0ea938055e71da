add_test(NAME layering_core_is_standalone COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layering.sh)
add_test(NAME layering_check_catches_wrong_direction COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering_catches.sh)
add_test(NAME layering_no_generic_file_names_a_plant COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_plant_names.sh)
add_test(NAME layering_plant_name_check_catches_new_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_plant_names_catches.sh)
