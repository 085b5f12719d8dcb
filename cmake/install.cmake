# `cmake --install BUILD [--prefix /usr]`: the programs, the IDL, the configs and the systemd
# unit in FHS places (a prefix of /usr puts the configs in /etc/stlio, where the unit's
# ConfigurationDirectory looks); `cpack -G DEB` in BUILD makes a Debian package of the same.
include(GNUInstallDirs)

install(TARGETS stliod stlio-replay stlio-record stlio-run stlio-eval stlio-sim stlio-deadreckon
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stlio/idl
        FILES_MATCHING PATTERN "*.idl")
# /etc/stlio for a /usr install (the unit's ConfigurationDirectory), else PREFIX/etc/stlio.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(STLIO_CONFIG_DESTINATION /etc/stlio)
else()
  set(STLIO_CONFIG_DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/stlio)
endif()
install(DIRECTORY config/sensors DESTINATION ${STLIO_CONFIG_DESTINATION}
        FILES_MATCHING PATTERN "*.yaml")
install(FILES config/sensors/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/sensors)
install(FILES config/stliod.yaml config/cyclonedds.xml DESTINATION ${STLIO_CONFIG_DESTINATION})
install(DIRECTORY config/drivers DESTINATION ${STLIO_CONFIG_DESTINATION}
        FILES_MATCHING PATTERN "*.yaml")
install(FILES docs/first-run.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY config/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/stlio)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES daemon/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/daemon)
install(FILES tools/replay/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/replay)
install(FILES tools/record/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/record)

# The unit names the installed stliod, so it is written at install time, when the prefix given
# to `cmake --install --prefix` is known (DESTDIR, for packaging, is not part of the path).
set(STLIO_UNIT_TEMPLATE ${PROJECT_SOURCE_DIR}/config/stliod.service.in)
install(CODE "
  set(STLIO_STLIOD \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/stliod\")
  set(STLIO_DOC_DIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}\")
  set(STLIO_UNIT_DIR \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
  configure_file(${STLIO_UNIT_TEMPLATE} ${CMAKE_BINARY_DIR}/stliod.service @ONLY)
  file(INSTALL ${CMAKE_BINARY_DIR}/stliod.service
       DESTINATION \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME stlio)
set(CPACK_PACKAGE_CONTACT "stlio maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Dynamic-aware LiDAR-inertial odometry daemon on DDS")
# Configure with -DCMAKE_INSTALL_PREFIX=/usr before `cpack`, so the configs go to /etc/stlio.
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# The files in /etc/stlio are the admin's once installed: dpkg keeps their edits on upgrade.
if(STLIO_CONFIG_DESTINATION STREQUAL "/etc/stlio")
  file(GLOB STLIO_SENSOR_CONFIGS RELATIVE ${PROJECT_SOURCE_DIR}/config
       ${PROJECT_SOURCE_DIR}/config/sensors/*.yaml ${PROJECT_SOURCE_DIR}/config/drivers/*.yaml)
  set(STLIO_CONFFILES "/etc/stlio/stliod.yaml\n/etc/stlio/cyclonedds.xml\n")
  foreach(f ${STLIO_SENSOR_CONFIGS})
    string(APPEND STLIO_CONFFILES "/etc/stlio/${f}\n")
  endforeach()
  file(WRITE ${CMAKE_BINARY_DIR}/debian/conffiles "${STLIO_CONFFILES}")
  set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/debian/conffiles)
endif()
include(CPack)
