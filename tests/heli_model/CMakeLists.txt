# heli_model tests (see the module's issue)
heliadapt_add_test(quadrotor_test SOURCES quadrotor_test.cc quadrotor_derivatives_test.cc quadrotor_params_test.cc LIBS heliadapt::heli_model)
heliadapt_add_test(helicopter_test SOURCES helicopter_test.cc helicopter_derivative_test.cc parameters_test.cc
  inflow_test.cc perturbation_test.cc helicopter_cli_test.cc LIBS heliadapt::heli_model)
heliadapt_add_test(linear_plant_test SOURCES linear_plant_test.cc LIBS heliadapt::heli_model)
heliadapt_add_test(wind_test SOURCES wind_test.cc LIBS heliadapt::heli_model)
heliadapt_add_test(attitude_test SOURCES attitude_test.cc LIBS heliadapt::heli_model)
heliadapt_add_test(amc_rov_test SOURCES amc_rov_test.cc LIBS heliadapt::heli_model)
