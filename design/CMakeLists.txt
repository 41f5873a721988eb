# Design: LQ (SLICOT SB02OD), dynamic inversion, Bezout pole placement (SuiteSparse SPQR),
# gain files and schedules, MATLAB .mat export (libmatio), controller realizations and
# stability margins (SLICOT TB05AD, AB13DD, AB13MD; NLopt for the mu lower bound).
heliadapt_add_module(design
  SOURCES
    riccati.cc
    lyapunov.cc
    lq.cc
    structure.cc
    bezout.cc
    gain_file.cc
    gain_schedule.cc
    mat_export.cc
    dynamic_inversion.cc
    poles_config.cc
    design.cc
    controller_realization.cc
    margins_numerics.cc
    margins.cc
  DEPENDS heliadapt::mfd HeliadaptSPQR::SPQR HeliadaptSLICOT::SLICOT
  PRIVATE_DEPENDS ${CMAKE_DL_LIBS})

# The MAT writer over libmatio, a plugin that mat_export.cc loads when a .mat file is asked for
# (design/matio_plugin.h says why). Building the library builds the plugin.
add_library(heliadapt_matio MODULE matio_plugin.cc)
target_include_directories(heliadapt_matio PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(heliadapt_matio PRIVATE ${HELIADAPT_WARNINGS})
target_link_libraries(heliadapt_matio PRIVATE HeliadaptMatio::matio)
set_target_properties(heliadapt_matio PROPERTIES PREFIX "lib" OUTPUT_NAME heliadapt_matio)
add_dependencies(heliadapt_design heliadapt_matio)
set(plugin_file ${CMAKE_SHARED_MODULE_PREFIX}heliadapt_matio${CMAKE_SHARED_MODULE_SUFFIX})
target_compile_definitions(heliadapt_design PRIVATE
  HELIADAPT_MATIO_PLUGIN_BUILD="$<TARGET_FILE:heliadapt_matio>"
  HELIADAPT_MATIO_PLUGIN_RELATIVE="${CMAKE_INSTALL_LIBDIR}/heliadapt/${plugin_file}"
  HELIADAPT_MATIO_PLUGIN_INSTALL="${CMAKE_INSTALL_FULL_LIBDIR}/heliadapt/${plugin_file}")
install(TARGETS heliadapt_matio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/heliadapt)
