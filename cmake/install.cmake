# `cmake --install BUILD --prefix P`: the command in P/bin, its man page in
# P/share/man/man1, the examples, the Markdown docs and the figures script in
# P/share/crumble (the Python module: python/CMakeLists.txt). `cpack -G DEB`: the same
# files as a Debian package.
include(GNUInstallDirs)
# Installing (and cpack's preinstall) copies what the build made; it does not build
# `all` first (that would build the tests too).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CRUMBLE_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/crumble)

install(TARGETS crumble RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CRUMBLE_SHARE_DIR}/examples
        PATTERN "__pycache__" EXCLUDE)
# The docs' Markdown only: their run data (CSV, PNG, tables of runs) stay in the repository.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CRUMBLE_SHARE_DIR}/docs FILES_MATCHING PATTERN "*.md")
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/ARCHITECTURE.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CRUMBLE_SHARE_DIR})
# `crumble sweep` draws its figures with this script, looked up beside the executable.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/figures.py DESTINATION ${CRUMBLE_SHARE_DIR}/tools)

# The man page, from the command's own --help (Debian's help2man).
find_program(CRUMBLE_HELP2MAN help2man)
if(CRUMBLE_HELP2MAN)
  set(man ${CMAKE_BINARY_DIR}/crumble.1)
  add_custom_command(OUTPUT ${man}
    COMMAND ${CMAKE_COMMAND} -DCRUMBLE=$<TARGET_FILE:crumble> -DHELP2MAN=${CRUMBLE_HELP2MAN} -DOUT=${man}
            -DWORK=${CMAKE_BINARY_DIR}/man -P ${PROJECT_SOURCE_DIR}/cmake/write_man.cmake
    DEPENDS crumble ${PROJECT_SOURCE_DIR}/cmake/write_man.cmake COMMENT "man page crumble.1 (help2man)")
  add_custom_target(crumble_man ALL DEPENDS ${man})
  install(FILES ${man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man missing: no man page (tools/install-deps.sh installs it)")
endif()

# cpack -G DEB. The version (project version + commit) is read from version.txt when
# cpack runs, so it is the commit of the binary packaged (CPackProjectConfig.cmake).
set(CPACK_PACKAGE_NAME crumble)
set(CPACK_PACKAGE_VENDOR "crumble")
set(CPACK_PACKAGE_CONTACT "crumble <crumble@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "2D discrete element simulator of adhesive powders and their fracture")
set(CPACK_PACKAGE_DESCRIPTION "crumble simulates adhesive powders in 2D (Hertz contacts, friction, adhesion of Matsui et al. 2010): compression, relaxation and shear until fracture, with crack, fractal dimension and free area analysis. Includes the Python module.")
set(CPACK_PACKAGE_INSTALL_DIRECTORY crumble)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends from the shared libraries the binary and the module link (dpkg-shlibdeps),
# plus what the Python side imports or calls.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, ffmpeg, openmpi-bin")
set(CPACK_STRIP_FILES OFF)
configure_file(${PROJECT_SOURCE_DIR}/cmake/CPackProjectConfig.cmake.in ${CMAKE_BINARY_DIR}/CPackProjectConfig.cmake @ONLY)
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_BINARY_DIR}/CPackProjectConfig.cmake)
include(CPack)
