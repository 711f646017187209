#pragma once
// The marker-cleaning options of `rameno solve` and `rameno convert` (docs/LABFILES.md): --fill,
// --max-gap, --lowpass and, for convert, --rigid-group. The cleaning itself is the library's
// (mocap/cleaning.hpp), so both commands clean a trial the same way.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

#include "rameno/mocap/cleaning.hpp"
#include "rameno/mocap/marker_trial.hpp"

namespace rameno::cli {

struct CleaningArgs {
  bool outliers = false;                   ///< --clean: outlier detection before filling (solve: on by default)
  std::string fill = "none";               ///< solve: spline by default
  std::size_t max_gap = 10;
  double lowpass_hz = 0.0;                 ///< 0 = off
  std::vector<std::string> rigid_groups;   ///< --rigid-group A,B,C,D (convert only)
};

/// Adds --fill, --max-gap, --lowpass; with `rigid_group_option` also --rigid-group (for a command
/// that has no marker set to tell which markers share a segment).
void add_cleaning_options(CLI::App& sub, CleaningArgs& a, bool rigid_group_option);

/// The help text of --clean, for the commands that take it (solve, calibrate).
extern const char* const kCleanFlagHelp;

/// The parsed options; UsageError for a bad value.
mocap::CleaningOptions cleaning_options(const CleaningArgs& a);

/// `rameno convert`: cleans `trial` in place with the --rigid-group lists as rigid groups; prints
/// warnings unless quiet; UsageError or Failure for what cannot be done.
mocap::CleaningReport clean_with_rigid_groups(mocap::MarkerTrial& trial, const CleaningArgs& a, bool quiet);

}  // namespace rameno::cli
