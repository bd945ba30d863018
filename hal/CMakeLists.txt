# Interfaces only: one header per concern, no implementation, no dependency beyond the standard
# library.
add_library(deckloc_hal INTERFACE)
target_include_directories(deckloc_hal INTERFACE ${DECKLOC_ROOT})
target_compile_features(deckloc_hal INTERFACE cxx_std_17)
