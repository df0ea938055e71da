# Tests that run the built imb as a user does (tests/cli/imb_process.hpp).
# imb_cli_test(NAME [LIBS lib…] [DEFINITIONS DEF=…]): NAME.cpp, run by ctest,
# with the imb binary, the test data and a scratch folder as compile definitions.
function(imb_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LIBS;DEFINITIONS")
  add_executable(${name} ${name}.cpp)
  add_dependencies(${name} imb)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    IMB_EXECUTABLE="$<TARGET_FILE:imb>"
    IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    ${arg_DEFINITIONS})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name})
endfunction()

# The imb command line as one convention (docs/cli.md): every subcommand's
# exit codes, error lines that name the file, help texts.
imb_cli_test(test_cli_convention)
# Every numeric flag and config key through the one numeric parser (docs/cli.md, "Numbers").
imb_cli_test(test_cli_numbers)
# The output policy (docs/cli.md): targets that are not regular files, outputs
# that are inputs, lost standard output, incomplete PNGs, leftovers.
imb_cli_test(test_cli_output_policy
  DEFINITIONS IMBRT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/targets/fault_host/scenarios")
# The input policy (docs/cli.md, "Input policy") through the real imb: directories,
# FIFOs, oversize sparse files and deeply nested TOML refused, naming the file.
imb_cli_test(test_input_policy)
# Every command refuses a blob for another plant or control period (issue 21).
imb_cli_test(test_plant_refusal LIBS imb_blob)
# imb key new / blob sign / blob verify (docs/security.md): key file modes, every refusal's reason.
imb_cli_test(test_cli_sign)
# imb blob import / export-onnx (docs/onnx.md): round trip bit for bit, provenance, refusals.
imb_cli_test(test_onnx_cli LIBS imb_blob)
# imb blob import --normalisation N.toml: offsets and scales from a TOML, refusals naming line and key.
imb_cli_test(test_import_normalisation_cli LIBS imb_blob)
# imb ve fit (docs/onnx.md): a VE from a noisy, gappy log of the simulated plant.
imb_cli_test(test_ve_fit_cli LIBS imb_blob imbrt_core)
# imb ve log: the simulated plant under a blob's actor with exploration and sensor noise, gaps.
imb_cli_test(test_ve_log_cli LIBS imb_blob imbrt_core)
# imb ve linearise: the linearised plant as a VE of the blob's shape, through core; refusals.
imb_cli_test(test_ve_linearise_cli LIBS imb_blob imbrt_core)
# The PyTorch actor end to end on the host: a fitted VE, Fixed16 within the bound, a short campaign.
imb_cli_test(test_pytorch_client_cli)
# Selecting the plant with --plant: unknown names, another plant's keys and blobs (issue 21).
imb_cli_test(test_plant_select)
