# Installation and the Debian package (CPack DEB): the programs, /etc/leakd/leakd.yaml (a conffile),
# the examples and scenarios, the systemd unit, sysusers.d and tmpfiles.d, man pages, bash
# completion and the docs. scripts/package configures with -DCMAKE_INSTALL_PREFIX=/usr, builds,
# runs cpack and lintian; scripts/systemd-vm-test installs the result under a real systemd.

# Where Debian 12 puts them (systemd.pc of the package systemd): units in /lib/systemd/system
# (bookworm's packages do not ship units under /usr yet), sysusers.d and tmpfiles.d in /usr/lib.
pkg_get_variable(LEAKD_PC_UNIT_DIR systemd systemdsystemunitdir)
pkg_get_variable(LEAKD_PC_SYSUSERS_DIR systemd sysusersdir)
pkg_get_variable(LEAKD_PC_TMPFILES_DIR systemd tmpfilesdir)
if(NOT LEAKD_PC_UNIT_DIR)
  set(LEAKD_PC_UNIT_DIR /lib/systemd/system)
endif()
if(NOT LEAKD_PC_SYSUSERS_DIR)
  set(LEAKD_PC_SYSUSERS_DIR /usr/lib/sysusers.d)
endif()
if(NOT LEAKD_PC_TMPFILES_DIR)
  set(LEAKD_PC_TMPFILES_DIR /usr/lib/tmpfiles.d)
endif()
set(LEAKD_SYSTEMD_UNIT_DIR "${LEAKD_PC_UNIT_DIR}" CACHE PATH "where leakd.service is installed")
set(LEAKD_SYSUSERS_DIR "${LEAKD_PC_SYSUSERS_DIR}" CACHE PATH "where sysusers.d/leakd.conf is installed")
set(LEAKD_TMPFILES_DIR "${LEAKD_PC_TMPFILES_DIR}" CACHE PATH "where tmpfiles.d/leakd.conf is installed")
set(LEAKD_CONF_DIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}/leakd")  # /etc/leakd with the prefix /usr
set(LEAKD_EXAMPLES_DIR "${CMAKE_INSTALL_DATADIR}/leakd/examples")
set(LEAKD_COMPLETIONS_DIR "${CMAKE_INSTALL_DATADIR}/bash-completion/completions")

