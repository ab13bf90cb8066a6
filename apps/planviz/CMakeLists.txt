# planviz is a Python 3 script (Debian's python3-matplotlib and python3-numpy); nothing to build.
install(PROGRAMS planviz DESTINATION ${CMAKE_INSTALL_BINDIR})
