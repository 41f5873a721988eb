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
  DEPENDS heliadapt::mfd HeliadaptSPQR::SPQR HeliadaptSLICOT::SLICOT HeliadaptMatio::matio)