# --- the programs (their targets come from src/daemon, src/ctl and src/sim) ---
if(TARGET leakd)
  install(TARGETS leakd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
endif()
if(TARGET leakctl)
  install(TARGETS leakctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET leaksim)
  install(TARGETS leaksim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# --- configuration: /etc/leakd/leakd.yaml is config/prototype.yaml (the prototype on Comedi) ---
set(LEAKD_SHIPPED_CONFIG "${PROJECT_SOURCE_DIR}/config/prototype.yaml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${LEAKD_SHIPPED_CONFIG}")
file(READ "${LEAKD_SHIPPED_CONFIG}" LEAKD_SHIPPED_CONFIG_TEXT)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/leakd.yaml"
     "# ${LEAKD_CONF_DIR}/leakd.yaml: the configuration leakd.service runs (leakd(8)).\n"
     "# As shipped: /usr/share/leakd/examples/prototype.yaml, the CINVESTAV prototype on an NI PCI-6014\n"
     "# through Comedi. Map the channels and calibrate the board before the first start\n"
     "# (/usr/share/doc/leakd/operations.md). Upgrades keep your edits (a conffile).\n"
     "# The unit's directories: the socket in /run/leakd, the recordings in /var/lib/leakd.\n"
     "#\n"
     "${LEAKD_SHIPPED_CONFIG_TEXT}")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/leakd.yaml" DESTINATION "${LEAKD_CONF_DIR}")

file(GLOB LEAKD_EXAMPLE_CONFIGS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/config/*.yaml")
install(FILES ${LEAKD_EXAMPLE_CONFIGS} DESTINATION ${LEAKD_EXAMPLES_DIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/config/scenarios" DESTINATION ${LEAKD_EXAMPLES_DIR}
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.csv")

# --- systemd: the unit, the users and groups, the state directory ---
install(FILES systemd/leakd.service systemd/leakd@.service DESTINATION "${LEAKD_SYSTEMD_UNIT_DIR}")
# The drop-in for Modbus TCP (docs/scada.md "Port 502"): an example, not enabled.
install(FILES systemd/leakd-modbus.conf DESTINATION ${LEAKD_EXAMPLES_DIR})
# The drop-in for MQTT (docs/fleet.md "Instances"): an example, not enabled.
install(FILES systemd/leakd-mqtt.conf DESTINATION ${LEAKD_EXAMPLES_DIR})
install(FILES sysusers.d/leakd.conf DESTINATION "${LEAKD_SYSUSERS_DIR}")
install(FILES tmpfiles.d/leakd.conf DESTINATION "${LEAKD_TMPFILES_DIR}")

# --- man pages (gzip -9n: reproducible, as dh_compress does) and bash completion ---
set(LEAKD_MAN_PAGES leakd.8 leakctl.1 leaksim.1)
set(LEAKD_MAN_OUTPUTS)
foreach(page IN LISTS LEAKD_MAN_PAGES)
  string(REGEX REPLACE ".*\\." "" section "${page}")
  set(out "${CMAKE_CURRENT_BINARY_DIR}/man/${page}.gz")
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/man"
    COMMAND gzip -9nc "${CMAKE_CURRENT_SOURCE_DIR}/man/${page}" > "${out}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/man/${page}"
    COMMENT "Compressing the man page ${page}" VERBATIM)
  list(APPEND LEAKD_MAN_OUTPUTS "${out}")
  install(FILES "${out}" DESTINATION "${CMAKE_INSTALL_MANDIR}/man${section}")
endforeach()

# --- docs: README, docs/*.md, copyright and a changelog (Debian policy 12.5, 12.7) ---
set(LEAKD_DEB_MAINTAINER "leakd developers <leakd@example.org>")
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" log -1 --format=%h
                OUTPUT_VARIABLE LEAKD_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" log -1 --format=%ct
                OUTPUT_VARIABLE LEAKD_GIT_EPOCH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LEAKD_GIT_COMMIT)
  set(LEAKD_GIT_COMMIT "unknown")
endif()
if(LEAKD_GIT_EPOCH)
  set(ENV{SOURCE_DATE_EPOCH} "${LEAKD_GIT_EPOCH}")  # string(TIMESTAMP) then gives the commit's date
endif()
string(TIMESTAMP LEAKD_DEB_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
set(LEAKD_DEB_VERSION "${PROJECT_VERSION}")
configure_file(debian/changelog.in "${CMAKE_CURRENT_BINARY_DIR}/changelog" @ONLY)
add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/changelog.gz"
  COMMAND gzip -9nc "${CMAKE_CURRENT_BINARY_DIR}/changelog" > "${CMAKE_CURRENT_BINARY_DIR}/changelog.gz"
  DEPENDS "${CMAKE_CURRENT_BINARY_DIR}/changelog" VERBATIM)
add_custom_target(leakd_packaging_files ALL DEPENDS ${LEAKD_MAN_OUTPUTS}
                  "${CMAKE_CURRENT_BINARY_DIR}/changelog.gz")

install(FILES bash-completion/leakctl bash-completion/leaksim DESTINATION "${LEAKD_COMPLETIONS_DIR}")
file(GLOB LEAKD_DOCS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" ${LEAKD_DOCS} DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES debian/copyright "${CMAKE_CURRENT_BINARY_DIR}/changelog.gz"
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# --- CPack: leakd_<version>_amd64.deb ---
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME leakd)
set(CPACK_PACKAGE_VERSION "${LEAKD_DEB_VERSION}")
set(CPACK_PACKAGE_VENDOR "leakd developers")
set(CPACK_PACKAGE_CONTACT "${LEAKD_DEB_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time leak detection and isolation for water pipelines")
set(CPACK_PACKAGE_DESCRIPTION
    "leakd watches one pipeline for leaks in real time: it reads the flow and the\n"
    "pressure head at both ends from a DAQ board (Comedi), runs a model-based leak\n"
    "detection and isolation scheme, drives the leak-test servo valves and publishes\n"
    "estimates and alarms on a Unix socket. It runs as a hardened systemd service.\n"
    "\n"
    "This package holds the daemon leakd, the operator's client leakctl and leaksim,\n"
    "the offline tool that runs scenarios against a simulated plant and tunes the\n"
    "alarm threshold on recordings.")
string(REPLACE ";" "" CPACK_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# systemd-sysusers and systemd-tmpfiles in postinst, deb-systemd-helper/-invoke in every script.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, init-system-helpers (>= 1.52)")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst;${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm;${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm;${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_WARN_ON_ABSOLUTE_INSTALL_DESTINATION OFF)
include(CPack)

# --- checks (CI): the unit (systemd-analyze verify, exposure at most 2.5), the man pages
# against the programs' --help ---
if(LEAKD_BUILD_TESTS)
  add_test(NAME packaging.unit
           COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-unit" --max-exposure 2.5
                   "${CMAKE_CURRENT_SOURCE_DIR}/systemd/leakd.service")
  if(TARGET leakd AND TARGET leakctl AND TARGET leaksim)
    add_test(NAME packaging.manpages
             COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-manpages" "${CMAKE_CURRENT_SOURCE_DIR}/man"
                     $<TARGET_FILE:leakd> $<TARGET_FILE:leakctl> $<TARGET_FILE:leaksim>)
  endif()
endif()
