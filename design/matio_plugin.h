#pragma once
// The C interface of libheliadapt_matio.so, the MAT-file writer that WriteGainFileMat
// (design/mat_export.h) loads with dlopen when a .mat file is asked for.
//
// Why a plugin: libmatio brings HDF5, libcurl, Kerberos and 30 more shared libraries; linked
// into the program they were loaded, relocated and initialized by every command, a `--version`
// included, for an export few runs ask for. Loaded on demand they cost only the export.
// The interface is C so that the plugin and its caller need not agree on a C++ ABI.

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// One MAT variable: a real double matrix (column-major, rows x cols) when `text` is null,
/// otherwise a 1 x text_size char row vector (UTF-8).
typedef struct HeliadaptMatVariable {
  const char* name;
  size_t rows;
  size_t cols;
  const double* values;
  const char* text;
  size_t text_size;
} HeliadaptMatVariable;

/// Writes `count` variables into a new MAT 5 file at `path` (uncompressed). Returns 0 on
/// success; otherwise nonzero with a message of at most error_size - 1 bytes in `error`.
int heliadapt_matio_write(const char* path, const HeliadaptMatVariable* variables, size_t count, char* error,
                          size_t error_size);

/// The symbol WriteGainFileMat looks up.
#define HELIADAPT_MATIO_WRITE_SYMBOL "heliadapt_matio_write"

#ifdef __cplusplus
}
#endif
