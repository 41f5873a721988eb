# Scenarios, comparisons and campaigns as library calls: the typed configuration of a whole
# pipeline run, the controller registry, design points, flights, evaluation and reports.
heliadapt_add_module(scenario
  SOURCES
    internal.cc
    spec.cc
    config.cc
    registry.cc
    builtin_types.cc
    mrac_family_types.cc
    scenario.cc
    analysis.cc
    stages.cc
    evaluation.cc
    report.cc
    report_markdown.cc
    plots.cc
    campaign.cc
    campaign_report.cc
    campaign_output.cc
    time_margins.cc
  DEPENDS heliadapt::sim
  PRIVATE_DEPENDS Boost::headers)
