heliadapt_add_module(heli_model
  SOURCES
    parameters.cc
    model_factory.cc
    helicopter.cc
    quadrotor.cc
    linear_plant.cc
    amc_rov.cc
  DEPENDS heliadapt::core Ceres::ceres)
