# The CLI under faults: special files at output paths, a full disk (a small
# tmpfs when mount is allowed, else a file size limit), /dev/zero as a
# scenario, unclosed records, stale temporaries (tests/check_faults.sh).
add_test(NAME cli_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_faults.sh $<TARGET_FILE:breccia_cli>
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test_output/cli_faults)
set_tests_properties(cli_faults PROPERTIES TIMEOUT 300)
