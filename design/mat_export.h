#pragma once
// MATLAB export of a gain file (issue 6): a MAT 5 file (libmatio, Debian libmatio-dev; the
// format is MATLAB's own, so a hand-written writer would buy nothing) that loads with
// `load('gains.mat')` into one variable per matrix, with the same names as in the JSON file
// (docs/gain_file_format.md):
//   K_0, C_1, ..., D_0, ..., T, K_p      (bezout, fixed_pp)      K, Q, A_m, B_m, P, N_r  (lq)
//   K_x, K_i, K_r, C_t (dynamic_inversion)
//   x0, u0                                the trim (column vectors)
//   NAME_rows, NAME_cols                  the signal names of each matrix's rows and columns,
//                                         comma-separated, units in brackets
//   state_names, input_names, kind, heliadapt_version, schema   (char row vectors)
// A gain schedule adds the point number to every per-point variable (K_1, K_2, ... for the
// points 1..N, in order) and a row vector schedule_values with the scheduling variable.
// The file is written to a temporary name in the same folder and renamed: whole or absent.
// libmatio is reached through a plugin, libheliadapt_matio.so (design/matio_plugin.h), loaded on
// the first export, so that programs that never export do not load matio and its HDF5 stack.

#include <filesystem>

#include "design/gain_file.h"

namespace heliadapt::design {

/// Writes `file` as a MAT 5 file at `path`. Throws std::runtime_error when it cannot be
/// written or when the plugin cannot be found (the message lists where it was looked for;
/// HELIADAPT_MATIO_PLUGIN names it explicitly).
void WriteGainFileMat(const std::filesystem::path& path, const GainFile& file);

}  // namespace heliadapt::design
