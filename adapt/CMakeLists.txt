# Controllers: regressor filters, fixed and adaptive pole placement (eqs. 22, 34-42), the
# full-state adaptive controller (eqs. 44-47), LQ and DI baselines behind adapt/controller.h.
heliadapt_add_module(adapt
  SOURCES filters.cc gains.cc pole_placement.cc full_state.cc mrac.cc scheduled.cc options_config.cc
    model_reference.cc cmrac.cc sliding_mrac.cc binary_mrac.cc parallel.cc
  DEPENDS heliadapt::design)
