# The install tree and the systemd unit (tests/install/test_install.sh), on loopback DDS.
find_program(SYSTEMD_ANALYZE systemd-analyze REQUIRED)
add_test(NAME "install: cmake --install, systemd-analyze verify, the installed stliod reaches READY and serves a replay"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work 68)
