# apps: thin mains over the libraries.
add_subdirectory(bench)
