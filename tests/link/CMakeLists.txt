# What each program may link (issue 14): leakctl speaks JSON only, so neither Eigen nor
# yaml-cpp nor the simulated plant; the daemon's library links no driver and no simulated
# plant (leakd gets them from the drivers it registers, src/daemon/CMakeLists.txt).
# The closure is taken at configure time, when every target is defined, and checked with the
# binary's symbols by check_link.cmake. LinkCheck.CatchesLeaksim proves the check can fail.
include(${CMAKE_CURRENT_SOURCE_DIR}/link_closure.cmake)

# leakd_link_check(NAME TARGET BINARY file FORBIDDEN... SYMBOLS regex [EXPECT_FAILURE regex])
function(leakd_link_check name target)
  cmake_parse_arguments(L "" "SYMBOLS;BINARY;EXPECT_FAILURE" "FORBIDDEN" ${ARGN})
  leakd_link_closure(${target} closure)
  list(JOIN closure "\n" text)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}.closure)
  file(WRITE ${file} "${text}\n")
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DCLOSURE=${file} "-DFORBIDDEN=${L_FORBIDDEN}"
                   -DBINARY=${L_BINARY} "-DSYMBOLS=${L_SYMBOLS}" -DNM=${CMAKE_NM}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_link.cmake)
  set_tests_properties(${name} PROPERTIES LABELS unit)
  if(L_EXPECT_FAILURE)
    # The failure must be the check's own message, not any error.
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${L_EXPECT_FAILURE}")
  endif()
endfunction()

set(not_in_leakctl Eigen3::Eigen yaml-cpp leakd_core leakd_plant leakd_config)
set(not_in_leakctl_symbols "Eigen::|YAML::|leakd::plant::|leakd::core::Engine::")
leakd_link_check(LinkCheck.Leakctl leakctl BINARY $<TARGET_FILE:leakctl>
                 FORBIDDEN ${not_in_leakctl} SYMBOLS "${not_in_leakctl_symbols}")
# The same check on leaksim, which links all of them: it must fail.
leakd_link_check(LinkCheck.CatchesLeaksim leaksim BINARY $<TARGET_FILE:leaksim>
                 FORBIDDEN ${not_in_leakctl} SYMBOLS "${not_in_leakctl_symbols}"
                 EXPECT_FAILURE "forbidden: [^\n]*yaml-cpp")

# leakd without its drivers: the plant and libcomedi come only with the sim and comedi drivers.
leakd_link_check(LinkCheck.LeakdDaemonLinksNoDriver leakd_daemon
                 BINARY $<TARGET_FILE:leakd_daemon>
                 FORBIDDEN leakd_plant leakd_scenario leakd_hal_comedi leakd_hal_sim leakd_hal_replay
                           PkgConfig::COMEDI
                 SYMBOLS "leakd::plant::Plant::|leakd::hal::(Comedi|Sim|Replay)Daq::|comedi_open")
