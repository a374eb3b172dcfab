# viz/: trueseams-validate (issue 3). Configures VTK the Debian 9.1 way (DESIGN.md §2).
find_package(MPI COMPONENTS C REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore)
